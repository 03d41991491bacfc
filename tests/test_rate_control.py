#!/usr/bin/python3
"""Rate control against LF_DEM (docs/physics.md §4.5): thicket's flow.rate = 0.01 with kn = 53.05 and
kn_scaling = "none" (the lfdem preset, explicit springs, Euler, disp_max 1e-3) is LF_DEM's -r 0.01cl with
kn = 53.05cl on the same packing: the same trajectory, every record's viscosity within 0.5 % of LF_DEM's
stored one (tests/data/lfdem_rate_n500) and the mean over strain 1-2 too; summary.json's eta_r is the
time average of the records (the trapezoid rule), not their plain mean.
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_rate_control.py"""
import csv
import json
import os
import subprocess
import tempfile

import h5py
import numpy as np

from checks import check, finish  # noqa: E402

SCENE = """[system]
configuration = "{packing}"
[flow]
control = "rate"
rate = 0.01
[contact]
mu = 1.0
kn = 53.05
kn_scaling = "none"
relaxation_time = -1.0
springs = "explicit"
[model]
preset = "lfdem"
[run]
strain_end = 2.0
transient = 1.0
disp_max = 1e-3
[output]
progress_seconds = 0
snapshot_interval = 0
[analysis]
rigidity_interval = 0
"""


def test_rate_control(thicket, root):
    data = os.path.join(root, "tests", "data", "lfdem_rate_n500")
    with open(os.path.join(data, "lfdem_viscosity.csv")) as f:
        rows = list(csv.DictReader(f))
    lf_strain = np.array([float(r["strain"]) for r in rows])
    lf_eta = np.array([float(r["viscosity"]) for r in rows])
    with tempfile.TemporaryDirectory() as tmp:
        scene = os.path.join(tmp, "rate.toml")
        with open(scene, "w") as f:
            f.write(SCENE.format(packing=os.path.join(data, "p500_078_s11.dat")))
        r = subprocess.run([thicket, "run", scene, "--out", f"{tmp}/run", "--threads", "1"], capture_output=True, text=True)
        check(r.returncode == 0, f"the rate-controlled run completes {r.stderr[-300:]}")
        with h5py.File(f"{tmp}/run/rheo.h5", "r") as h:
            strain = h["observables/strain/value"][()]
            eta = h["observables/viscosity/value"][()]
            time = h["observables/viscosity/time"][()]
        summary = json.load(open(f"{tmp}/run/summary.json"))
    at = [int(np.argmin(np.abs(lf_strain - s))) for s in strain]
    same = np.abs(lf_strain[at] - strain) < 1e-6
    check(same.sum() == len(strain) == len(lf_strain), f"a record at every LF_DEM record ({same.sum()} of {len(lf_strain)})")
    worst = np.max(np.abs(eta / lf_eta[at] - 1))
    check(worst < 5e-3, f"every record's eta_r within 0.5 % of LF_DEM's (largest difference {worst:.2e})")
    window = (strain >= 1 - 1e-9) & (strain <= 2 + 1e-9)
    ours, theirs = eta[window].mean(), lf_eta[at][window].mean()
    check(abs(ours / theirs - 1) < 5e-3, f"mean eta_r over strain 1-2 {ours:.4f} against LF_DEM's {theirs:.4f}")
    t, v = time[window], eta[window]
    trapezoid = np.sum(0.5 * (v[1:] + v[:-1]) * np.diff(t)) / (t[-1] - t[0])
    check(abs(summary["eta_r"] / trapezoid - 1) < 1e-12,
          f"summary.json's eta_r {summary['eta_r']:.6f} is the records' time average {trapezoid:.6f} "
          f"(their plain mean: {ours:.6f})")
    finish("rate control")
