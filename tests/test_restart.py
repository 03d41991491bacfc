#!/usr/bin/python3
"""Checkpoints and --resume: a run stopped at half its strain and resumed equals the uninterrupted
run bit for bit (particles, contact history, streams); so does a run killed with SIGKILL in the middle and
one stopped by SIGTERM; bad checkpoints are refused with exit 1."""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import tomllib

import h5py
import numpy as np

from checks import check, finish  # noqa: E402


def test_restart(thicket, root, validate):


    def run(*args):
        return subprocess.run([thicket, "run", *args, "--threads", "2"], capture_output=True, text=True)


    def kill_run(scene, out, sets, once, after, sig=signal.SIGKILL):
        """thicket run SCENE --out OUT --set SETS..., sent SIG `after` seconds once OUT/`once` exists; its exit code."""
        args = [thicket, "run", scene, "--out", out, "--threads", "2"]
        for s in sets:
            args += ["--set", s]
        p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        while not os.path.exists(f"{out}/{once}") and p.poll() is None:
            time.sleep(0.02)
        time.sleep(after)
        p.send_signal(sig)
        return p.wait()


    def same(a, b):
        """Bit-for-bit equality of the final state and of every stream of two run directories."""
        with h5py.File(f"{a}/checkpoint.h5") as x, h5py.File(f"{b}/checkpoint.h5") as y:
            for k in ("dynamics/position", "dynamics/pair_stretch", "dynamics/pair_state", "dynamics/time", "loop/step",
                      "dynamics/pair_rolling_stretch", "dynamics/pair_rolling_state"):
                if not np.array_equal(x[k][()], y[k][()]):
                    return f"checkpoint {k} differs"
        with h5py.File(f"{a}/rheo.h5", "r", libver="latest", swmr=True) as x, \
                h5py.File(f"{b}/rheo.h5", "r", libver="latest", swmr=True) as y:
            for name in x["observables"]:
                for part in ("step", "time", "value"):
                    if not np.array_equal(x[f"observables/{name}/{part}"][:], y[f"observables/{name}/{part}"][:],
                                          equal_nan=part == "value"):
                        return f"rheo.h5 {name}/{part} differs"
        with h5py.File(f"{a}/traj.h5") as x, h5py.File(f"{b}/traj.h5") as y:
            if not np.array_equal(x["particles/trajectory/position/value"][:], y["particles/trajectory/position/value"][:]):
                return "traj.h5 positions differ"
            if sorted(x["contacts"]) != sorted(y["contacts"]):
                return "traj.h5 contact snapshots differ"
        return None


    with tempfile.TemporaryDirectory() as tmp:
        scene = f"{tmp}/restart.toml"
        with open(scene, "w") as f:
            f.write("[system]\nn = 300\nphi = 0.75\n[flow]\nstress = 5.0\n[run]\nstrain_end = 0.3\n"
                    "[output]\nprogress_seconds = 0\nsnapshot_interval = 0.05\n")
        ref = f"{tmp}/ref"
        check(run(scene, "--out", ref).returncode == 0, "uninterrupted run")

        half = f"{tmp}/half"
        check(run(scene, "--out", half, "--set", "run.strain_end=0.15").returncode == 0, "first half")
        r = run("--resume", half, "--set", "run.strain_end=0.3")
        check(r.returncode == 0, "resume for the second half")
        diff = same(ref, half)
        check(diff is None, f"half + resume equals the uninterrupted run bit for bit ({diff or 'identical'})")
        # the models' own state (the rolling stretch, the repulsion rebuilt from the gaps) survives the same way
        for name, sets in (("rolling", ["contact.mu_rolling=0.1"]),
                           ("repulsion", ["repulsion.force=1", 'contact.friction_law="coulomb"'])):
            extra = [a for s in sets for a in ("--set", s)]
            mref, mhalf = f"{tmp}/{name}_ref", f"{tmp}/{name}_half"
            check(run(scene, "--out", mref, *extra).returncode == 0, f"{name}: uninterrupted run")
            check(run(scene, "--out", mhalf, *extra, "--set", "run.strain_end=0.15").returncode == 0,
                  f"{name}: first half")
            check(run("--resume", mhalf, "--set", "run.strain_end=0.3").returncode == 0, f"{name}: resume")
            diff = same(mref, mhalf)
            check(diff is None, f"{name}: half + resume equals the uninterrupted run bit for bit ({diff or 'identical'})")
        with h5py.File(f"{tmp}/rolling_ref/checkpoint.h5") as x:
            check(len(x["dynamics/pair_rolling_stretch"]) > 0, "the rolling run checkpoints its rolling stretch")
        import json
        check(json.load(open(f"{ref}/summary.json"))["pair_lists_built_ahead"] > 0,
              "the scene builds pair lists ahead (so the checks on lists on their way below mean something)")

        killed = f"{tmp}/killed"
        kill_run(scene, killed, ["output.checkpoint_steps=3"], "checkpoint.h5", 0.3)
        check(not os.path.exists(f"{killed}/summary.json"), "SIGKILL landed in the middle of the run")
        with h5py.File(f"{killed}/checkpoint.h5", "r") as h:  # scheduled checkpoints wait for a list on its way
            check(h["dynamics/lookahead_steps"][()] == 0, "the scheduled checkpoint holds no pair list on its way")
        with h5py.File(f"{killed}/rheo.h5", "r", libver="latest", swmr=True) as h:
            check(h["observables/strain/value"].shape[0] > 0, "the killed run's rheo.h5 is readable")
        r = run("--resume", killed)
        check(r.returncode == 0, "resume after SIGKILL")
        diff = same(ref, killed)
        check(diff is None, f"SIGKILL + resume equals the uninterrupted run ({diff or 'identical'})")

        term = f"{tmp}/term"
        code = kill_run(scene, term, [], "rheo.h5", 0.5, signal.SIGTERM)
        check(code == 130 and '"interrupted"' in open(f"{term}/summary.json").read(), "SIGTERM: status interrupted, exit 130")
        with h5py.File(f"{term}/checkpoint.h5", "r") as h:  # the signal waits for a list on its way to land
            check(h["dynamics/lookahead_steps"][()] == 0, "the checkpoint after SIGTERM holds no pair list on its way")
        check(run("--resume", term).returncode == 0 and same(ref, term) is None, "SIGTERM + resume equals the uninterrupted run")

        import json
        # The default is implicit springs: the checkpoint carries the step the next evaluation linearises the
        # springs over (loop/spring_dt), so the resumed runs above continued bit for bit. Explicit springs (LF_DEM's,
        # and the predictor-corrector's) resume bit for bit as well.
        with h5py.File(f"{half}/checkpoint.h5") as h:
            check(h["loop/spring_dt"][()][0] > 0, "the checkpoint keeps the spring step")
            # and the scene's step beside the step reached, so that a resume with the same scene keeps a step the
            # shear-jamming handler has lowered (it was 0 for a fresh run, and every resume restarted the step)
            resolved = tomllib.loads(open(f"{half}/scene.resolved.toml").read())["run"]["disp_max"]
            check(h["loop/scene_disp_max"][()][0] == resolved, "the checkpoint keeps the scene's step "
                  f"({h['loop/scene_disp_max'][()][0]} against run.disp_max {resolved})")
        exp_ = ("--set", 'contact.springs="explicit"', "--set", "run.disp_max=1e-3")
        ref_exp, half_exp = f"{tmp}/ref_explicit", f"{tmp}/half_explicit"
        check(run(scene, "--out", ref_exp, *exp_).returncode == 0, "uninterrupted run with explicit springs")
        check(run(scene, "--out", half_exp, *exp_, "--set", "run.strain_end=0.15").returncode == 0, "first half, explicit springs")
        check(run("--resume", half_exp, "--set", "run.strain_end=0.3").returncode == 0, "resume, explicit springs")
        diff = same(ref_exp, half_exp)
        check(diff is None, f"explicit springs: half + resume equals the uninterrupted run bit for bit ({diff or 'identical'})")
        steps = [json.load(open(f"{d}/summary.json"))["steps"] for d in (ref, ref_exp)]
        check(steps[0] != steps[1], f"implicit springs take other steps than explicit ones ({steps[0]} against {steps[1]})")

        # 3D, solved by block-Jacobi conjugate gradients (the 3D default), warm-started from the last solve: the
        # checkpoint keeps that solve, so the resumed run continues bit for bit.
        scene3 = f"{tmp}/restart3d.toml"
        with open(scene3, "w") as f:
            f.write("[system]\ndimension = 3\nn = 400\nphi = 0.55\n[flow]\nstress = 10.0\n[contact]\nmu = 1.0\n"
                    "[run]\nstrain_end = 0.04\n[solver]\nlinear = \"cg\"\n[output]\nprogress_seconds = 0\n"
                    "snapshot_interval = 0.01\n")
        ref_cg, half_cg = f"{tmp}/ref_cg", f"{tmp}/half_cg"
        check(run(scene3, "--out", ref_cg).returncode == 0, "uninterrupted 3D run (conjugate gradients)")
        check(run(scene3, "--out", half_cg, "--set", "run.strain_end=0.02").returncode == 0, "first half, 3D")
        check(run("--resume", half_cg, "--set", "run.strain_end=0.04").returncode == 0, "resume, 3D")
        counts = json.load(open(f"{ref_cg}/summary.json"))
        check(counts["pcg_solves"] > 0 and counts["factorisations"] == counts["pcg_fallbacks"],
              f"the 3D run solved by conjugate gradients ({counts['pcg_solves']} solves, {counts['factorisations']} factorisations)")
        diff = same(ref_cg, half_cg)
        check(diff is None, f"3D conjugate gradients: half + resume equals the uninterrupted run bit for bit ({diff or 'identical'})")

        bad = f"{tmp}/bad"
        shutil.copytree(ref, bad)
        with open(f"{ref}/checkpoint.h5", "rb") as f:
            head = f.read(2000)
        with open(f"{bad}/checkpoint.h5", "wb") as f:
            f.write(head)
        r = run("--resume", bad)
        check(r.returncode == 1 and "not a readable checkpoint" in r.stderr, f"truncated checkpoint refused: {r.stderr.strip()}")
        shutil.copy(f"{ref}/checkpoint.h5", f"{bad}/checkpoint.h5")
        with h5py.File(f"{bad}/checkpoint.h5", "r+") as h:  # zeros in place of data, as a full disk once left
            h["dynamics/pair_resistance"][-1, :] = 0.0
        r = run("--resume", bad)
        check(r.returncode == 1 and "checksum mismatch" in r.stderr, f"a checkpoint with altered data refused: {r.stderr.strip()}")
        shutil.copy(f"{ref}/checkpoint.h5", f"{bad}/checkpoint.h5")
        with h5py.File(f"{bad}/checkpoint.h5", "r+") as h:
            h["format_version"][...] = 99
        r = run("--resume", bad)
        check(r.returncode == 1 and "format version 99" in r.stderr, f"another format version refused: {r.stderr.strip()}")
        other = f"{tmp}/other"
        check(run(scene, "--out", other, "--set", "flow.stress=4", "--set", "run.strain_end=0.02").returncode == 0, "another scene")
        shutil.copy(f"{other}/checkpoint.h5", f"{bad}/checkpoint.h5")
        r = run("--resume", bad)
        check(r.returncode == 1 and "written under another scene" in r.stderr and "stress = 4" in r.stderr,
              f"a checkpoint of another scene refused: {r.stderr.strip()}")
        r = run("--resume", f"{tmp}/nowhere")
        check(r.returncode == 1 and "scene.resolved.toml" in r.stderr, f"a directory that holds no run refused: {r.stderr.strip()}")

        # killed before its first checkpoint (checkpoints only at the end): --resume starts it over and says so
        early = f"{tmp}/early"
        kill_run(scene, early, ["output.checkpoint_minutes=0"], "rheo.h5", 0.5)
        check(not os.path.exists(f"{early}/checkpoint.h5") and not os.path.exists(f"{early}/summary.json"),
              "SIGKILL landed before the first checkpoint")
        r = run("--resume", early)
        check(r.returncode == 0 and "starting it over" in r.stderr, f"resume without a checkpoint starts over: {r.stderr.strip()[:200]}")
        diff = same(ref, early)
        check(diff is None, f"the run started over equals the uninterrupted one ({diff or 'identical'})")

    finish("restart")
