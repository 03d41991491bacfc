#!/usr/bin/python3
"""eta_r against 1 - chi for the flow curves of other models (the repulsive-force model, rolling friction),
over the 2D study's critical-load-model points and their power law (theoretical alpha, beta, as figure 5
draws them): do the new models fall on the paper's curve? For a run with rolling friction the points are
drawn twice, with the paper's chi and with chi + gamma Z_RL (gamma = 1/6, the constraint count of
docs/analysis.md; Z_RL is the time average of rheo.h5's Z_RL over the run's steady window).

    /usr/bin/python3 tools/model_collapse.py LABEL=FLOW_CURVE_DIR [LABEL=DIR ...]
        [--study examples/study-2d/results/summary.csv] [--out docs/models_collapse.png] [--gamma 0.1667]

FLOW_CURVE_DIR is the --out of tools/flow_curve.py (its flow_curve.csv names the runs). Prints a markdown
table of every point and writes the figure and, beside it, the same numbers as JSON."""
import argparse
import csv
import json
import os
import sys

import numpy as np

from thicket_tools import observables, resolved_scene, summary

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def steady_mean(run_dir, name, transient):
    """The time average (trapezoid) of a stream over strain >= transient; None when the run lacks it."""
    o, t = observables(run_dir, ["strain", name])
    if name not in o:
        return None
    strain, v = o["strain"], o[name]
    w = strain >= transient - 1e-9
    if w.sum() < 2:
        return None
    t, v = t[w], v[w]
    return float(np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)) / (t[-1] - t[0]))


def curve_points(directory, gamma):
    rows = []
    with open(os.path.join(directory, "flow_curve.csv")) as f:
        for r in csv.DictReader(f):
            run = r["run_dir"] if os.path.isabs(r["run_dir"]) else os.path.join(os.path.dirname(directory), r["run_dir"])
            if not os.path.isdir(run):
                run = os.path.join(directory, os.path.basename(r["run_dir"]))
            s = summary(run)
            scene = resolved_scene(run)
            transient = scene["run"]["transient"]
            rolling = scene["contact"].get("mu_rolling", 0) > 0
            zrl = steady_mean(run, "Z_RL", transient) if rolling else None
            rows.append({"stress": float(r["stress"]), "status": s["status"], "eta_r": s.get("eta_r"),
                         "eta_r_err": s.get("eta_r_err"), "chi": s.get("chi"), "Z_L": s.get("Z_L"),
                         "Z_NL": s.get("Z_NL"), "Z_RL": zrl,
                         "chi_rolling": None if zrl is None or s.get("chi") is None else s["chi"] + gamma * zrl})
    return rows


def study_points(path):
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "completed" and r["eta_r"] and r["chi"]]
    return [(float(r["chi"]), float(r["eta_r"]), float(r["mu"])) for r in rows if float(r["chi"]) < 1]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("curves", nargs="+", help="LABEL=FLOW_CURVE_DIR")
    p.add_argument("--study", default=os.path.join(ROOT, "examples", "study-2d", "results", "summary.csv"))
    p.add_argument("--out", default=os.path.join(ROOT, "docs", "models_collapse.png"))
    p.add_argument("--gamma", type=float, default=1 / 6)
    a = p.parse_args()
    curves = {}
    for c in a.curves:
        label, _, d = c.rpartition("=")
        if not d or not os.path.exists(os.path.join(d, "flow_curve.csv")):
            sys.exit(f"{c}: expected LABEL=DIR with DIR/flow_curve.csv (the --out of tools/flow_curve.py)")
        curves[label] = curve_points(d, a.gamma)
    study = study_points(a.study)
    x = np.array([1 - c for c, _, _ in study])
    y = np.array([e for _, e, _ in study])
    slope, intercept = np.polyfit(np.log10(x), np.log10(y), 1)

    print("| model | σ | status | η_r | χ | 1 − χ | Z_RL | χ + γ Z_RL | η_r / study curve at χ |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, rows in curves.items():
        for r in rows:
            ratio = None
            if r["eta_r"] and r["chi"] is not None and r["chi"] < 1:
                ratio = r["eta_r"] / (10 ** intercept * (1 - r["chi"]) ** slope)
            f = lambda v, fmt: "—" if v is None else format(v, fmt)
            print(f"| {label} | {r['stress']:g} | {r['status']} | {f(r['eta_r'], '.4g')} | {f(r['chi'], '.3f')} | "
                  f"{f(None if r['chi'] is None else 1 - r['chi'], '.3f')} | {f(r['Z_RL'], '.3f')} | "
                  f"{f(r['chi_rolling'], '.3f')} | {f(ratio, '.2f')} |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    ax.plot(x, y, ".", color="0.7", ms=4, label="2D study, critical load model")
    xs = np.logspace(np.log10(x.min()), 0, 50)
    ax.plot(xs, 10 ** intercept * xs ** slope, "k--", lw=1, label=f"its power law, slope {slope:.2f}")
    markers = "sov^D"
    for k, (label, rows) in enumerate(curves.items()):
        ok = [r for r in rows if r["eta_r"] and r["chi"] is not None and r["chi"] < 1]
        line, = ax.plot([1 - r["chi"] for r in ok], [r["eta_r"] for r in ok], markers[k % 5] + "-", ms=6, label=label)
        rolled = [r for r in ok if r["chi_rolling"] is not None and r["chi_rolling"] < 1]
        if rolled:
            ax.plot([1 - r["chi_rolling"] for r in rolled], [r["eta_r"] for r in rolled], markers[k % 5] + ":",
                    ms=6, mfc="none", color=line.get_color(), label=f"{label}, χ + Z_RL/6")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$1 - \chi$ (theoretical $\alpha$, $\beta$)")
    ax.set_ylabel(r"$\eta_r$")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    with open(os.path.splitext(a.out)[0] + ".json", "w") as f:
        json.dump({"study_slope": slope, "study_intercept": intercept, "gamma": a.gamma, "curves": curves}, f, indent=1)
    print(f"\nwrote {a.out} and {os.path.splitext(a.out)[0]}.json (study power law: slope {slope:.3f})")


if __name__ == "__main__":
    main()
