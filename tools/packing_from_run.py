#!/usr/bin/python3
"""Writes the state of a run's checkpoint as a packing: the particles in the project's format (readable by
system.configuration; used for the benchmark start-up packings, bench/packings/), or, with --lfdem-binary,
LF_DEM's binary configuration (format 2) with every contact's tangential and rolling springs, so that
`LF_DEM -n -s ... OUT.bin PARAMS` continues the very state thicket stopped in (docs/physics-choices.md,
stopped flows: LF_DEM run on the state a thicket run arrested in).
    /usr/bin/python3 tools/packing_from_run.py RUN_DIR OUT [--lfdem-binary]"""
import argparse
import struct
import sys

import h5py
import numpy as np


def read_state(run_dir):
    """Positions, radii, box, dimension, strain and contacts (i, j, stretch, rolling stretch) in input order."""
    with h5py.File(f"{run_dir}/checkpoint.h5", "r") as h:
        d = h["dynamics"]
        x, a, box = d["position"][:], d["radius"][:], d["box"][:]
        dim, strain = int(d["dimension"][()]), float(d["strain"][()])
        first, second, state = d["pair_first"][:], d["pair_second"][:], d["pair_state"][:]
        stretch = d["pair_stretch"][:]
        rolling = d["pair_rolling_stretch"][:] if "pair_rolling_stretch" in d else np.zeros((0, 3))
        label = d["label"][:] if "label" in d and d["label"].size == len(a) else np.arange(len(a))
    if len(rolling) != len(first):
        rolling = np.zeros_like(stretch)
    # run.particle_order = "spatial": particle k of the checkpoint is particle label[k] of the input
    xs, as_ = np.empty_like(x), np.empty_like(a)
    xs[label], as_[label] = x, a
    contacts = []
    for k in np.nonzero(state >= 1)[0]:
        i, j, s, r = int(label[first[k]]), int(label[second[k]]), stretch[k], rolling[k]
        if i > j:  # LF_DEM's pair (p0 < p1): the stretches are those of p1 relative to p0
            i, j, s, r = j, i, -s, -r
        contacts.append((i, j, s, r))
    contacts.sort(key=lambda c: (c[0], c[1]))
    return xs, as_, box, dim, strain, contacts


def write_thicket(path, x, a, box, dim, strain):
    with open(path, "w") as f:
        f.write("# thicket-packing 1\n# dimension n lx ly lz offset strain, then x y z a\n")
        f.write(f"{dim} {len(a)} {box[0]!r} {box[1]!r} {box[2]!r} {box[3]!r} {strain!r}\n")
        for p, r in zip(x, a):
            f.write(f"{p[0]!r} {p[1]!r} {p[2]!r} {r!r}\n")


def write_lfdem_binary(path, x, a, box, dim, contacts):
    """LF_DEM Configuration.h, bin_format_base_new: -1, 2, np, vf, lx, ly, lz, LE displacement x and y, np x
    (x, y, z, a), the contact count, then per contact p0, p1 (unsigned) and disp_tan, disp_rolling."""
    lx, ly, lz, offset = box
    volume = lx * lz if dim == 2 else lx * ly * lz
    vf = (np.pi * (a ** 2).sum() if dim == 2 else 4 / 3 * np.pi * (a ** 3).sum()) / volume
    with open(path, "wb") as f:
        f.write(struct.pack("<iii", -1, 2, len(a)))
        f.write(struct.pack("<6d", vf, lx, ly, lz, offset, 0.0))
        for p, r in zip(x, a):
            f.write(struct.pack("<4d", p[0], p[1], p[2], r))
        f.write(struct.pack("<I", len(contacts)))
        for i, j, s, r in contacts:
            f.write(struct.pack("<II6d", i, j, *s, *r))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run_dir")
    p.add_argument("out")
    p.add_argument("--lfdem-binary", action="store_true", help="LF_DEM's binary configuration, with the springs")
    args = p.parse_args()
    try:
        x, a, box, dim, strain, contacts = read_state(args.run_dir)
    except (OSError, KeyError) as e:
        sys.exit(f"{args.run_dir}: no readable checkpoint.h5 ({e})")
    if args.lfdem_binary:
        write_lfdem_binary(args.out, x, a, box, dim, contacts)
        print(f"wrote {args.out}: LF_DEM binary configuration, {dim}D, N = {len(a)}, {len(contacts)} contacts "
              f"with their springs, from strain {strain:.4g} (LF_DEM restarts its strain count at 0)")
    else:
        write_thicket(args.out, x, a, box, dim, strain)
        print(f"wrote {args.out}: {dim}D, N = {len(a)}, strain {strain:.4g}")


if __name__ == "__main__":
    main()
