#!/usr/bin/python3
"""validate: the 2D mu = 1 flow curve at N = 500 (examples/flow-curve-2d.toml) shear-thickens: every point
completes, eta_r rises from the frictionless branch to the frictional one (eta_r(100)/eta_r(0.1) > 5), and
the largest overlap stays under 5 %. About 15 minutes on 2 cores."""
import csv
import subprocess
import sys
import tempfile

import h5py

thicket, repo = sys.argv[1], sys.argv[2]
with tempfile.TemporaryDirectory() as out:
    code = subprocess.run(["/usr/bin/python3", f"{repo}/tools/flow_curve.py", f"{repo}/examples/flow-curve-2d.toml",
                           "--out", out, "-j", "2", "--thicket", thicket]).returncode
    rows = list(csv.DictReader(open(f"{out}/flow_curve.csv")))
    eta = {float(r["stress"]): float(r["eta_r"]) for r in rows if r["eta_r"]}
    worst = max(max(h5py.File(f"{r['run_dir']}/rheo.h5")["observables/max_overlap/value"][:]) for r in rows)
    checks = {
        "every point completed": code == 0 and all(r["status"] == "completed" for r in rows),
        "thickening eta_r(100)/eta_r(0.1) > 5": eta[100.0] / eta[0.1] > 5,
        "eta_r(10) above eta_r(1)": eta[10.0] > eta[1.0],
        "max overlap under 5 %": worst < 0.05,
    }
    for k, v in checks.items():
        print(("ok   " if v else "FAIL ") + k)
    print("eta_r:", eta, "max overlap:", worst)
    failed = sum(not v for v in checks.values())
    print(f"flow curve: {len(checks) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
