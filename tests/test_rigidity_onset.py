#!/usr/bin/python3
"""tools/rigidity_onset.py on a hand-made 2D sweep of two runs whose rheo.h5 and rigidity.h5 carry known
snapshots: chi bins of 0.02 with spanning shares 0, 1/4 and 3/4 put chi_p at 0.84 (linear between bin
centres); a spanning snapshot before strain 0.1 is left out, one whose step has no chi is counted as such;
a 3D row is refused with exit code 1.
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_rigidity_onset.py"""
import csv
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from checks import check, finish  # noqa: E402


def test_rigidity_onset(thicket, root, validate):
    tool = os.path.join(root, "tools", "rigidity_onset.py")


    def series(group, name, steps, values):
        g = group.create_group(name)
        g["step"] = np.asarray(steps, dtype=np.int64)
        g["time"] = np.asarray(steps, dtype=float)
        g["value"] = np.asarray(values, dtype=float)


    def write_run(path, snaps, extra_step=None):
        """snaps: (step, strain, chi, s_max_fraction); extra_step: a rigidity step with no chi sample."""
        os.makedirs(path)
        steps = [s[0] for s in snaps]
        with h5py.File(os.path.join(path, "rheo.h5"), "w") as h:
            series(h.create_group("observables"), "chi", steps, [s[2] for s in snaps])
        r_steps = steps + ([extra_step] if extra_step else [])
        with h5py.File(os.path.join(path, "rigidity.h5"), "w") as h:
            o = h.create_group("observables")
            series(o, "s_max_fraction", r_steps, [s[3] for s in snaps] + ([0.9] if extra_step else []))
            series(o, "strain", r_steps, [s[1] for s in snaps] + ([1.0] if extra_step else []))


    def summary(path, rows):
        with open(os.path.join(path, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["d", "mu", "phi", "stress", "status", "run_dir"])
            w.writeheader()
            w.writerows(rows)


    with tempfile.TemporaryDirectory() as tmp:
        # bin [0.80, 0.82): 2 snapshots, none spanning; [0.82, 0.84): 4, one spanning; [0.84, 0.86): 4, three.
        write_run(os.path.join(tmp, "a"), [(10, 0.05, 0.50, 0.9), (20, 0.2, 0.805, 0.0), (30, 0.3, 0.815, 0.0),
                                           (40, 0.4, 0.825, 0.0), (50, 0.5, 0.835, 0.6)], extra_step=55)
        write_run(os.path.join(tmp, "b"), [(20, 0.2, 0.825, 0.1), (30, 0.3, 0.835, 0.2), (40, 0.4, 0.845, 0.7),
                                           (50, 0.5, 0.845, 0.8), (60, 0.6, 0.855, 0.3), (70, 0.7, 0.855, 1.0)])
        summary(tmp, [{"d": 2, "mu": 1, "phi": 0.78, "stress": 10, "status": "completed", "run_dir": "a"},
                      {"d": 2, "mu": 1, "phi": 0.78, "stress": 30, "status": "jammed", "run_dir": "b"}])
        r = subprocess.run(["/usr/bin/python3", tool, tmp], capture_output=True, text=True)
        check(r.returncode == 0, f"rigidity_onset runs {r.stderr[-300:]}")
        out = json.load(open(os.path.join(tmp, "rigidity_onset.json")))
        p = out["pooled"]
        check(p["snapshots"] == 10, f"10 snapshots kept, the one before strain 0.1 left out ({p['snapshots']})")
        check(out["snapshots_without_chi"] == 1, "the snapshot with no chi at its step is counted")
        shares = [round(b["spanning_fraction"], 6) for b in p["bins"]]
        check(shares == [0.0, 0.25, 0.75], f"spanning shares per bin 0, 1/4, 3/4 ({shares})")
        medians = [round(b["median"], 6) for b in p["bins"]]
        check(medians == [0.0, 0.15, 0.75], f"median S_max/N per bin 0, 0.15, 0.75 ({medians})")
        check(p["chi_p"] is not None and abs(p["chi_p"] - 0.84) < 1e-9, f"chi_p = 0.84 ({p['chi_p']})")
        check(abs(p["lowest_chi_spanning"] - 0.835) < 1e-12, "lowest chi of a spanning snapshot 0.835")
        check(out["per_mu"]["1"]["chi_p"] == p["chi_p"], "one mu: its chi_p is the pooled one")
        check(os.path.exists(os.path.join(tmp, "rigidity_onset.png")), "the figure is drawn")

        summary(tmp, [{"d": 3, "mu": 1, "phi": 0.6, "stress": 10, "status": "completed", "run_dir": "a"}])
        r = subprocess.run(["/usr/bin/python3", tool, tmp], capture_output=True, text=True)
        check(r.returncode == 1 and "2D only" in r.stderr, f"a 3D sweep is refused: {r.stderr.strip()}")
        r = subprocess.run(["/usr/bin/python3", tool, os.path.join(tmp, "nothing")], capture_output=True, text=True)
        check(r.returncode == 1 and "no summary.csv" in r.stderr, "a directory without summary.csv is refused")
    finish("rigidity_onset")
