"""Scene text and runs shared by the bench scripts (bench/frontier.py, bench/stability_map.py, bench/side_by_side.py,
bench/solver_crossover.py)."""
import os
import re
import time
from thicket_tools import require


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
    require(thicket, "run", scene, "--out", out, "--overwrite", "--threads", threads, what=f"thicket in {out}")
    return time.monotonic() - t0
