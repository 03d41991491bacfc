#!/usr/bin/python3
"""Writes the particles of a run's checkpoint as a packing in the project's format (readable by
system.configuration): used for the benchmark start-up packings (bench/packings/).
    /usr/bin/python3 tools/packing_from_run.py RUN_DIR OUT.dat"""
import sys

import h5py

if len(sys.argv) != 3:
    sys.exit(__doc__)
with h5py.File(f"{sys.argv[1]}/checkpoint.h5", "r") as h:
    d = h["dynamics"]
    x, a, box = d["position"][:], d["radius"][:], d["box"][:]
    if "label" in d and d["label"].size == len(a):  # run.particle_order = "spatial": back to input order
        order = d["label"][:]
        x[order], a[order] = x.copy(), a.copy()
    dim, strain = int(d["dimension"][()]), float(d["strain"][()])
with open(sys.argv[2], "w") as f:
    f.write("# thicket-packing 1\n# dimension n lx ly lz offset strain, then x y z a\n")
    f.write(f"{dim} {len(a)} {box[0]!r} {box[1]!r} {box[2]!r} {box[3]!r} {strain!r}\n")
    for p, r in zip(x, a):
        f.write(f"{p[0]!r} {p[1]!r} {p[2]!r} {r!r}\n")
print(f"wrote {sys.argv[2]}: {dim}D, N = {len(a)}, strain {strain:.4g}")
