#!/usr/bin/python3
"""tools/study_report.py on a hand-made study whose points lie on the paper's 2D curve, eta_r = 100 (0.28 /
(1 - chi))^2: chi at eta_r = 100 is 0.72, the slope of log eta_r against log(1 - chi) is -2, and eta_r over
the paper's curve is 1 in every bin; points at half the curve's eta_r give 0.5; a jammed point is left out.
tools/fit_control.py on the half-curve study: its control points sit on the paper's curve at their own eta_r
with their locked share of chi kept, and thicket fit runs on them. tools/fit_tail_scan.py on it: the median tail
holds half the points, the 0.9 tail its floor of 3, and on the paper's curve the narrower tail is less biased.
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_study_report.py"""
import csv
import json
import os
import subprocess
import sys
import tempfile

from checks import check, finish  # noqa: E402


def test_study_report(thicket, root, validate):
    columns = ["d", "mu", "phi", "stress", "eta_r", "Z_L", "Z_NL", "chi", "status", "s_max_fraction_median", "alpha", "beta"]


    def study(tmp, factor):
        """Points with chi from 0.55 to 0.95, a quarter of it from locked contacts (chi = Z_NL / 4 + Z_L / 3.1),
        eta_r = factor x the paper's curve."""
        rows = []
        for k in range(17):
            chi = 0.55 + 0.025 * k
            rows.append({"d": 2, "mu": 1, "phi": 0.7 + 0.005 * k, "stress": 1, "eta_r": factor * 100 * (0.28 / (1 - chi)) ** 2,
                         "Z_L": 0.25 * chi * 3.1, "Z_NL": 0.75 * chi * 4, "chi": chi, "status": "completed",
                         "s_max_fraction_median": 0.0, "alpha": 0.25, "beta": 1 / 3.1})
        rows.append({"d": 2, "mu": 1, "phi": 0.8, "stress": 100, "eta_r": "nan", "Z_L": "nan", "Z_NL": "nan", "chi": "nan",
                     "status": "jammed", "s_max_fraction_median": "nan"})
        with open(os.path.join(tmp, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=columns)
            w.writeheader()
            w.writerows(rows)
        theory = {"mu": 1, "alpha0": 0.25, "beta0": 0.3226, "alpha0_err": 0.01, "beta0_err": 0.01, "alpha": 0.25,
                  "beta": 0.3226, "alpha_theory": 0.25, "beta_theory": 0.3226}
        with open(os.path.join(tmp, "fit.json"), "w") as f:
            json.dump({"d": 2, "per_mu": {"1": theory}}, f)
        r = subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "study_report.py"), tmp],
                           capture_output=True, text=True)
        check(r.returncode == 0, f"study_report runs (factor {factor}) {r.stderr[-200:]}")
        return json.load(open(os.path.join(tmp, "report.json")))


    with tempfile.TemporaryDirectory() as tmp:
        rep = study(tmp, 1.0)
        check(abs(rep["chi_at_eta100_theory"] - 0.72) < 0.01, f"chi at eta_r = 100 is 0.72 ({rep['chi_at_eta100_theory']:.4f})")
        check(abs(rep["slope_theory"] + 2) < 1e-9, f"slope -2 ({rep['slope_theory']:.6f})")
        bins = rep["paper_curve_ratio"]
        check(len(bins) == 9 and sum(b["points"] for b in bins) == 17, f"9 bins of 0.05 hold the 17 completed points ({len(bins)})")
        check(all(abs(b["mean"] - 1) < 1e-12 for b in bins), "on the paper's curve: ratio 1 in every bin")
        check(bins[0]["chi_from"] == 0.55 and bins[-1]["chi_to"] == 1.0, "bins from 0.55 to 1")
    with tempfile.TemporaryDirectory() as tmp:
        rep = study(tmp, 0.5)
        check(all(abs(b["mean"] - 0.5) < 1e-12 for b in rep["paper_curve_ratio"]), "half the curve's eta_r: ratio 0.5 in every bin")
        r = subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "fit_control.py"), tmp, "--thicket", thicket],
                           capture_output=True, text=True)
        check(r.returncode == 0 and os.path.exists(os.path.join(tmp, "control.json")), f"fit_control runs {r.stderr[-200:]}")
        with open(os.path.join(tmp, "control", "summary.csv")) as f:
            ctrl = list(csv.DictReader(f))
        on_curve = [abs(float(c["chi"]) - (1 - 0.28 * (100 / float(c["eta_r"])) ** 0.5)) < 1e-9 for c in ctrl]
        check(len(ctrl) == 17 and all(on_curve), "every control point has the paper's chi at its own eta_r")
        check(all(abs((float(c["Z_L"]) / 3.1) / float(c["chi"]) - 0.25) < 1e-9 and
                  abs(float(c["Z_L"]) / 3.1 + float(c["Z_NL"]) / 4 - float(c["chi"])) < 1e-9 for c in ctrl),
              "the control keeps each point's locked share of chi (1/4) and chi = alpha Z_NL + beta Z_L")
        control = json.load(open(os.path.join(tmp, "control.json")))["1"]
        check(0.2 <= control["control"]["alpha"] <= 0.3, f"the control has a fitted alpha ({control['control']['alpha']:.3f})")
        r = subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "fit_tail_scan.py"), tmp, "--thicket", thicket,
                            "--quantiles", "0.5,0.9", "--repeats", "3"], capture_output=True, text=True)
        check(r.returncode == 0 and os.path.exists(os.path.join(tmp, "tail_scan.json")), f"fit_tail_scan runs {r.stderr[-200:]}")
        scan = json.load(open(os.path.join(tmp, "tail_scan.json")))["quantiles"]
        median, top = scan["0.5"]["1"], scan["0.9"]["1"]
        check(median["tail_points"] == 8 and top["tail_points"] == 3,
              f"the median tail holds 8 of 17 points, the 0.9 tail its floor of 3 ({median['tail_points']}, {top['tail_points']})")
        check(abs(top["control_alpha"]) < abs(median["control_alpha"]) and abs(top["control_beta"]) < abs(median["control_beta"]),
              f"on the paper's curve the 0.9 tail is less biased than the median ({top['control_alpha']:+.3f} {top['control_beta']:+.3f} "
              f"against {median['control_alpha']:+.3f} {median['control_beta']:+.3f})")
        check(top["alpha_err"] >= 0 and median["beta_err"] >= 0, "the subsample scatter is reported")
    finish("study_report")
