#!/usr/bin/python3
"""The files a run writes, read as outside scripts read them (docs/outputs.md, docs/commands.md): h5py on rheo.h5, tomllib on
scene.resolved.toml, json on summary.json. Runs a tiny scene with the thicket binary."""
import json
import os
import subprocess
import sys
import tempfile
import time
import tomllib

import h5py
import numpy as np

from checks import check, finish  # noqa: E402


def test_output_contract(thicket, root, validate):


    with tempfile.TemporaryDirectory() as tmp:
        scene = f"{tmp}/tiny.toml"
        with open(scene, "w") as f:
            f.write("[system]\nn = 120\nphi = 0.72\n[contact]\nmu = 0.0\n[flow]\nstress = 2.0\n[run]\nstrain_end = 0.2\n"
                    "transient = 0.0\n[output]\ninterval = 0.02\nprogress_seconds = 0\n")
        out = f"{tmp}/tiny"
        proc = subprocess.run([thicket, "run", scene, "--out", out, "--threads", "2"], capture_output=True, text=True)
        check(proc.returncode == 0, "run exits 0")
        check(f"output: {out}" in proc.stdout, "the run says where its output went")
        check("factorisation" in proc.stdout and "other" in proc.stdout, "timing table printed")
        with h5py.File(f"{out}/rheo.h5", "r") as h:
            check(list(h["h5md"].attrs["version"]) == [1, 1], "H5MD version attribute")
            for name in ["strain", "shear_rate", "viscosity", "dt", "max_overlap"]:
                g = h[f"observables/{name}"]
                check(set(g.keys()) >= {"step", "time", "value"}, f"{name} has step, time, value")
            listed = subprocess.run([thicket, "streams"], capture_output=True, text=True).stdout
            names = [line.split("`")[1] for line in listed.split("\n\n")[0].splitlines()[2:]]
            check(sorted(names) == sorted(h["observables"].keys()), "thicket streams lists exactly the observables of rheo.h5")
            v = h["observables/viscosity/value"]
            check(v.attrs["thicket_unit"] == "eta0" and "viscosity" in v.attrs["description"],
                  "each observable carries its unit and description (the streams table's)")
            outputs_md = open(os.path.join(root, "docs", "outputs.md")).read()
            check(listed.strip() in outputs_md, "docs/outputs.md holds the output of thicket streams")
            strain = h["observables/strain/value"][:]
            check(strain[0] == 0.0, "first record at strain 0")
            check(np.allclose(np.diff(strain), 0.02, atol=1e-9), "records every output.interval of strain")
            eta = h["observables/viscosity/value"][:]
            rate = h["observables/shear_rate/value"][:]
            check(np.allclose(eta * rate, 2.0, rtol=1e-10), "eta_r * shear rate = sigma/sigma0 (stress control)")
            check("scene" in h["parameters"].attrs, "resolved scene stored in /parameters")
        with open(f"{out}/scene.resolved.toml", "rb") as f:
            resolved = tomllib.load(f)
        check(resolved["system"]["n"] == 120 and resolved["contact"]["kn"] == 800.0 and resolved["run"]["disp_max"] == 1e-3
              and resolved["contact"]["kn_scaling"] == "stress", "resolved scene has every key, defaults included")
        check(resolved["solver"]["ordering"] == "nesdis" and resolved["run"]["pair_skin"] == 0.2
              and resolved["solver"]["supernode_relax"] == 1.5,
              "2D resolves solver.ordering \"auto\" to nesdis, run.pair_skin to 0.2, solver.supernode_relax to 1.5")
        with open(f"{out}/summary.json") as f:
            summary = json.load(f)
        check(summary["status"] == "completed", "summary status completed")
        check(summary["steps"] > 0 and summary["wall_seconds"] > 0, "summary steps and wall time")
        check("eta_r" in summary and "eta_r_err" in summary, "summary has eta_r and its error")
        limits = summary["step_limits"]
        check(set(limits) == {"particle_speed", "sliding_speed", "shear_rate", "mean_rate_cap", "contact_time_cap",
                              "spring_step", "dt_max", "landing"}, "summary names every rule that can set a step")
        check(sum(limits.values()) == summary["steps"], "step_limits count every step once")
        check(limits["landing"] >= 10 and limits["sliding_speed"] == 0 and limits["dt_max"] == 0,
              "frictionless, no dt_max: steps land on the 10 records, none set by sliding or run.dt_max")

    # A frictional run read while it goes on (SWMR): the records grow; chi = alpha Z_NL + beta Z_L record by record.
    # (phi 0.76: at 0.78 this N = 200 run sits at the shear-jamming edge, and round-off decides whether it jams.)
    with tempfile.TemporaryDirectory() as tmp:
        scene = f"{tmp}/live.toml"
        with open(scene, "w") as f:
            f.write("[system]\nn = 200\nphi = 0.76\n[flow]\nstress = 10.0\n[run]\nstrain_end = 2.0\n"
                    "[output]\nprogress_seconds = 0\n")
        out = f"{tmp}/live"
        proc = subprocess.Popen([thicket, "run", scene, "--out", out, "--threads", "1"], stdout=subprocess.DEVNULL)
        seen = []
        for _ in range(200):
            try:
                h = h5py.File(f"{out}/rheo.h5", "r", libver="latest", swmr=True)
                break
            except OSError:
                time.sleep(0.05)
        d = h["observables/strain/value"]
        while proc.poll() is None and len(seen) < 20:  # until the run ends: records must appear before it does
            d.refresh()
            seen.append(d.shape[0])
            time.sleep(0.2)
        proc.wait()
        h.close()
        check(len(seen) >= 2 and seen[-1] > seen[0], f"a reader sees records grow during the run ({seen})")
        check(proc.returncode == 0, "frictional run completes")
        with h5py.File(f"{out}/rheo.h5", "r") as h:
            o = h["observables"]
            zl, znl, chi = (o[k]["value"][:] for k in ("Z_L", "Z_NL", "chi"))
            check(np.allclose(chi, 0.25 * znl + zl / 3.1, rtol=1e-12, atol=1e-15), "chi = Z_NL/4 + Z_L/Z_J(1) per record")
            check(zl.max() > 0, "locked contacts appear at sigma = 10 sigma0")
            n1, n2, n3 = (o[k]["value"][:] for k in ("contacts_frictionless", "contacts_locked", "contacts_sliding"))
            zla, znla = (o[k]["value"][:] for k in ("Z_L_all", "Z_NL_all"))
            check(np.allclose(zla, 2 * n2 / 200) and np.allclose(znla, 2 * (n1 + n3) / 200),
                  "Z_L_all, Z_NL_all from the state counts")
            check(np.array_equal(zl, o["Z_L_non_rattler"]["value"][:]), "Z_L is the non-rattler average by default")
            steps = list(o["Z_L/step"][:])

            def backbone(i, j, state):  # peel particles with fewer than 2 contacts, independently of the engine
                keep = state >= 1
                i, j, state = i[keep], j[keep], state[keep]
                alive = np.ones(200, bool)
                while True:
                    live = alive[i] & alive[j]
                    degree = np.bincount(i[live], minlength=200) + np.bincount(j[live], minlength=200)
                    drop = alive & (degree < 2)
                    if not drop.any():
                        return alive.sum(), state[live]
                    alive &= ~drop

            with h5py.File(f"{out}/traj.h5", "r") as t:
                snaps = sorted(t["contacts"].keys())
                check(len(snaps) >= 6, f"traj.h5 holds contact snapshots ({len(snaps)})")
                matched = all(
                    round(zla[steps.index(t["contacts"][k].attrs["step"])] * 200 / 2) == (t["contacts"][k]["state"][:] == 2).sum()
                    for k in snaps)
                check(matched, "Z_L_all equals the state-2 count of the matching /contacts snapshot")
                agree = True
                for k in snaps:
                    c = t["contacts"][k]
                    n, st = backbone(c["i"][:], c["j"][:], c["state"][:])
                    r = steps.index(c.attrs["step"])
                    want = 2 * (st == 2).sum() / n if n else 0.0
                    agree &= abs(zl[r] - want) < 1e-12 and o["particles_non_rattler"]["value"][r] == n
                check(agree, "Z_L (non-rattler) equals an independent peel of each /contacts snapshot")
                check(t["particles/trajectory/position/value"].shape == (len(snaps), 200, 3), "positions per snapshot")
            repo = root
            for tool, target in (("contact_network.py", f"{tmp}/net.png"), ("export_xyz.py", f"{tmp}/run.xyz")):
                code = subprocess.run(["/usr/bin/python3", f"{repo}/tools/{tool}", f"{out}/traj.h5", target],
                                      capture_output=True).returncode
                check(code == 0 and os.path.getsize(target) > 1000, f"tools/{tool} writes {os.path.basename(target)}")
            with open(f"{tmp}/run.xyz") as f:
                check(f.readline().strip() == "200" and "Lattice=" in f.readline(), "extended XYZ header")
            code = subprocess.run(["/usr/bin/python3", f"{repo}/tools/live_plot.py", out, "--png", f"{tmp}/live.png"],
                                  capture_output=True).returncode
            check(code == 0 and os.path.getsize(f"{tmp}/live.png") > 1000, "tools/live_plot.py draws eta_r and chi")
            parts = o["stress_hydrodynamic/value"][:] + o["stress_contact/value"][:] + o["stress_solvent/value"][:]
            check(np.allclose(parts, 10.0, rtol=1e-9), "hydrodynamic + contact + solvent = sigma/sigma0")

    # run.particle_order = "spatial" (the default) renumbers the particles inside the engine only: traj.h5, its
    # contacts and the checkpoint's packing (tools/packing_from_run.py) come out in the configuration file's
    # order, the same as with "input" to round-off.
    with tempfile.TemporaryDirectory() as tmp:
        n = 150  # the generator's order is random in space
        subprocess.run([thicket, "init", "-n", str(n), "--phi", "0.76", "--seed", "3", "--format", "thicket", "-o",
                        f"{tmp}/pk.dat"], capture_output=True, check=True)
        with open(f"{tmp}/o.toml", "w") as f:
            f.write('[system]\nconfiguration = "pk.dat"\n[flow]\nstress = 10.0\n[contact]\nmu = 1.0\n[run]\nstrain_end = 0.2\n'
                    "[output]\nprogress_seconds = 0\nsnapshot_interval = 0.1\n")
        traj = {}
        for order in ("spatial", "input"):
            code = subprocess.run([thicket, "run", f"{tmp}/o.toml", "--out", f"{tmp}/{order}", "--threads", "2", "--set",
                                   f'run.particle_order="{order}"'], capture_output=True).returncode
            check(code == 0, f"particle_order {order}: the run completes")
            traj[order] = h5py.File(f"{tmp}/{order}/traj.h5", "r")
        a, b = traj["spatial"]["particles/trajectory"], traj["input"]["particles/trajectory"]
        file_x = np.loadtxt(f"{tmp}/pk.dat", skiprows=3)
        check(np.array_equal(a["position/value"][0], file_x[:, :3]), "spatial order: the first snapshot is the file, in file order")
        check(np.allclose(a["position/value"][-1], b["position/value"][-1], rtol=0, atol=1e-9)
              and np.allclose(a["velocity/value"][-1], b["velocity/value"][-1], rtol=0, atol=1e-6),
              "spatial and input order: the same positions and velocities, particle by particle")
        last = sorted(traj["spatial"]["contacts"].keys())[-1]
        ca, cb = traj["spatial"]["contacts"][last], traj["input"]["contacts"][last]
        pairs = lambda c: sorted(zip(c["i"][:].tolist(), c["j"][:].tolist()))
        check(len(pairs(ca)) > 0 and pairs(ca) == pairs(cb) and all(i < j for i, j in pairs(ca)),
              "spatial and input order: the same contacts, i < j in file indices")
        key = lambda c: np.lexsort((c["j"][:], c["i"][:]))
        check(np.allclose(ca["tangential_force"][:][key(ca)], cb["tangential_force"][:][key(cb)], atol=1e-6),
              "the tangential force turns with a contact's relabelled pair")
        for t in traj.values():
            t.close()
        repo = root
        subprocess.run(["/usr/bin/python3", f"{repo}/tools/packing_from_run.py", f"{tmp}/spatial", f"{tmp}/back.dat"],
                       capture_output=True)
        with h5py.File(f"{tmp}/spatial/checkpoint.h5", "r") as h:
            labels = h["dynamics/label"][:]
        back = np.loadtxt(f"{tmp}/back.dat", skiprows=3)
        with h5py.File(f"{tmp}/input/traj.h5", "r") as t:
            final = t["particles/trajectory/position/value"][-1]
        check(sorted(labels.tolist()) == list(range(n)) and labels.tolist() != list(range(n)),
              "the checkpoint keeps the engine's order and its labels")
        check(np.allclose(back[:, :3], final, atol=1e-9), "tools/packing_from_run.py writes the packing in file order")

    finish("output contract")
