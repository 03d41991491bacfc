#!/usr/bin/python3
"""validate: the 2D mu = 1 flow curve at N = 500 (examples/flow-curve-2d.toml) shear-thickens: every point
completes or shear-jams (at phi = 0.78 the frictional branch is at its jamming point: the highest stresses
may jam, never a lower one), eta_r rises from the frictionless branch to the frictional one by more than 5x,
and the largest overlap stays under 5 %. About 25 minutes on 2 cores."""
import csv
import subprocess
import sys
import tempfile

import h5py


def test_validate_flow_curve(thicket, root, validate):
    repo = root
    with tempfile.TemporaryDirectory() as out:
        code = subprocess.run(["/usr/bin/python3", f"{repo}/tools/flow_curve.py", f"{repo}/examples/flow-curve-2d.toml",
                               "--out", out, "-j", "2", "--thicket", thicket]).returncode
        rows = list(csv.DictReader(open(f"{out}/flow_curve.csv")))
        eta = {float(r["stress"]): float(r["eta_r"]) for r in rows if r["eta_r"]}
        worst = max(max(h5py.File(f"{r['run_dir']}/rheo.h5")["observables/max_overlap/value"][:]) for r in rows)
        status = {float(r["stress"]): r["status"] for r in rows}
        done = sorted(s for s in status if status[s] == "completed")
        jammed = sorted(s for s in status if status[s] == "jammed")
        checks = {
            "every point completed or shear-jammed": code == 0,
            "the frictionless branch (sigma <= 1) completes": all(status[s] == "completed" for s in status if s <= 1),
            "thickening: eta_r at the highest completed stress / eta_r(0.1) > 5": eta[done[-1]] / eta[0.1] > 5,
            "eta_r(10) above eta_r(1)": 10.0 not in eta or eta[10.0] > eta[1.0],
            "jamming only above every completed point": not jammed or jammed[0] > done[-1],
            "max overlap under 5 %": worst < 0.05,
        }
        for k, v in checks.items():
            print(("ok   " if v else "FAIL ") + k)
        print("eta_r:", eta, "max overlap:", worst)
        failed = sum(not v for v in checks.values())
        print(f"flow curve: {len(checks) - failed} passed, {failed} failed")
        assert not failed, "the flow curve checks failed"
