#!/usr/bin/python3
"""What moves chi at eta_r = 100: the same grid of state points under each candidate choice.

Each SOURCE is LABEL=SWEEP_DIR, optionally LABEL=SWEEP_DIR?COLUMN=VALUE to keep the rows of summary.csv whose
column has that value (e.g. kn53=attr?contact.kn=53.05). Every completed point is re-analysed with
`thicket analyze` under each Z average and each contact labelling of --labels (analysis.labels: "law", and
"lfdem_output" from the contact snapshots of traj.h5; and, for the first source, under the jamming table
shifted by its stated uncertainty), each variant is fitted with `thicket fit`, and the numbers the paper quotes are measured:
chi at eta_r = 100 (a line chi = a + b log10 eta_r through the points within a factor 2, its standard error),
the slope of log eta_r against log(1 - chi), the fitted alpha0, beta0 and second-layer alpha, beta per mu,
and chi_p where the median S_max/N reaches 0.5. Writes OUT/attribution.json and OUT/attribution.md.
    /usr/bin/python3 tools/attribution.py --thicket build/engine/thicket --out attribution [--labels law,lfdem_output] SOURCE..."""
import argparse
import csv
import json
import math
import os
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from figures import chi_p  # noqa: E402
from thicket_tools import call, summary

AVERAGES = ("all", "contacting", "non_rattler")
COLUMNS = ["d", "mu", "phi", "stress", "eta_r", "eta_r_err", "Z_L", "Z_NL", "chi", "strain", "status", "run_dir",
           "chi_err", "s_max_fraction_median", "alpha", "beta"]


def parse_source(text):
    label, _, rest = text.partition("=")
    path, _, cond = rest.partition("?")
    key, _, value = cond.partition("=")
    if not label or not path:
        sys.exit(f"error: source '{text}': expected LABEL=SWEEP_DIR[?COLUMN=VALUE]")
    return label, path, (key, value) if key else None


