#!/usr/bin/python3
"""Files of a killed run open in every reader: a run killed with SIGKILL leaves rheo.h5 and
rigidity.h5 marked open by their SWMR writer, which plain h5py and h5dump refuse; `thicket repair DIR` makes
them ordinary files again with every flushed record, says what it found, and refuses a directory a live run
is writing; `run --resume` and `analyze` repair on their way."""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py

from checks import check, finish  # noqa: E402


SCENE = """[system]
n = 200
phi = 0.76
[flow]
stress = 3.0
[run]
strain_end = 50.0
transient = 0.0
[output]
interval = 0.002
progress_seconds = 0
checkpoint_steps = 200
snapshot_interval = 0.05
[analysis]
rigidity_interval = 0.01
"""


def test_repair(thicket, root, validate):


    def opens_plainly(path):
        try:
            with h5py.File(path, "r") as h:
                return len(h["observables/strain/value"]) if "observables" in h else -1
        except OSError:
            return None



    work = tempfile.mkdtemp(prefix=f"thicket_repair_{os.getpid()}_")
    try:
        scene = os.path.join(work, "scene.toml")
        with open(scene, "w") as f:
            f.write(SCENE)
        run = os.path.join(work, "run")

        def start():
            shutil.rmtree(run, ignore_errors=True)  # nothing of the run before may pass for this one's files
            return subprocess.Popen([thicket, "run", scene, "--out", run, "--overwrite", "--threads", "1"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

        def wait_for_checkpoint(p):
            for _ in range(600):
                if os.path.exists(f"{run}/checkpoint.h5") and os.path.getsize(f"{run}/rheo.h5") > 20000:
                    return True
                time.sleep(0.1)
            return False

        p = start()
        check(wait_for_checkpoint(p), "the run wrote records and a checkpoint")
        r = subprocess.run([thicket, "repair", run], capture_output=True, text=True)
        check(r.returncode == 1 and "a run is writing here now" in r.stderr,
              f"repair refuses the directory of a live run (exit {r.returncode}: {r.stderr.strip()})")
        p.send_signal(signal.SIGKILL)
        p.wait()
        check(opens_plainly(f"{run}/rheo.h5") is None, "after SIGKILL plain h5py refuses rheo.h5 (the bug being fixed)")
        r = subprocess.run([thicket, "repair", run], capture_output=True, text=True)
        check(r.returncode == 0 and "rheo.h5: left open by a killed writer: repaired" in r.stdout,
              f"thicket repair says what it found and did: {r.stdout.strip()!r}")
        for name in ("rheo.h5", "rigidity.h5", "traj.h5"):
            n = opens_plainly(f"{run}/{name}")
            check(n is not None, f"plain h5py opens {name} after the repair ({n} records)")
            if shutil.which("h5dump"):
                d = subprocess.run(["h5dump", "-H", f"{run}/{name}"], capture_output=True, text=True)
                check(d.returncode == 0, f"h5dump -H reads {name} (exit {d.returncode})")
        with h5py.File(f"{run}/rheo.h5", "r") as h:
            strain = h["observables/strain/value"][:]
        check(len(strain) > 5 and all(b > a for a, b in zip(strain, strain[1:])), f"the flushed records are all there ({len(strain)})")
        r = subprocess.run([thicket, "repair", run], capture_output=True, text=True)
        check(r.returncode == 0 and r.stdout.count("closed cleanly") == 3, "a second repair finds nothing to do")

        # run --resume repairs on its way
        p = start()
        wait_for_checkpoint(p)
        time.sleep(0.3)
        p.send_signal(signal.SIGKILL)
        p.wait()
        r = subprocess.run([thicket, "run", "--resume", run, "--set", "run.strain_end=0.001"], capture_output=True, text=True)
        check("left open by a killed run; repaired" in r.stderr and opens_plainly(f"{run}/rheo.h5") is not None,
              f"run --resume repairs on its way (exit {r.returncode})")

        # analyze repairs on its way
        p = start()
        wait_for_checkpoint(p)
        p.send_signal(signal.SIGKILL)
        p.wait()
        r = subprocess.run([thicket, "analyze", run, "--out", os.path.join(work, "analysis")], capture_output=True, text=True)
        check(r.returncode == 0 and "repaired" in r.stderr and opens_plainly(f"{run}/rheo.h5") is not None,
              f"analyze repairs on its way (exit {r.returncode}: {r.stderr.strip()[-200:]})")
        r = subprocess.run([thicket, "repair", os.path.join(work, "nothing")], capture_output=True, text=True)
        check(r.returncode == 1 and "no such run directory" in r.stderr, "a missing directory is exit 1 with a message")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("repair")
