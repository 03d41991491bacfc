#!/usr/bin/python3
"""The repulsive-force model and rolling friction against LF_DEM (docs/models.md): on the same packings,
with LF_DEM's physics and explicit springs, thicket runs LF_DEM's trajectory to strain 0.3: the time at which
each record's strain is reached within 0.05 % of LF_DEM's (tests/data/lfdem_models_n500), so η_r over any
stretch of it too, and the instantaneous viscosity within 0.2 % at nine records in ten (a contact that forms
right at a record moves that one value more). Without the model the runs part from LF_DEM's by 10 % and more
before strain 0.3, so the check sees the model.
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_models_lfdem.py"""
import csv
import os
import subprocess
import tempfile

import h5py
import numpy as np
import pytest

from checks import check, finish  # noqa: E402

COMMON = """[contact]
mu = 1.0
relaxation_time = -1.0
springs = "explicit"
{contact}
[model]
preset = "lfdem"
[run]
strain_end = 0.3
transient = 0.1
disp_max = 1e-3
[output]
progress_seconds = 0
snapshot_interval = 0
[analysis]
rigidity_interval = 0
"""

CASES = {
    # name: packing, stress, extra [contact] lines, extra sections, stored LF_DEM records
    "repulsion": ("p500_078_s3.dat", 1, 'friction_law = "coulomb"', "[repulsion]\nforce = 1.0\n", "rfm_stress1"),
    "rolling": ("p500_072_s7.dat", 10, "mu_rolling = 0.1", "", "rolling_stress10"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_model_against_lfdem(thicket, root, name):
    packing, stress, contact, extra, records = CASES[name]
    data = os.path.join(root, "tests", "data", "lfdem_models_n500")
    with open(os.path.join(data, f"{records}_viscosity.csv")) as f:
        rows = list(csv.DictReader(f))
    lf_time = np.array([float(r["time"]) for r in rows])
    lf_strain = np.array([float(r["strain"]) for r in rows])
    lf_eta = np.array([float(r["viscosity"]) for r in rows])
    with tempfile.TemporaryDirectory() as tmp:
        results = {}
        for variant, lines, more in (("model", contact, extra), ("without", "", "")):
            scene = os.path.join(tmp, f"{variant}.toml")
            with open(scene, "w") as f:
                f.write(f'[system]\nconfiguration = "{os.path.join(data, packing)}"\n[flow]\nstress = {stress}\n')
                f.write(COMMON.format(contact=lines if variant == "model" or "coulomb" in lines else ""))
                f.write(more)
            out = f"{tmp}/{variant}"
            r = subprocess.run([thicket, "run", scene, "--out", out, "--threads", "1"], capture_output=True, text=True)
            check(r.returncode == 0, f"{name}, {variant}: the run completes {r.stderr[-300:]}")
            with h5py.File(f"{out}/rheo.h5", "r") as h:
                results[variant] = (h["observables/strain/value"][()], h["observables/viscosity/value"][()],
                                    h["observables/strain/time"][()])
    strain, eta, time = results["model"]
    at = [int(np.argmin(np.abs(strain - s))) for s in lf_strain]
    check(np.all(np.abs(strain[at] - lf_strain) < 1e-6), f"{name}: a record at every LF_DEM record")
    late = np.max(np.abs(time[at][1:] / lf_time[1:] - 1))
    check(late < 5e-4, f"{name}: each record's time within 0.05 % of LF_DEM's (largest difference {late:.2e})")
    off = np.abs(eta[at] / lf_eta - 1)
    share = np.mean(off < 2e-3)
    check(share >= 0.9, f"{name}: {share:.0%} of the records' viscosities within 0.2 % of LF_DEM's "
          f"(median difference {np.median(off):.1e})")
    s0, e0, _ = results["without"]
    apart = np.max(np.abs(e0[[int(np.argmin(np.abs(s0 - s))) for s in lf_strain]] / lf_eta - 1))
    check(apart > 0.1, f"{name}: without the model the run is {apart:.0%} away from LF_DEM's at some record")
    finish(f"{name} against LF_DEM")