def rows_of(path, cond):
    with open(os.path.join(path, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    if cond:
        key, value = cond
        if rows and key not in rows[0]:
            sys.exit(f"error: {path}/summary.csv has no column '{key}'")
        rows = [r for r in rows if math.isclose(float(r[key]), float(value), rel_tol=1e-9)] if _num(value) else \
            [r for r in rows if r[key] == value]
    return rows


def _num(v):
    try:
        float(v)
        return True
    except ValueError:
        return False


def shifted_table(src, sign, out):
    """The jamming table with every intermediate Z_J moved by sign x its uncertainty (limits stay exact)."""
    lines = []
    with open(src) as f:
        for line in f:
            c = line.strip().split(",")
            if line.startswith("#") or c[0] == "d" or len(c) < 4:
                lines.append(line.rstrip("\n"))
                continue
            lines.append(",".join([c[0], c[1], repr(float(c[2]) + sign * float(c[3])), c[3]]))
    with open(out, "w") as f:
        f.write("\n".join(lines) + "\n")
    return out


def analyse(thicket, run_dir, out, sets):
    cmd = [thicket, "analyze", run_dir, "--out", out]
    for s in sets:
        cmd += ["--set", s]
    r = call(*cmd)
    if r.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: {r.stderr.strip()}")
    return summary(out)


def chi_at(points, eta=100.0):
    """chi at eta_r = eta and its standard error, from the points within a factor 2 (else 3)."""
    for factor in (2.0, 3.0):
        p = [(math.log10(e), c) for e, c in points if eta / factor <= e <= eta * factor]
        if len(p) >= 4:
            x, y = np.array(p).T
            (b, a), cov = np.polyfit(x, y, 1, cov=True)
            x0 = math.log10(eta)
            err = math.sqrt(cov[1][1] + 2 * x0 * cov[0][1] + x0 * x0 * cov[0][0])
            return a + b * x0, err, len(p), factor
    return None, None, 0, None


def slope(points):
    p = [(math.log10(1 - c), math.log10(e)) for e, c in points if c < 1]
    if len(p) < 4:
        return None, None
    x, y = np.array(p).T
    (s, _), cov = np.polyfit(x, y, 1, cov=True)
    return s, math.sqrt(cov[0][0])


def measure(thicket, label, rows, work):
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "summary.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in COLUMNS})
    fit = call(thicket, "fit", path, "--out", work)
    per_mu = {}
    if fit.returncode == 0:
        with open(os.path.join(work, "fit.json")) as f:
            per_mu = json.load(f)["per_mu"]
    good = [r for r in rows if r["status"] == "completed" and r.get("eta_r") and r.get("chi") is not None]
    pts = [(r["eta_r"], r["chi"]) for r in good]
    c, ce, n, factor = chi_at(pts)
    s, se = slope(pts)
    rig = [(r["chi"], r["s_max_fraction_median"]) for r in good if r.get("s_max_fraction_median") is not None]
    out = {"label": label, "points": len(good), "chi_at_eta100": c, "chi_at_eta100_err": ce,
           "chi_at_eta100_points": n, "chi_at_eta100_window": factor, "slope": s, "slope_err": se,
           "chi_p": chi_p(rig, 0.5) if rig else None, "s_max_fraction_largest": max((v for _, v in rig), default=None),
           "eta_r_largest": max((r["eta_r"] for r in good), default=None), "per_mu": {}}
    for mu, m in sorted(per_mu.items(), key=lambda kv: kv[1]["mu"]):
        out["per_mu"][mu] = {k: m[k] for k in ("alpha0", "alpha0_err", "beta0", "beta0_err", "alpha", "beta",
                                               "alpha_theory", "beta_theory")}
    return out


def fmt(v, e=None, digits=3):
    if v is None:
        return "—"
    return f"{v:.{digits}f}" + (f" ± {e:.{digits}f}" if e is not None else "")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sources", nargs="+")
    ap.add_argument("--thicket", default="build/engine/thicket")
    ap.add_argument("--out", default="attribution")
    ap.add_argument("--table", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data",
                                                    "jamming_contact_numbers.csv"))
    ap.add_argument("-j", "--jobs", type=int, default=2)
    ap.add_argument("--labels", default="law", help="comma-separated analysis.labels values (law, lfdem_output)")
    a = ap.parse_args()
    labellings = a.labels.split(",")
    if not labellings or not set(labellings) <= {"law", "lfdem_output"}:
        sys.exit(f"error: --labels {a.labels}: expected law and/or lfdem_output")
    thicket = os.path.abspath(a.thicket)
    os.makedirs(a.out, exist_ok=True)
    tables = {"Z_J - err": shifted_table(a.table, -1, os.path.join(a.out, "zj_minus.csv")),
              "Z_J + err": shifted_table(a.table, +1, os.path.join(a.out, "zj_plus.csv"))}
    results = []
    for k, src in enumerate(a.sources):
        label, path, cond = parse_source(src)
        rows = [r for r in rows_of(path, cond) if r["status"] in ("completed", "jammed")]
        variants = [(f"{label}, {avg}" + ("" if lab == "law" else f", {lab} labels"),
                     [f'analysis.z_average="{avg}"', f'analysis.labels="{lab}"']) for lab in labellings for avg in AVERAGES]
        if k == 0:
            variants += [(f"{label}, non_rattler, {t}", ['analysis.z_average="non_rattler"',
                                                         f'analysis.jamming_table="{os.path.abspath(p)}"'])
                         for t, p in tables.items()]
        for name, sets in variants:
            slug = name.replace(", ", "_").replace(" ", "").replace("+", "plus").replace("-", "minus")
            work = os.path.join(a.out, slug)

            def one(r):
                s = analyse(thicket, os.path.join(path, r["run_dir"]), os.path.join(work, "runs", r["run_dir"]), sets)
                return {**{c: r[c] for c in ("d", "mu", "phi", "stress", "strain", "status")},
                        "run_dir": os.path.abspath(os.path.join(path, r["run_dir"])),
                        **{c: s.get(c) for c in ("eta_r", "eta_r_err", "Z_L", "Z_NL", "chi", "chi_err",
                                                 "s_max_fraction_median", "alpha", "beta")}}
            with ThreadPoolExecutor(a.jobs) as pool:
                analysed = list(pool.map(one, rows))
            for r in analysed:
                r["status"] = r["status"] if r["eta_r"] is not None else "no_steady_state"
            m = measure(thicket, name, analysed, work)
            results.append(m)
            print(f"{name}: chi(eta_r = 100) = {fmt(m['chi_at_eta100'], m['chi_at_eta100_err'])} "
                  f"({m['chi_at_eta100_points']} points), slope {fmt(m['slope'], m['slope_err'], 2)}, "
                  f"largest eta_r {m['eta_r_largest']:.4g}", flush=True)
    with open(os.path.join(a.out, "attribution.json"), "w") as f:
        json.dump(results, f, indent=2)
    mus = sorted({mu for m in results for mu in m["per_mu"]}, key=float)
    head = "| variant | points | χ at η_r = 100 | slope | " + " | ".join(
        f"μ = {mu}: α⁰, β⁰ (α, β; theory β)" for mu in mus) + " | χ_p |"
    lines = [head, "|" + "---|" * (5 + len(mus))]
    for m in results:
        cells = []
        for mu in mus:
            p = m["per_mu"].get(mu)
            cells.append("—" if not p else f"{fmt(p['alpha0'], p['alpha0_err'])}, {fmt(p['beta0'], p['beta0_err'])} "
                         f"({p['alpha']:.3f}, {p['beta']:.3f}; {p['beta_theory']:.3f})")
        lines.append(f"| {m['label']} | {m['points']} | {fmt(m['chi_at_eta100'], m['chi_at_eta100_err'])} | "
                     f"{fmt(m['slope'], m['slope_err'], 2)} | " + " | ".join(cells) + f" | {fmt(m['chi_p'])} |")
    with open(os.path.join(a.out, "attribution.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
