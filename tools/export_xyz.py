#!/usr/bin/python3
"""Exports traj.h5 snapshots to extended XYZ (OVITO, ASE): one frame per snapshot, with radius, velocity and
the box as a Lattice whose third vector carries the Lees-Edwards offset. Every particle's species is X
(ASE's dummy element: these are not atoms), with an integer size_class (0 small, 1 large) to colour by.
    /usr/bin/python3 tools/export_xyz.py RUN_DIR/traj.h5 OUT.xyz [--frame K]   (default: every frame)"""
import argparse

import h5py

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("traj")
ap.add_argument("out")
ap.add_argument("--frame", type=int, default=None)
a = ap.parse_args()
with h5py.File(a.traj, "r") as h, open(a.out, "w") as out:
    t = h["particles/trajectory"]
    x, v, r = t["position/value"], t["velocity/value"], t["radius"][:]
    edges, offset, strain = t["box/edges/value"], t["box/lees_edwards_offset/value"], t["box/strain/value"]
    frames = range(x.shape[0]) if a.frame is None else [a.frame]
    for k in frames:
        lx, ly, lz = edges[k][0][0], edges[k][1][1], edges[k][2][2]
        monolayer = "thicket_dimension" in t["box"].attrs and t["box"].attrs["thicket_dimension"] == 2 or ly == 0
        ly_out = 2 * r.max() if monolayer else ly  # a monolayer: a slab one diameter thick
        out.write(f"{len(r)}\n")
        out.write(f'Lattice="{lx} 0 0 0 {ly_out} 0 {offset[k][0]} 0 {lz}" Properties=species:S:1:pos:R:3:radius:R:1:'
                  f'velo:R:3:size_class:I:1 Time={t["position/time"][k]} strain={strain[k][0]} '
                  f'pbc="T {"F" if monolayer else "T"} T"\n')
        for i in range(len(r)):
            p, u = x[k][i], v[k][i]
            out.write(f"X {p[0]:.10g} {p[1]:.10g} {p[2]:.10g} {r[i]:.10g} "
                      f"{u[0]:.8g} {u[1]:.8g} {u[2]:.8g} {0 if r[i] == r.min() else 1}\n")
print(f"wrote {a.out}")
