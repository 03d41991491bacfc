"""Scene text shared by the bench scripts (bench/frontier.py, bench/stability_map.py)."""
import os
import re


def from_packing(scene, packing):
    """The scene with its generated packing (the system.n, phi and seed lines) replaced by
    system.configuration = PACKING; a scene without those lines is an error, not a silent fresh packing."""
    out, count = re.subn(r"n = \S+\nphi = \S+\nseed = \S+\n", f'configuration = "{os.path.abspath(packing)}"\n', scene)
    if count != 1:
        raise ValueError("the scene has no n/phi/seed lines to replace with a packing")
    return out
