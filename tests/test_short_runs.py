#!/usr/bin/python3
"""Numbers for short runs: a window after the transient too short for 4 blocks still gives the mean
(eta_r, Z_L, Z_NL, chi, ...) with no error bar and a note saying why; summary.csv carries the values with nan
errors; thicket fit uses the points and the flow-curve figure draws them without error bars."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

from checks import check, finish  # noqa: E402


SWEEP = """
[scene.system]
n = 60
phi = 0.72
[scene.run]
strain_end = 0.3
transient = 0.1
[scene.output]
progress_seconds = 0
snapshot_interval = 0
[scene.analysis]
rigidity_interval = 0
[grid]
"contact.mu" = [1.0]
"flow.stress" = [1.0, 10.0, 30.0]
"""


def test_short_runs(thicket, root, validate):



    work = tempfile.mkdtemp(prefix=f"thicket_short_{os.getpid()}_")
    try:
        sweep = os.path.join(work, "short.toml")
        with open(sweep, "w") as f:
            f.write(SWEEP)
        out = os.path.join(work, "s")
        r = subprocess.run([thicket, "sweep", sweep, "-j", "2", "--out", out], capture_output=True, text=True)
        check(r.returncode == 0, f"the sweep of 0.3-strain runs finishes (exit {r.returncode})")
        rows = list(csv.DictReader(open(os.path.join(out, "summary.csv"))))
        s = json.load(open(os.path.join(out, rows[0]["run_dir"], "summary.json")))
        check(isinstance(s["eta_r"], float) and s["eta_r"] > 1 and s["eta_r_err"] is None,
              f"summary.json: eta_r {s['eta_r']} with no error bar ({s['eta_r_err']})")
        check("no error bar" in s.get("eta_r_note", "") and "4 needed" in s["eta_r_note"], f"the note says why: {s.get('eta_r_note')!r}")
        check(all(isinstance(s[k], float) and s[k + "_err"] is None for k in ("Z_L", "Z_NL", "chi", "activation")),
              "Z_L, Z_NL, chi, activation: values without error bars")
        check(all(math.isfinite(float(x["eta_r"])) and x["eta_r_err"] == "nan" for x in rows),
              "summary.csv: finite eta_r, nan eta_r_err on every point")
        r = subprocess.run([thicket, "fit", os.path.join(out, "summary.csv"), "--grid", "21"], capture_output=True, text=True)
        fit = json.load(open(os.path.join(out, "fit.json"))) if r.returncode == 0 else {}
        check(r.returncode == 0 and fit.get("rows_used") == 3, f"thicket fit uses the points without error bars (exit {r.returncode}, {fit.get('rows_used')} rows)")
        png = os.path.join(work, "fig1.png")
        r = subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "figures.py"), "1", out, "--out", png],
                           capture_output=True, text=True)
        check(r.returncode == 0 and os.path.getsize(png) > 1000, f"figure 1 draws them (exit {r.returncode}) {r.stderr[-200:]}")
        # one record after the transient: no value, and the note says so
        r = subprocess.run([thicket, "run", os.path.join(root, "tests", "bad_input", "good.toml"), "--out",
                            os.path.join(work, "one"), "--set", "system.n=60", "--set", "run.strain_end=0.01",
                            "--set", "run.transient=0.01", "--set", "output.progress_seconds=0"], capture_output=True, text=True)
        s = json.load(open(os.path.join(work, "one", "summary.json")))
        check(s["eta_r"] is None and "window too short" in s.get("eta_r_note", ""), f"one record: no value ({s.get('eta_r_note')!r})")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("short runs")
