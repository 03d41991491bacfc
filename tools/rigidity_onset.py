#!/usr/bin/python3
"""Where the largest rigid cluster rises, from every pebble-game snapshot of a 2D sweep rather than from
one median per state point. The paper reads chi_p off the median S_max/N of each point; a point whose
network grows rigid does not flow for long (it shear-jams), so its median stays small and the rise can be
missed. This pools the snapshots of every run of SWEEP_DIR/summary.csv, flowing and jammed alike, each
with the chi streamed at the same step (rheo.h5 `chi`, the analyzer's chosen average), bins them in chi and
prints per bin: the snapshots, the median S_max/N, and the spanning fraction (the share of snapshots whose
largest cluster holds at least --threshold of the particles). chi_p is where the spanning fraction first
reaches 1/2, linear between bin centres (the percolation threshold's usual definition), per mu and pooled.
Writes SWEEP_DIR/rigidity_onset.json and SWEEP_DIR/rigidity_onset.png.
    /usr/bin/python3 tools/rigidity_onset.py SWEEP_DIR [--bin 0.02] [--threshold 0.5] [--min-strain 0.1]"""
import argparse
import csv
import json
import math
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from figures import chi_p  # noqa: E402  (the first crossing of a level, linear between points)


def snapshots(run_dir, min_strain):
    """(chi, S_max/N) of each rigidity snapshot at or past min_strain; and how many had no chi at their step."""
    with h5py.File(os.path.join(run_dir, "rigidity.h5"), "r") as r, h5py.File(os.path.join(run_dir, "rheo.h5"), "r") as h:
        steps = r["observables/s_max_fraction/step"][:]
        s_max = r["observables/s_max_fraction/value"][:]
        strain = r["observables/strain/value"][:]
        chi_at = dict(zip(h["observables/chi/step"][:].tolist(), h["observables/chi/value"][:].tolist()))
    out, unmatched = [], 0
    for step, s, e in zip(steps.tolist(), s_max.tolist(), strain.tolist()):
        if e < min_strain:
            continue
        if step in chi_at:
            out.append((chi_at[step], s))
        else:
            unmatched += 1
    return out, unmatched


def onset(points, width, threshold):
    """Bins of chi: per bin its centre, snapshots, median S_max/N and spanning fraction; chi_p from them."""
    if not points:
        return {"snapshots": 0, "bins": [], "chi_p": None}
    chi = np.array([p[0] for p in points])
    s = np.array([p[1] for p in points])
    lo = math.floor(chi.min() / width) * width
    bins = []
    for k in range(int(math.ceil((chi.max() - lo) / width)) + 1):
        a = lo + k * width
        inside = (chi >= a) & (chi < a + width)
        if inside.any():
            bins.append({"chi": round(a + width / 2, 6), "snapshots": int(inside.sum()),
                         "median": float(np.median(s[inside])), "spanning_fraction": float(np.mean(s[inside] >= threshold))})
    above = chi[s >= threshold]
    return {"snapshots": len(points), "bins": bins,
            "chi_p": chi_p([(b["chi"], b["spanning_fraction"]) for b in bins], 0.5),
            "lowest_chi_spanning": float(above.min()) if above.size else None,
            "largest_s_max_fraction": float(s.max())}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir")
    ap.add_argument("--bin", type=float, default=0.02, help="width of the chi bins (default 0.02)")
    ap.add_argument("--threshold", type=float, default=0.5, help="S_max/N that counts as spanning (default 0.5)")
    ap.add_argument("--min-strain", type=float, default=0.1, help="leave out snapshots before this strain (default 0.1: the start from rest)")
    a = ap.parse_args()
    if not a.bin > 0 or not 0 < a.threshold <= 1:
        sys.exit("error: --bin must be > 0 and --threshold in (0, 1]")
    summary = os.path.join(a.sweep_dir, "summary.csv")
    if not os.path.exists(summary):
        sys.exit(f"error: {summary}: no summary.csv (run thicket sweep, or thicket sweep --collect)")
    with open(summary, newline="") as f:
        rows = list(csv.DictReader(f))
    per_mu, runs, unmatched, missing = {}, 0, 0, []
    for r in rows:
        if r.get("d") != "2":
            sys.exit(f"error: {summary}: rigid clusters are 2D only (a row has d = {r.get('d')})")
        run_dir = os.path.join(a.sweep_dir, r.get("run_dir", ""))
        if not r.get("run_dir") or not os.path.exists(os.path.join(run_dir, "rigidity.h5")):
            missing.append(r.get("run_dir") or "?")
            continue
        pts, u = snapshots(run_dir, a.min_strain)
        per_mu.setdefault(float(r["mu"]), []).extend(pts)
        runs += 1
        unmatched += u
    if not runs:
        sys.exit(f"error: {a.sweep_dir}: no run directory with rigidity.h5 (analysis.rigidity_interval = 0?)")
    result = {"sweep": os.path.abspath(a.sweep_dir), "runs": runs, "runs_without_rigidity": missing,
              "snapshots_without_chi": unmatched, "bin": a.bin, "threshold": a.threshold, "min_strain": a.min_strain,
              "per_mu": {f"{mu:g}": onset(p, a.bin, a.threshold) for mu, p in sorted(per_mu.items())},
              "pooled": onset([x for p in per_mu.values() for x in p], a.bin, a.threshold)}
    with open(os.path.join(a.sweep_dir, "rigidity_onset.json"), "w") as f:
        json.dump(result, f, indent=1)

    fig, ax = plt.subplots(figsize=(5.5, 4))
    for k, (mu, p) in enumerate(sorted(per_mu.items())):
        ax.plot([x[0] for x in p], [x[1] for x in p], ".", ms=2, alpha=0.3, color=f"C{k}", label=f"μ = {mu:g}, snapshots")
    pooled = result["pooled"]
    ax.plot([b["chi"] for b in pooled["bins"]], [b["median"] for b in pooled["bins"]], "k-", label="median per bin")
    ax.plot([b["chi"] for b in pooled["bins"]], [b["spanning_fraction"] for b in pooled["bins"]], "k--",
            label=f"share with S_max/N ≥ {a.threshold:g}")
    if pooled["chi_p"] is not None:
        ax.axvline(pooled["chi_p"], color="r", lw=1, label=f"χ_p = {pooled['chi_p']:.3f}")
    chis = [x[0] for p in per_mu.values() for x in p]
    ax.set_xlim(np.percentile(chis, 2) - 0.02, max(chis) + 0.02)  # the few snapshots without contacts sit at 0
    ax.set_xlabel("χ (at the snapshot)")
    ax.set_ylabel("S_max / N")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.sweep_dir, "rigidity_onset.png"), dpi=130)

    print(f"{runs} runs, {pooled['snapshots']} snapshots ({unmatched} without chi at their step)")
    for name, o in list(result["per_mu"].items()) + [("all", pooled)]:
        cp = "not reached" if o["chi_p"] is None else f"{o['chi_p']:.3f}"
        print(f"mu {name}: chi_p {cp}; lowest chi of a spanning snapshot "
              f"{'-' if o['lowest_chi_spanning'] is None else round(o['lowest_chi_spanning'], 3)}")
    print("chi bin  snapshots  median S_max/N  spanning share (pooled)")
    for b in pooled["bins"]:
        print(f"{b['chi']:.3f}  {b['snapshots']:5d}  {b['median']:.3f}  {b['spanning_fraction']:.2f}")


if __name__ == "__main__":
    main()
