#!/usr/bin/python3
"""The numbers the paper quotes, measured on a sweep directory (summary.csv, fit.json from thicket fit):
chi at eta_r = 100 (theoretical and fitted alpha, beta), the slope of log eta_r against log(1 - chi), the
fitted alpha, beta against 1/(2d) and 1/Z_J(mu), chi_p where the median S_max/N crosses 0.5 (2D), and
eta_r over the paper's own curve, eta_r = 100 ((1 - chi_100)/(1 - chi))^2 (slope -2 through the paper's chi at
eta_r = 100: 0.72 in 2D, 0.66 in 3D), in bins of 0.05 in the theoretical chi.
    /usr/bin/python3 tools/study_report.py SWEEP_DIR [--threshold 0.5]"""
import argparse
import json
import math
import os
import sys

import numpy as np

from figures import Fail, chi_p, fitted_chi, load_study  # noqa: E402


def chi_at(rows, chis, eta=100.0, window=(0.5, 2.0)):
    """chi where eta_r = eta: a line chi = a + b log10 eta_r through the points with eta_r in eta*window."""
    pts = [(math.log10(r["eta_r"]), c) for r, c in zip(rows, chis)
           if c is not None and window[0] * eta <= r["eta_r"] <= window[1] * eta]
    if len(pts) < 2:
        return None, len(pts), None
    x, y = np.array(pts).T
    b, a = np.polyfit(x, y, 1)
    resid = y - (a + b * x)
    return a + b * math.log10(eta), len(pts), float(np.std(resid, ddof=1)) if len(pts) > 2 else None


def slope(rows, chis):
    pts = [(math.log10(1 - c), math.log10(r["eta_r"])) for r, c in zip(rows, chis) if c is not None and c < 1]
    x, y = np.array(pts).T
    (s, i), cov = np.polyfit(x, y, 1, cov=True)
    return s, math.sqrt(cov[0][0]), len(pts)


PAPER_CHI_AT_100 = {2: 0.72, 3: 0.66}


def paper_curve_ratio(rows, chis, d, width=0.05):
    """Mean and standard error of eta_r / (100 ((1 - chi_100) / (1 - chi))^2) per bin of chi (chi < 1)."""
    c100, bins = PAPER_CHI_AT_100[d], {}
    for r, c in zip(rows, chis):
        if c is not None and c < 1 and math.isfinite(r["eta_r"]):
            k = round(math.floor(c / width + 1e-9) * width, 10)  # 1e-9: 0.55 / 0.05 is 10.999...
            bins.setdefault(k, []).append(r["eta_r"] / (100 * ((1 - c100) / (1 - c)) ** 2))
    out = []
    for k in sorted(bins):
        v = np.array(bins[k])
        out.append({"chi_from": k, "chi_to": round(k + width, 10), "points": len(v), "mean": float(v.mean()),
                    "err": float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else None})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir")
    ap.add_argument("--threshold", type=float, default=0.5)
    a = ap.parse_args()
    try:
        rows, fit = load_study(a.sweep_dir)
    except Fail as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    out = {"points": len(rows)}
    for name, chis in (("theory", [r["chi"] for r in rows]), ("fitted", [fitted_chi(r, fit) for r in rows])):
        c, n, spread = chi_at(rows, chis)
        s, se, m = slope(rows, chis)
        out[f"chi_at_eta100_{name}"] = c
        out[f"chi_at_eta100_{name}_points"] = n
        out[f"chi_at_eta100_{name}_scatter"] = spread
        out[f"slope_{name}"] = s
        out[f"slope_{name}_err"] = se
        print(f"{name:7s} alpha, beta: chi at eta_r = 100: {c:.3f} ({n} points within a factor 2, chi scatter "
              f"{spread if spread is None else round(spread, 3)}); slope of log eta_r vs log(1 - chi): {s:.2f} +- {se:.2f} ({m} points)")
    d = int(rows[0]["d"])
    out["paper_curve_ratio"] = paper_curve_ratio(rows, [r["chi"] for r in rows], d)
    print("eta_r over the paper's curve (theoretical chi): " + ", ".join(
        f"{b['chi_from']:.2f}-{b['chi_to']:.2f}: {b['mean']:.2f} ({b['points']})" for b in out["paper_curve_ratio"]))
    for mu, m in sorted(fit["per_mu"].items(), key=lambda kv: kv[1]["mu"]):
        print(f"mu = {mu:>4}: alpha0 = {m['alpha0']:.3f} +- {m['alpha0_err']:.3f}, beta0 = {m['beta0']:.3f} +- "
              f"{m['beta0_err']:.3f}; second layer alpha = {m['alpha']:.3f}, beta = {m['beta']:.3f}; theory "
              f"{m['alpha_theory']:.3f}, {m['beta_theory']:.3f}; |alpha - theory| = {abs(m['alpha'] - m['alpha_theory']):.3f}, "
              f"|beta - theory| = {abs(m['beta'] - m['beta_theory']):.3f}")
    if all(int(r["d"]) == 3 for r in rows):  # rigid clusters come from the 2D pebble game only
        out["chi_p"] = None
        print("chi_p: not measured in 3D (no deterministic pebble game exists in 3D)")
    else:
        pts = [(r["chi"], r["s_max_fraction_median"]) for r in rows
               if math.isfinite(r.get("s_max_fraction_median", math.nan))]
        cp = chi_p(pts, a.threshold) if pts else None
        out["chi_p"] = cp
        print(f"chi_p (median S_max/N = {a.threshold:g}, theoretical chi): {cp if cp is None else round(cp, 3)}")
    with open(os.path.join(a.sweep_dir, "report.json"), "w") as f:
        json.dump(out, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
