#!/usr/bin/python3
"""Faults: SIGKILL at 10 random moments, each followed by --resume, reproduces the uninterrupted run
bit for bit; the numerical guards stop a run with status 2, the step and the reason, and leave a checkpoint
from before the failure that resumes (with the limit relaxed) to the end; a full disk (a small tmpfs) ends the
run with a clear message, status write_failed and a readable checkpoint, and the run continues once there
is room; a read-only output directory and an unreadable scene are refused up front with exit 1.
The mount cases need root and mount rights; without them they say so and are skipped."""
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np


def test_faults(thicket, root, validate):
    failures, passed, skipped = [], [], []


    def check(cond, what):
        print(("ok   " if cond else "FAIL ") + what, flush=True)
        (passed if cond else failures).append(what)


    def run(*args, **kw):
        return subprocess.run([thicket, "run", *args], capture_output=True, text=True, **kw)


    def summary(d):
        with open(f"{d}/summary.json") as f:
            return json.load(f)


    def identical(a, b):
        with h5py.File(f"{a}/checkpoint.h5") as x, h5py.File(f"{b}/checkpoint.h5") as y:
            for k in ("dynamics/position", "dynamics/pair_stretch", "dynamics/pair_state", "loop/step"):
                if not np.array_equal(x[k][()], y[k][()]):
                    return f"checkpoint {k}"
        with h5py.File(f"{a}/rheo.h5", "r", libver="latest", swmr=True) as x, \
                h5py.File(f"{b}/rheo.h5", "r", libver="latest", swmr=True) as y:
            for name in x["observables"]:
                if not np.array_equal(x[f"observables/{name}/value"][:], y[f"observables/{name}/value"][:], equal_nan=True):
                    return f"rheo.h5 {name}"
        return ""


    def mount_tmpfs(path, size, readonly=False):
        os.makedirs(path, exist_ok=True)
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", path], capture_output=True)
        if r.returncode != 0:
            return False
        if readonly:
            os.makedirs(f"{path}/out", exist_ok=True)
            subprocess.run(["mount", "-o", "remount,ro", path], check=True)
        return True


    work = tempfile.mkdtemp(prefix=f"thicket_faults_{os.getpid()}_")
    mounts = []
    try:
        scene = f"{work}/s.toml"
        with open(scene, "w") as f:
            f.write("[system]\nn = 120\nphi = 0.74\n[flow]\nstress = 3.0\n[contact]\nmu = 1.0\n[run]\nstrain_end = 0.3\n"
                    "[output]\nprogress_seconds = 0\ncheckpoint_steps = 150\nsnapshot_interval = 0.05\n")

        # 1. SIGKILL at random moments, then --resume
        ref = f"{work}/ref"
        t0 = time.time()
        r = run(scene, "--out", ref)
        duration = time.time() - t0
        check(r.returncode == 0, f"the reference run completes ({duration:.1f} s)")
        rng = random.Random(20261213)
        resumed = 0
        for trial in range(10):
            d = f"{work}/k{trial}"
            p = subprocess.Popen([thicket, "run", scene, "--out", d], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            if trial % 2:  # after the first checkpoint, wherever it lands on a loaded machine
                while not os.path.exists(f"{d}/checkpoint.h5") and p.poll() is None:
                    time.sleep(0.005)
                time.sleep(rng.uniform(0.0, 0.4) * duration)
            else:
                time.sleep(rng.uniform(0.1, 0.9) * duration)
            p.send_signal(signal.SIGKILL)
            p.wait()
            if os.path.exists(f"{d}/checkpoint.h5"):
                r = run("--resume", d)
                resumed += 1
            else:  # killed before the first checkpoint: what a sweep does, start again
                r = run(scene, "--out", d, "--overwrite")
            diff = identical(ref, d) if r.returncode == 0 else f"exit {r.returncode}: {r.stderr[-200:]}"
            check(diff == "", f"SIGKILL trial {trial}: the continued run equals the uninterrupted one {diff}")
        check(resumed >= 5, f"at least 5 of the 10 kills landed after a checkpoint ({resumed})")

        # 2. numerical guards: overlap runaway and step collapse stop with status 2, step and reason, and a checkpoint
        d = f"{work}/overlap"
        r = run(scene, "--out", d, "--set", "run.overlap_limit=0.001")
        s = summary(d)
        check(r.returncode == 2 and s["status"] == "overlap" and "at step" in s["reason"], f"overlap guard: {s['reason']}")
        check(s.get("checkpoint_step", -1) >= 0 and os.path.exists(f"{d}/checkpoint.h5"), "a checkpoint from before it")
        r = run("--resume", d, "--set", "run.overlap_limit=0.2")
        check(r.returncode == 0 and summary(d)["status"] == "completed",
              f"resumed with the limit relaxed it completes {r.stderr[-200:]}")
        d = f"{work}/collapse"
        r = run(scene, "--out", d, "--set", "run.dt_min=10")
        s = summary(d)
        check(r.returncode == 2 and s["status"] == "timestep_collapse" and "step 0" in s["reason"],
              f"a step below run.dt_min stops the run: {s['reason']}")

        # 3. full disk
        small = f"{work}/small"
        if mount_tmpfs(small, "1200k"):
            mounts.append(small)
            with open(f"{work}/disk.toml", "w") as f:
                f.write("[system]\nn = 100\nphi = 0.72\n[run]\nstrain_end = 2.0\n[output]\nprogress_seconds = 0\n"
                        "snapshot_interval = 0.01\ncheckpoint_steps = 100\n")
            r = run(f"{work}/disk.toml", "--out", f"{small}/run")
            s = summary(f"{small}/run")
            check(r.returncode == 2 and s["status"] == "write_failed" and "disk full" in r.stderr and
                  "--resume" in r.stderr, f"a full disk ends the run with a clear message: {r.stderr.strip()[-160:]}")
            with h5py.File(f"{small}/run/checkpoint.h5") as h:
                check(h["format_version"][()] >= 1 and h["loop/step"][()] > 0, "its checkpoint is intact")
            shutil.copytree(f"{small}/run", f"{work}/roomy")
            r = run("--resume", f"{work}/roomy")
            check(r.returncode == 0 and summary(f"{work}/roomy")["status"] == "completed", "with room it continues")
        else:
            skipped.append("full disk (no mount rights)")

        # 4. refused up front: a read-only output directory, an unreadable scene
        ro = f"{work}/ro"
        if mount_tmpfs(ro, "100k", readonly=True):
            mounts.append(ro)
            r = run(scene, "--out", f"{ro}/out")
            check(r.returncode == 1 and "not writable" in r.stderr and not os.path.exists(f"{ro}/out/rheo.h5"),
                  f"a read-only output directory is refused: {r.stderr.strip()}")
        else:
            skipped.append("read-only output (no mount rights)")
        secret = f"{work}/secret"
        os.makedirs(secret)
        shutil.copy(scene, secret)
        os.chmod(secret, 0o700)
        if os.geteuid() == 0 and shutil.which("setpriv"):
            os.chmod(work, 0o755)
            r = subprocess.run(["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", thicket, "run",
                                f"{secret}/s.toml", "--out", f"{work}/nobody"], capture_output=True, text=True)
            check(r.returncode == 1 and "could not be opened" in r.stderr and not os.path.exists(f"{work}/nobody"),
                  f"an unreadable scene is refused: {r.stderr.strip()}")
        else:
            skipped.append("unreadable input (needs root and setpriv)")
    finally:
        for m in mounts:
            subprocess.run(["umount", m])
        shutil.rmtree(work, ignore_errors=True)

    for s in skipped:
        print(f"skipped: {s}")
    print(f"faults: {len(passed)} passed, {len(failures)} failed, {len(skipped)} skipped")
    assert not failures, failures
