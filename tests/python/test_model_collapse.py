"""tools/model_collapse.py: a flow curve's points with their steady Z_RL and chi + gamma Z_RL."""
import subprocess

import h5py
import numpy as np

import model_collapse

SCENE = """[system]
n = 60
phi = 0.78
[flow]
stress = {stress}
[contact]
mu_rolling = 0.1
[run]
strain_end = 0.1
transient = 0.05
[output]
progress_seconds = 0
snapshot_interval = 0
[analysis]
rigidity_interval = 0
"""


def test_points_carry_the_rolling_term(thicket, tmp_path):
    curve = tmp_path / "curve"
    curve.mkdir()
    rows = ["stress,eta_r,eta_r_err,status,run_dir"]
    for s in (3, 30):
        scene = tmp_path / f"s{s}.toml"
        scene.write_text(SCENE.format(stress=s))
        run = curve / f"stress_{s}"
        subprocess.run([thicket, "run", str(scene), "--out", str(run), "--threads", "1"], check=True,
                       capture_output=True)
        rows.append(f"{s},,,completed,{run}")
    (curve / "flow_curve.csv").write_text("\n".join(rows) + "\n")
    points = model_collapse.curve_points(str(curve), 1 / 6)
    assert [p["stress"] for p in points] == [3, 30]
    for p, s in zip(points, (3, 30)):
        with h5py.File(curve / f"stress_{s}" / "rheo.h5") as h:
            strain = h["observables/strain/value"][()]
            t = h["observables/Z_RL/time"][()]
            z = h["observables/Z_RL/value"][()]
        w = strain >= 0.05 - 1e-9
        expected = np.sum(0.5 * (z[w][1:] + z[w][:-1]) * np.diff(t[w])) / (t[w][-1] - t[w][0])
        assert abs(p["Z_RL"] - expected) < 1e-12
        assert abs(p["chi_rolling"] - (p["chi"] + expected / 6)) < 1e-12
    assert points[1]["Z_RL"] > 0, "at sigma/sigma0 = 30 contacts are frictional and rolling-locked"
