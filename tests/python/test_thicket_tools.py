"""The tools' package (tools/thicket_tools): the binary, a run, a study."""
import json
import os
import stat

import h5py
import numpy as np
import pytest

import thicket_tools as tt


def fake_binary(tmp_path, script):
    p = tmp_path / "thicket"
    p.write_text("#!/bin/sh\n" + script)
    p.chmod(p.stat().st_mode | stat.S_IEXEC)
    return str(p)


def test_the_binary_is_this_checkouts_build_unless_THICKET_says(monkeypatch):
    monkeypatch.delenv("THICKET", raising=False)
    assert tt.default_binary().endswith(os.path.join("build", "engine", "thicket"))
    assert os.path.isdir(os.path.join(os.path.dirname(tt.default_binary()), "..", "..", "engine"))
    monkeypatch.setenv("THICKET", "/opt/thicket")
    assert tt.default_binary() == "/opt/thicket"


def test_call_captures_and_require_stops_with_the_error(tmp_path):
    ok = fake_binary(tmp_path, 'echo "args: $*"\n')
    assert tt.call(ok, "fit", 3).stdout.strip() == "args: fit 3"
    bad = fake_binary(tmp_path, "echo 'error: no such key' >&2\nexit 1\n")
    with pytest.raises(SystemExit) as e:
        tt.require(bad, "run", "x.toml", what="the run")
    assert "the run failed (exit 1)" in str(e.value) and "no such key" in str(e.value)


def test_a_run_directory(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    (run / "summary.json").write_text(json.dumps({"status": "completed", "eta_r": 12.5}))
    (run / "scene.resolved.toml").write_text("[flow]\nstress = 10.0\n")
    with h5py.File(run / "rheo.h5", "w") as f:
        for name, v in {"strain": [0, 0.1], "viscosity": [10.0, 12.0]}.items():
            g = f.create_group(f"observables/{name}")
            g["value"], g["time"], g["step"] = v, [0.0, 1.0], [0, 5]
    assert tt.summary(str(run))["eta_r"] == 12.5
    assert tt.resolved_scene(str(run))["flow"]["stress"] == 10.0
    values, time = tt.observables(str(run), ["strain", "viscosity", "chi"])
    assert set(values) == {"strain", "viscosity"} and np.array_equal(time, [0.0, 1.0])
    assert np.array_equal(values["viscosity"], [10.0, 12.0])


def test_a_study(tmp_path):
    (tmp_path / "summary.csv").write_text("mu,eta_r,status\n0.1,10,completed\n1,nan,jammed\n")
    rows = tt.study_rows(str(tmp_path))
    assert [r["status"] for r in rows] == ["completed", "jammed"]
