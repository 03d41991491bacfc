#!/usr/bin/python3
"""Plots eta_r and chi of a run while it goes on (HDF5 SWMR reader).
    /usr/bin/python3 tools/live_plot.py RUN_DIR [--every 2] [--png out.png]   (--png: draw once and exit)"""
import argparse
import h5py, matplotlib
ap = argparse.ArgumentParser(); ap.add_argument("run"); ap.add_argument("--every", type=float, default=2.0)
ap.add_argument("--png"); a = ap.parse_args()
if a.png: matplotlib.use("Agg")
import matplotlib.pyplot as plt
f = h5py.File(f"{a.run}/rheo.h5", "r", libver="latest", swmr=True)  # readable while the run writes
obs = {k: f[f"observables/{k}/value"] for k in ("strain", "viscosity", "chi")}
fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
while True:
    for d in obs.values(): d.refresh()  # see the records written since the last look
    n = min(d.shape[0] for d in obs.values())
    top.cla(); bottom.cla(); top.semilogy(obs["strain"][:n], obs["viscosity"][:n]); top.set_ylabel("eta_r")
    bottom.plot(obs["strain"][:n], obs["chi"][:n]); bottom.set_ylabel("chi"); bottom.set_xlabel("strain")
    if a.png: fig.savefig(a.png, dpi=100); break
    plt.pause(a.every)
