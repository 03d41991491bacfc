#!/usr/bin/python3
"""S2-sized regression: 65 steps of the S2 scene (2D N = 2000, phi = 0.78, mu = 1, sigma/sigma0 = 10,
fresh packing of seed 2), every observable at every 20th step against tests/data/regression_s2.csv to
1e-12 (|a - b| <= 1e-12 max(|a|, 1)): an approximation-free optimisation must pass it. The stored numbers
were made with explicit springs at disp_max 1e-3 and kn = 200 per unit stress, which the run pins (the 2D
default is now implicit springs at 2e-3). It is run with
each CHOLMOD method (supernodal, simplicial, auto), which are exact to that level.
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_regression_s2.py   (THICKET_WRITE_REFERENCE=1 stores new numbers)"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def test_regression_s2(thicket, root, validate):
    stored = os.path.join(root, "tests", "data", "regression_s2.csv")
    names = ["strain", "shear_rate", "viscosity", "shear_stress", "dt", "max_overlap", "Z", "Z_L", "Z_NL", "chi",
             "stress_contact", "stress_hydrodynamic", "normal_stress_difference_1", "pressure"]


    def run(work, method):
        out = os.path.join(work, method)
        r = subprocess.run([thicket, "run", os.path.join(root, "bench", "scenes", "s2.toml"), "--out", out,
                            "--set", "run.strain_end=0.02", "--set", "output.schedule=\"steps\"",
                            "--set", "output.step_interval=20", "--set", "output.snapshot_interval=0",
                            "--set", f"solver.method=\"{method}\"", "--set", "contact.kn=200.0",
                            "--set", "contact.springs=\"explicit\"", "--set", "run.disp_max=1e-3",
                            "--threads", "2"], capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"run failed: {r.stderr[-300:]}")
        with h5py.File(f"{out}/rheo.h5", "r", libver="latest", swmr=True) as h:
            steps = h["observables/strain/step"][:]
            # the stored numbers are averages over all particles: compare those, whatever analysis.z_average is
            source = {"Z": "Z_all", "Z_L": "Z_L_all", "Z_NL": "Z_NL_all", "chi": "chi_all"}
            return steps, {n: h[f"observables/{source.get(n, n)}/value"][:] for n in names}


    work = tempfile.mkdtemp(prefix=f"thicket_regression_{os.getpid()}_")
    failures = 0
    try:
        if os.environ.get("THICKET_WRITE_REFERENCE") == "1":
            steps, v = run(work, "supernodal")
            with open(stored, "w") as f:
                w = csv.writer(f)
                w.writerow(["step"] + names)
                for k, s in enumerate(steps):
                    w.writerow([int(s)] + [repr(float(v[n][k])) for n in names])
            print(f"wrote {stored}: {len(steps)} records")
            sys.exit(0)
        with open(stored) as f:
            rows = list(csv.DictReader(f))
        for method in ("supernodal", "simplicial", "auto"):
            steps, v = run(work, method)
            ok = len(steps) == len(rows) and all(int(r["step"]) == s for r, s in zip(rows, steps))
            worst = (0.0, "")
            for n in names:
                ref = np.array([float(r[n]) for r in rows])
                if len(ref) != len(v[n]):
                    ok = False
                    continue
                d = np.max(np.abs(v[n] - ref) / np.maximum(np.abs(ref), 1.0))
                worst = max(worst, (float(d), n))
            ok = ok and worst[0] <= 1e-12
            failures += not ok
            print(("ok   " if ok else "FAIL ") + f"{method}: {len(steps)} records, largest difference {worst[0]:.2e} ({worst[1]})")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    assert not failures, failures
