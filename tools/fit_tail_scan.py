#!/usr/bin/python3
"""Which points should form the fit's diverging tail: for each --tail-quantile, the bias of the fitted alpha,
beta on the paper's own curve over a study's range of eta_r (the control of tools/fit_control.py, which must
have been run: SWEEP_DIR/control/summary.csv), and their scatter when a fifth of each mu's points is left out
at random (--repeats subsamples; the scatter of a delete-a-fifth subsample, times 2, estimates the standard
error of the whole study's value). The fewer points the tail holds, the smaller the bias of its straight line
on a curved log eta_r(chi), and the larger the scatter. Writes SWEEP_DIR/tail_scan.json and prints a table:
per quantile, the tail points per mu, the control's deviation from theory (bias), the study's deviation and
its standard error, all as (alpha, beta) averaged in magnitude over mu.
    /usr/bin/python3 tools/fit_tail_scan.py SWEEP_DIR [--quantiles 0.5,0.6,0.7,0.8,0.85,0.9,0.95] [--repeats 40]
        [--min-points 3] [--thicket build/engine/thicket]"""
import argparse
import csv
import json
import os
import random
import sys
import tempfile
from thicket_tools import require

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fit(thicket, rows, columns, q, min_points, work):
    path = os.path.join(work, "summary.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)
    require(thicket, "fit", path, "--out", work, "--tail-quantile", q, "--tail-min-points", min_points)
    per_mu = json.load(open(os.path.join(work, "fit.json")))["per_mu"]
    return {mu: (m["alpha"] - m["alpha_theory"], m["beta"] - m["beta_theory"], m["tail_points"])
            for mu, m in per_mu.items()}


def read(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        return [r for r in reader if r.get("status", "completed") == "completed"], reader.fieldnames


def standard_error(values):
    """Twice the standard deviation of delete-a-fifth subsample values: the whole study's standard error."""
    m = sum(values) / len(values)
    return 2 * (sum((x - m) ** 2 for x in values) / (len(values) - 1)) ** 0.5


def mean_abs(values):
    return sum(abs(v) for v in values) / len(values)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir")
    ap.add_argument("--quantiles", default="0.5,0.6,0.7,0.8,0.85,0.9,0.95")
    ap.add_argument("--repeats", type=int, default=40)
    ap.add_argument("--min-points", type=int, default=3, help="thicket fit --tail-min-points (default 3)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--thicket", default=os.path.join(ROOT, "build", "engine", "thicket"))
    a = ap.parse_args()
    control_path = os.path.join(a.sweep_dir, "control", "summary.csv")
    if not os.path.exists(control_path):
        print(f"error: {control_path} does not exist: run tools/fit_control.py {a.sweep_dir} first", file=sys.stderr)
        return 1
    study, columns = read(os.path.join(a.sweep_dir, "summary.csv"))
    control, control_columns = read(control_path)
    rng = random.Random(a.seed)
    by_mu = {}
    for r in study:
        by_mu.setdefault(r["mu"], []).append(r)
    report = {}
    print("| tail quantile | tail points per mu | control - theory (alpha, beta) | study - theory | standard error |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for q in (float(x) for x in a.quantiles.split(",")):
            bias = fit(a.thicket, control, control_columns, q, a.min_points, work)
            whole = fit(a.thicket, study, columns, q, a.min_points, work)
            samples = {mu: ([], []) for mu in whole}
            for _ in range(a.repeats):
                kept = [r for rows in by_mu.values() for r in rng.sample(rows, len(rows) - len(rows) // 5)]
                for mu, (da, db, _) in fit(a.thicket, kept, columns, q, a.min_points, work).items():
                    samples[mu][0].append(da)
                    samples[mu][1].append(db)

            err = {mu: (standard_error(s[0]), standard_error(s[1])) for mu, s in samples.items()}
            mus = sorted(whole, key=float)
            report[q] = {mu: {"tail_points": whole[mu][2], "control_alpha": bias[mu][0], "control_beta": bias[mu][1],
                              "study_alpha": whole[mu][0], "study_beta": whole[mu][1],
                              "alpha_err": err[mu][0], "beta_err": err[mu][1]} for mu in mus}
            print(f"| {q:g} | {', '.join(str(whole[m][2]) for m in mus)} "
                  f"| {mean_abs([bias[m][0] for m in mus]):.3f}, {mean_abs([bias[m][1] for m in mus]):.3f} "
                  f"| {', '.join(f'{whole[m][0]:+.3f} {whole[m][1]:+.3f}' for m in mus)} "
                  f"| {mean_abs([err[m][0] for m in mus]):.3f}, {mean_abs([err[m][1] for m in mus]):.3f} |", flush=True)
    with open(os.path.join(a.sweep_dir, "tail_scan.json"), "w") as f:
        json.dump({"deviations_from_theory": "second-layer alpha, beta minus 1/(2d), 1/Z_J(mu)",
                   "standard_error": "2 x the scatter over delete-a-fifth subsamples", "repeats": a.repeats, "tail_min_points": a.min_points,
                   "quantiles": report}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
