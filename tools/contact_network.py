#!/usr/bin/python3
"""Draws a contact-network snapshot of a 2D run (docs/analysis.md §6.9): particles as circles, locked contacts
(state 2) as thick red bonds, non-locked (1, 3) as thin blue ones, the box with its Lees-Edwards shift.
    /usr/bin/python3 tools/contact_network.py RUN_DIR/traj.h5 OUT.png [--frame K]   (default: the last)"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Circle


def draw_network(ax, traj, frame=-1):
    """Draws snapshot `frame` of traj.h5 on ax; returns (locked, non-locked) contact counts."""
    with h5py.File(traj, "r") as h:
        t = h["particles/trajectory"]
        k = frame if frame >= 0 else t["position/value"].shape[0] + frame
        x = t["position/value"][k]
        r = t["radius"][:]
        lx, lz = t["box/edges/value"][k][0][0], t["box/edges/value"][k][2][2]
        offset = t["box/lees_edwards_offset/value"][k][0]
        c = h[f"contacts/{k:06d}"]
        i, j, state = c["i"][:], c["j"][:], c["state"][:]
    ax.add_collection(PatchCollection([Circle((x[n][0], x[n][2]), r[n]) for n in range(len(r))],
                                      facecolor="0.9", edgecolor="0.6", linewidth=0.3))
    for locked, color, width in ((False, "tab:blue", 0.6), (True, "red", 2.2)):
        segs = []
        for a_, b_, s in zip(i, j, state):
            if (s == 2) != locked:
                continue
            p, q = x[a_][[0, 2]].copy(), x[b_][[0, 2]].copy()
            dz = q[1] - p[1]  # minimum image across the sheared boundary, as the engine takes it
            if dz > lz / 2:
                q[1] -= lz
                q[0] -= offset
            elif dz < -lz / 2:
                q[1] += lz
                q[0] += offset
            q[0] -= lx * round((q[0] - p[0]) / lx)
            segs.append([p, q])
        ax.add_collection(LineCollection(segs, colors=color, linewidths=width))
    ax.plot([0, lx, lx, 0, 0], [0, 0, lz, lz, 0], "k-", linewidth=0.8)
    ax.plot([offset, offset], [lz, lz * 1.02], "k-", linewidth=1.5)  # where the top image's origin sits
    ax.set_xlim(-0.05 * lx, 1.05 * lx)
    ax.set_ylim(-0.05 * lz, 1.07 * lz)
    ax.set_aspect("equal")
    ax.set_xlabel("x (flow)")
    ax.set_ylabel("z (gradient)")
    return int((state == 2).sum()), int((state != 2).sum()), k, lz / lx


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("traj")
    ap.add_argument("out")
    ap.add_argument("--frame", type=int, default=-1)
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(7, 7))
    locked, other, k, _ = draw_network(ax, a.traj, a.frame)
    ax.set_title(f"snapshot {k}: {locked} locked, {other} non-locked")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
