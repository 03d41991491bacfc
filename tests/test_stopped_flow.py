#!/usr/bin/python3
"""Jammed only when the flow has stopped (docs/physics.md §7). A packing past jamming (N = 200, phi = 0.82,
mu = 1, sigma/sigma0 = 10) still stops as `jammed` within a small strain; a start at kn = 800 per unit stress
from a packing steady at kn 53 (LF_DEM's physics, sigma/sigma0 = 100), whose start-up drives the shear rate
negative for a hundred evaluations in a row, runs through them and completes.
With --validate also the sigma/sigma0 = 100 flow at LF_DEM's physics and step (implicit springs, disp_max
1e-3) on a 2D N = 500 packing at phi = 0.78 (thicket init --seed 2), strain 0-4: it completes, and eta_r over
strain 1-4 is within 30 % of LF_DEM's on the same packing (docs/physics-choices.md, stopped flows).
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_stopped_flow.py   (THICKET_VALIDATE=1: the long variant)"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from checks import check, finish  # noqa: E402


def test_stopped_flow(thicket, root, validate):
    root = os.path.abspath(root)
    LFDEM_ETA_R = 3334.0  # LF_DEM 00fa7cc0 on the same packing, strain 1-4 (docs/physics-choices.md, stopped flows)

    LFDEM_PHYSICS = """
    [contact]
    mu = 1.0
    relaxation_time = -1.0
    [model]
    preset = "lfdem"
    [output]
    progress_seconds = 0
    snapshot_interval = 0
    [analysis]
    rigidity_interval = 0
    """


    def run(work, name, packing, stress, strain, extra=""):
        scene = os.path.join(work, name + ".toml")
        with open(scene, "w") as f:
            f.write(f'[system]\nconfiguration = "{packing}"\n[flow]\nstress = {stress}\n[run]\nstrain_end = {strain}\n'
                    f'transient = {min(1.0, strain / 4)}\n{extra}')
        out = os.path.join(work, name)
        r = subprocess.run([thicket, "run", scene, "--out", out, "--threads", "1"], capture_output=True, text=True)
        path = os.path.join(out, "summary.json")
        return (json.load(open(path)) if os.path.exists(path) else {}), r


    def margins(out):
        with h5py.File(os.path.join(out, "rheo.h5"), "r") as h:
            return h["observables/flow_margin/value"][()]

    def init(work, n, phi, seed):
        path = os.path.join(work, f"n{n}_phi{phi}_seed{seed}.dat")
        subprocess.run([thicket, "init", "-n", str(n), "--phi", str(phi), "--seed", str(seed), "-o", path],
                       check=True, capture_output=True)
        return path


    work = tempfile.mkdtemp(prefix=f"thicket_stopped_{os.getpid()}_")
    try:
        s, r = run(work, "jam", init(work, 200, 0.82, 1), 10, 1.0, "[contact]\nmu = 1.0\n[output]\nprogress_seconds = 0\n")
        check(s.get("status") == "jammed" and s.get("strain", 1) < 0.1,
              f"phi = 0.82 stops as jammed within 0.1 strain: {s.get('status')} at {s.get('strain')} ({s.get('reason')})")
        check("the flow stopped" in s.get("reason", ""), "the reason says the flow stopped")
        margin = margins(os.path.join(work, "jam"))
        check(np.isnan(margin[0]) and np.isfinite(margin[-1]) and margin[-1] < 0.5,
              f"flow_margin: not judged at the start, well under 1 by the last record before the stop ({margin[-1]:.3g})")
        steady = os.path.join(root, "bench", "packings", "n500_steady.dat")
        s, r = run(work, "kn800", steady, 100, 0.02, LFDEM_PHYSICS.replace("[contact]\n", '[contact]\nkn = 800\nkn_scaling = "stress"\n'))
        check(s.get("status") == "completed", f"the kn = 800 start completes: {s.get('status')} ({s.get('reason')}) {r.stderr[-300:]}")
        margin = margins(os.path.join(work, "kn800"))
        check(np.all(np.isnan(margin) | (margin > 0.01)), "the flow_margin of a flow that completes stays above the rule's 0.01")
        check(s.get("negative_rate_evaluations", 0) > 50 and 0 < s.get("negative_rate_time_fraction", 0) < 0.5,
              f"through {s.get('negative_rate_evaluations')} negative-rate evaluations, "
              f"{s.get('negative_rate_time_fraction')} of the time")
        if validate:
            s, r = run(work, "s100", init(work, 500, 0.78, 2), 100, 4.0, "disp_max = 1e-3\n" + LFDEM_PHYSICS)
            check(s.get("status") == "completed" and abs(s.get("strain", 0) - 4) < 1e-6,
                  f"sigma/sigma0 = 100 completes to strain 4: {s.get('status')} at {s.get('strain')} ({s.get('reason')})")
            eta = s.get("eta_r") or 0
            check(abs(eta / LFDEM_ETA_R - 1) < 0.3, f"eta_r over 1-4 {eta:.0f}, LF_DEM {LFDEM_ETA_R:.0f} (within 30 %)")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("stopped flow")
