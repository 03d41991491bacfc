#!/usr/bin/python3
"""Draws a contact-network snapshot (docs/analysis.md §6.9) in the flow-gradient (x-z) plane: particles as
circles, locked contacts (state 2) as thick red bonds, non-locked (1, 3) as thin blue ones, the box with its
Lees-Edwards shift. A 3D run is drawn as a slice: the particles whose centres lie within --slab of the
box's mid-plane in y (vorticity), as their cross-sections there, and the contacts between two of them.
    /usr/bin/python3 tools/contact_network.py RUN_DIR/traj.h5 OUT.png [--frame K] [--slab W]"""
import argparse

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.patches import Circle


def draw_network(ax, traj, frame=-1, slab=None):
    """Draws snapshot `frame` of traj.h5 on ax; returns (locked, non-locked) contact counts drawn, the
    snapshot's index and the box's aspect. In 3D only the slice |y - ly/2| < slab (default: the largest
    radius) is drawn."""
    with h5py.File(traj, "r") as h:
        t = h["particles/trajectory"]
        k = frame if frame >= 0 else t["position/value"].shape[0] + frame
        x = t["position/value"][k]
        r = t["radius"][:]
        edges = t["box/edges/value"][k]
        lx, ly, lz = edges[0][0], edges[1][1], edges[2][2]
        three_d = int(t["box"].attrs.get("thicket_dimension", 2)) == 3
        offset = t["box/lees_edwards_offset/value"][k][0]
        c = h[f"contacts/{k:06d}"]
        i, j, state = c["i"][:], c["j"][:], c["state"][:]
    shown = np.ones(len(r), dtype=bool)
    section = r.copy()
    if three_d:
        half = slab if slab is not None else float(r.max())
        dy = x[:, 1] - ly / 2
        dy -= ly * np.round(dy / ly)
        shown = np.abs(dy) < half
        section = np.sqrt(np.clip(r**2 - dy**2, 0, None))  # a centre off the plane by more than r: a dot
        section[shown & (section < 0.15 * r)] = 0.15 * r[shown & (section < 0.15 * r)]
        keep = shown[i] & shown[j]
        i, j, state = i[keep], j[keep], state[keep]
        ax.set_title(f"slice |y - ly/2| < {half:g}")
    ax.add_collection(PatchCollection([Circle((x[n][0], x[n][2]), section[n]) for n in np.flatnonzero(shown)],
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
    ap.add_argument("--slab", type=float, help="3D: half-width of the slice in y (default: the largest radius)")
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(7, 7))
    locked, other, k, _ = draw_network(ax, a.traj, a.frame, a.slab)
    where = f" ({ax.get_title()})" if ax.get_title() else ""
    ax.set_title(f"snapshot {k}{where}: {locked} locked, {other} non-locked")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
