"""Scene text and runs shared by the bench scripts (bench/frontier.py, bench/stability_map.py, bench/side_by_side.py,
bench/solver_crossover.py)."""
import os
import re
import subprocess
import sys
import time


def from_packing(scene, packing):
    """The scene with its generated packing (the system.n, phi and seed lines) replaced by
    system.configuration = PACKING; a scene without those lines is an error, not a silent fresh packing."""
    out, count = re.subn(r"n = \S+\nphi = \S+\nseed = \S+\n", f'configuration = "{os.path.abspath(packing)}"\n', scene)
    if count != 1:
        raise ValueError("the scene has no n/phi/seed lines to replace with a packing")
    return out


def timed_run(thicket, scene, out, threads):
    """thicket run SCENE --out OUT on THREADS threads: its wall seconds; a failed run stops the script with its
    exit code and the end of its error output."""
    t0 = time.monotonic()
    r = subprocess.run([thicket, "run", scene, "--out", out, "--overwrite", "--threads", str(threads)],
                       capture_output=True, text=True)
    wall = time.monotonic() - t0
    if r.returncode != 0:
        sys.exit(f"thicket failed in {out} (exit {r.returncode}): {r.stderr.strip()[-400:]}")
    return wall
