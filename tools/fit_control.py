#!/usr/bin/python3
"""How much of the fitted alpha, beta's distance from theory comes from where a study's points lie in eta_r
alone. The control is the study itself moved onto the paper's curve: every completed point keeps its eta_r
and its share of locked contacts (beta Z_L / chi), and gets the chi of the paper's curve at that eta_r,
eta_r = 100 ((1 - chi_100) / (1 - chi))^2 (chi_100 = 0.72 in 2D, 0.66 in 3D), with the theoretical alpha and
beta. `thicket fit` on the control gives what the fit returns for a study that follows the paper exactly
over the same range of eta_r: the fit's divergence term extrapolates the tail to eta_max, so a study that
stops short of it gets alpha, beta below theory even on the paper's curve. Writes SWEEP_DIR/control/
(summary.csv, fit.json) and SWEEP_DIR/control.json, and prints, per mu, the study's and the control's
second-layer alpha, beta against theory.
    /usr/bin/python3 tools/fit_control.py SWEEP_DIR [--thicket build/engine/thicket]"""
import argparse
import csv
import json
import os
import sys

from figures import Fail, load_fit, load_study  # noqa: E402
from study_report import PAPER_CHI_AT_100  # noqa: E402
from thicket_tools import require

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def on_paper_curve(r, d):
    """The point moved onto the paper's curve at its eta_r, its locked share of chi kept."""
    chi = 1 - (1 - PAPER_CHI_AT_100[d]) * (100 / r["eta_r"]) ** 0.5
    share = r["beta"] * r["Z_L"] / r["chi"] if r["chi"] > 0 else 0.0
    return dict(r, chi=chi, Z_L=share * chi / r["beta"], Z_NL=(1 - share) * chi / r["alpha"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir")
    ap.add_argument("--thicket", default=os.path.join(ROOT, "build", "engine", "thicket"))
    a = ap.parse_args()
    try:
        rows, fit = load_study(a.sweep_dir)
    except Fail as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    d = int(rows[0]["d"])
    out = os.path.join(a.sweep_dir, "control")
    os.makedirs(out, exist_ok=True)
    columns = ["d", "mu", "phi", "stress", "eta_r", "Z_L", "Z_NL", "chi", "status", "alpha", "beta"]
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        w.writerows(on_paper_curve(r, d) for r in rows if r["chi"] > 0)
    require(a.thicket, "fit", os.path.join(out, "summary.csv"), "--out", out, what="thicket fit on the control")
    control = load_fit(out)
    report = {}
    for mu, m in sorted(fit["per_mu"].items(), key=lambda kv: kv[1]["mu"]):
        c = control["per_mu"][mu]
        top = max(x["eta_r"] for x in rows if f"{x['mu']:g}" == mu)
        report[mu] = {"largest_eta_r": top, "study": {"alpha": m["alpha"], "beta": m["beta"]},
                      "control": {"alpha": c["alpha"], "beta": c["beta"]},
                      "theory": {"alpha": m["alpha_theory"], "beta": m["beta_theory"]}}
        print(f"mu = {mu:>4} (eta_r up to {top:.0f}): study alpha, beta = {m['alpha']:.3f}, {m['beta']:.3f}; on the "
              f"paper's curve over the same eta_r {c['alpha']:.3f}, {c['beta']:.3f}; theory {m['alpha_theory']:.3f}, "
              f"{m['beta_theory']:.3f}")
    with open(os.path.join(a.sweep_dir, "control.json"), "w") as f:
        json.dump(report, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
