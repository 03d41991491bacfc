#!/usr/bin/python3
"""tools/lfdem_labels.py on a small frictional sweep: every run with contact snapshots is analysed again
under LF_DEM's output labels (thicket analyze, analysis.labels = "lfdem_output"); the new summary.csv takes
Z_L, Z_NL, chi and the sliding fraction from those analyses (sliding contacts only move to locked: Z_L up,
the sliding fraction down, chi up), keeps eta_r, and points run_dir at the analysis; a run without
snapshots keeps its values and is listed; thicket fit reads the result and figure 6 draws it.
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_lfdem_labels.py"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py

from checks import check, finish  # noqa: E402


SWEEP = """
[scene.system]
n = 80
phi = 0.78
[scene.contact]
mu = 1.0
[scene.run]
strain_end = 0.3
transient = 0.1
[scene.output]
progress_seconds = 0
snapshot_interval = 0.05
[scene.analysis]
rigidity_interval = 0.05
[grid]
"flow.stress" = [10.0, 30.0]
"""


def test_lfdem_labels(thicket, root, validate):
    tool = os.path.join(root, "tools", "lfdem_labels.py")

    work = tempfile.mkdtemp(prefix=f"thicket_lfdem_labels_{os.getpid()}_")
    try:
        sweep = os.path.join(work, "s.toml")
        with open(sweep, "w") as f:
            f.write(SWEEP)
        out = os.path.join(work, "s")
        r = subprocess.run([thicket, "sweep", sweep, "-j", "2", "--out", out], capture_output=True, text=True)
        check(r.returncode == 0, f"the sweep runs (exit {r.returncode})")
        law = list(csv.DictReader(open(os.path.join(out, "summary.csv"))))
        os.remove(os.path.join(out, law[1]["run_dir"], "traj.h5"))  # the second point kept no snapshots
        r = subprocess.run(["/usr/bin/python3", tool, out, "--thicket", thicket], capture_output=True, text=True)
        check(r.returncode == 0 and "1 of 2 runs" in r.stdout and "no traj.h5" in r.stdout,
              f"one run analysed, the other listed: {r.stdout.strip()[:200]} {r.stderr[-200:]}")
        lf = list(csv.DictReader(open(os.path.join(out, "lfdem_labels", "summary.csv"))))
        a, b = lf[0], lf[1]
        analysis = json.load(open(os.path.join(out, "lfdem_labels", a["run_dir"], "summary.json")))
        check(abs(float(a["chi"]) - analysis["chi"]) < 1e-12,
              f"the first row is its analysis: chi {a['chi']} ({a['run_dir']})")
        check(float(a["Z_L"]) > float(law[0]["Z_L"]) and float(a["sliding_fraction"]) < float(law[0]["sliding_fraction"])
              and a["eta_r"] == law[0]["eta_r"],
              f"sliding contacts counted as locked: Z_L {law[0]['Z_L']} -> {a['Z_L']}, sliding fraction "
              f"{law[0]['sliding_fraction']} -> {a['sliding_fraction']}; eta_r kept")
        with h5py.File(os.path.join(out, law[0]["run_dir"], "rheo.h5"), "r") as h, \
                h5py.File(os.path.join(out, "lfdem_labels", a["run_dir"], "rheo.h5"), "r") as g:
            live = dict(zip(h["observables/chi/step"][:].tolist(), h["observables/chi/value"][:].tolist()))
            pairs = [(live[k], v) for k, v in zip(g["observables/chi/step"][:].tolist(), g["observables/chi/value"][:].tolist())]
        check(len(pairs) >= 6 and all(v >= c for c, v in pairs) and any(v > c for c, v in pairs),
              f"chi at each of the {len(pairs)} snapshots at least the law's, higher at some")
        check(b == law[1], "the run without snapshots keeps its row")
        r = subprocess.run([thicket, "fit", os.path.join(out, "lfdem_labels", "summary.csv"), "--grid", "11"],
                           capture_output=True, text=True)
        check(r.returncode == 0, f"thicket fit reads it (exit {r.returncode}) {r.stderr[-200:]}")
        png = os.path.join(work, "fig6.png")
        r = subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "figures.py"), "6", out, "--labels", "lfdem_output",
                            "--out", png], capture_output=True, text=True)
        check(r.returncode == 0 and os.path.getsize(png) > 1000, f"figure 6 draws LF_DEM's labels (exit {r.returncode}) {r.stderr[-200:]}")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("lfdem_labels")
