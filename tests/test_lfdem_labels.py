#!/usr/bin/python3
"""tools/lfdem_labels.py on a hand-made sweep of two runs: the second application of the friction law keeps a
sliding contact only where |f_t|^2 > cap^2 (cap mu F_n, or mu (F_n - 1) for the lfdem cap); run a keeps 1 of 4
sliding contacts past strain 0.5 (a fifth, before it, is left out), run b has no sliding contact and takes
the pooled share; Z_L, Z_NL, chi and the sliding fraction move by the formula of the tool's docstring.
    /usr/bin/python3 tests/test_lfdem_labels.py ROOT"""
import csv
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402

root = sys.argv[1]
tool = os.path.join(root, "tools", "lfdem_labels.py")


def run_dir(path, cap_rule, snapshots):
    """snapshots: (strain, [(state, F_n, |f_t| / cap)])."""
    os.makedirs(path)
    with open(os.path.join(path, "scene.resolved.toml"), "w") as f:
        f.write(f'[contact]\nmu = 0.5\nfriction_cap = "{cap_rule}"\n')
    with h5py.File(os.path.join(path, "traj.h5"), "w") as h:
        for k, (strain, contacts) in enumerate(snapshots):
            g = h.create_group(f"contacts/{k:06d}")
            g.attrs["strain"] = strain
            state = np.array([c[0] for c in contacts])
            fn = np.array([c[1] for c in contacts], dtype=float)
            cap = 0.5 * (fn if cap_rule == "mu_fn" else fn - 1.0)
            ft = np.zeros((len(contacts), 3))
            ft[:, 0] = cap * np.array([c[2] for c in contacts]) * 0.6
            ft[:, 2] = cap * np.array([c[2] for c in contacts]) * 0.8
            g["state"], g["normal_force"], g["tangential_force"] = state, fn, ft


with tempfile.TemporaryDirectory() as tmp:
    run_dir(os.path.join(tmp, "a"), "mu_fn_minus_f0",
            [(0.2, [(3, 4.0, 1.01)]), (0.6, [(3, 3.0, 1.0001), (3, 5.0, 0.9999), (2, 2.0, 0.5)]),
             (1.0, [(3, 2.0, 0.9999), (3, 6.0, 0.99), (1, 0.5, 0.0)])])
    run_dir(os.path.join(tmp, "b"), "mu_fn", [(1.0, [(2, 2.0, 0.3)])])
    rows = [{"d": 2, "mu": 0.5, "phi": 0.78, "stress": 10, "Z_L": 2.0, "Z_NL": 1.0, "chi": 0.25 * 1.0 + 0.3 * 2.0,
             "sliding_fraction": 0.2, "alpha": 0.25, "beta": 0.3, "status": "completed", "run_dir": "a"},
            {"d": 2, "mu": 0.5, "phi": 0.78, "stress": 30, "Z_L": 2.5, "Z_NL": 0.5, "chi": 0.25 * 0.5 + 0.3 * 2.5,
             "sliding_fraction": 0.1, "alpha": 0.25, "beta": 0.3, "status": "completed", "run_dir": "b"}]
    with open(os.path.join(tmp, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    r = subprocess.run(["/usr/bin/python3", tool, tmp], capture_output=True, text=True)
    check(r.returncode == 0, f"lfdem_labels runs {r.stderr[-300:]}")
    check("4 sliding contacts" in r.stdout and "1 keep the label" in r.stdout, f"1 of 4 kept: {r.stdout.splitlines()[0]}")
    with open(os.path.join(tmp, "lfdem_labels", "summary.csv"), newline="") as f:
        out = list(csv.DictReader(f))
    keep = 0.25
    moved = (1 - keep) * 0.2 * 3.0
    a = out[0]
    check(abs(float(a["Z_L"]) - (2.0 + moved)) < 1e-12 and abs(float(a["Z_NL"]) - (1.0 - moved)) < 1e-12,
          f"run a: Z_L, Z_NL move by (1 - r) Z_sliding = {moved:.3f}")
    check(abs(float(a["chi"]) - (0.25 * (1.0 - moved) + 0.3 * (2.0 + moved))) < 1e-12, "run a: chi from the moved counts")
    check(abs(float(a["sliding_fraction"]) - keep * 0.2) < 1e-12, "run a: the sliding fraction times r")
    b = out[1]
    check(abs(float(b["sliding_kept"]) - keep) < 1e-12, "run b, no sliding contact: the pooled share")
    check(abs(float(b["Z_L"]) - (2.5 + (1 - keep) * 0.1 * 3.0)) < 1e-12, "run b: moved with the pooled share")
    r = subprocess.run(["/usr/bin/python3", tool, os.path.join(tmp, "none")], capture_output=True, text=True)
    check(r.returncode == 1 and "no summary.csv" in r.stderr, "a directory without summary.csv: exit 1")
finish("lfdem_labels")
