#!/usr/bin/python3
"""analysis.labels (docs/analysis.md §1): a short frictional run under "law" and under "lfdem_output" follows
the same trajectory (identical viscosity at every record); LF_DEM's output labels move sliding contacts to
locked, never the other way, and leave the total alone; `thicket analyze --set analysis.labels=...` of the
law run counts the snapshot records exactly as the live run under those labels did, and `thicket rigidity
--labels lfdem_output` on a snapshot plays the game the live run played there.
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_contact_labels.py"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from checks import check, finish  # noqa: E402


SCENE = """
[system]
n = 120
phi = 0.78
seed = 3
[flow]
stress = 30
[contact]
mu = 1.0
[run]
strain_end = 0.3
transient = 0.1
[output]
progress_seconds = 0
snapshot_interval = 0.05
[analysis]
rigidity_interval = 0.05
"""


def test_contact_labels(thicket, root, validate):


    def series(path, name, group="observables"):
        with h5py.File(path, "r") as h:
            return h[f"{group}/{name}/value"][:]


    work = tempfile.mkdtemp(prefix=f"thicket_labels_{os.getpid()}_")
    try:
        scene = os.path.join(work, "scene.toml")
        with open(scene, "w") as f:
            f.write(SCENE)
        law, lf, an = (os.path.join(work, d) for d in ("law", "lf", "law_analyzed"))
        for out, labels in ((law, "law"), (lf, "lfdem_output")):
            r = subprocess.run([thicket, "run", scene, "--out", out, "--threads", "1", "--set", f'analysis.labels="{labels}"'],
                               capture_output=True, text=True)
            check(r.returncode == 0, f"the run under {labels} labels finishes (exit {r.returncode}) {r.stderr[-200:]}")
        check(np.array_equal(series(law + "/rheo.h5", "viscosity"), series(lf + "/rheo.h5", "viscosity")),
              "the labels do not touch the trajectory: identical viscosity at every record")
        sl, sf = series(law + "/rheo.h5", "contacts_sliding"), series(lf + "/rheo.h5", "contacts_sliding")
        ll, lfl = series(law + "/rheo.h5", "contacts_locked"), series(lf + "/rheo.h5", "contacts_locked")
        check(np.all(sf <= sl) and np.array_equal(sl + ll, sf + lfl) and sl.sum() > 0 and sf.sum() < sl.sum(),
              f"sliding contacts become locked ({sl.sum():.0f} sliding under the law, {sf.sum():.0f} in LF_DEM's output)")
        r = subprocess.run([thicket, "analyze", law, "--out", an, "--set", 'analysis.labels="lfdem_output"'],
                           capture_output=True, text=True)
        check(r.returncode == 0, f"thicket analyze relabels a thicket run (exit {r.returncode}) {r.stderr[-200:]}")
        strain_an, strain_lf = series(an + "/rheo.h5", "strain"), series(lf + "/rheo.h5", "strain")
        at = [int(np.argmin(abs(strain_lf - s))) for s in strain_an]
        same = all(np.array_equal(series(an + "/rheo.h5", n), series(lf + "/rheo.h5", n)[at])
                   for n in ("contacts_sliding", "contacts_locked", "chi", "Z_L", "Z_NL"))
        check(len(at) >= 6 and same, f"analyze and the live run agree on the {len(at)} snapshot records")
        check(np.array_equal(series(an + "/rigidity.h5", "s_max"), series(lf + "/rigidity.h5", "s_max")),
              "and on S_max at every pebble-game record")
        r = subprocess.run([thicket, "rigidity", law + "/traj.h5", "--snapshot", "-1", "--labels", "lfdem_output"],
                           capture_output=True, text=True)
        live = series(lf + "/rigidity.h5", "s_max")[-1]
        check(r.returncode == 0 and json.loads(r.stdout)["s_max"] == live, f"thicket rigidity --labels lfdem_output: S_max {live:.0f}")
        r = subprocess.run([thicket, "analyze", law, "--out", an + "2", "--set", 'analysis.labels="lfdem"'], capture_output=True, text=True)
        check(r.returncode == 1 and "analysis.labels" in r.stderr, f"a bad label name is an input error: {r.stderr.strip()[:120]}")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("contact labels")
