"""bench/scene_text.py: a bench scene's generated packing replaced by a packing file, and a failed run
stopping the script with the run's exit code."""
import os
import stat

import pytest

import scene_text

SCENE = "[system]\nn = 500\nphi = 0.76\nseed = 3\n[flow]\nstress = 10.0\n"


def test_from_packing_replaces_the_generated_packing():
    out = scene_text.from_packing(SCENE, "packing.dat")
    assert f'configuration = "{os.path.abspath("packing.dat")}"' in out
    assert "n = 500" not in out and "seed = 3" not in out
    assert out.endswith("[flow]\nstress = 10.0\n")


def test_from_packing_refuses_a_scene_without_a_generated_packing():
    with pytest.raises(ValueError):
        scene_text.from_packing("[flow]\nstress = 1.0\n", "packing.dat")


def test_timed_run_stops_on_a_failed_run(tmp_path):
    fake = tmp_path / "thicket"
    fake.write_text("#!/bin/sh\necho 'error: bad scene' >&2\nexit 1\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    with pytest.raises(SystemExit) as e:
        scene_text.timed_run(str(fake), "scene.toml", str(tmp_path / "out"), 1)
    assert "exit 1" in str(e.value) and "bad scene" in str(e.value)


def test_timed_run_returns_the_wall_time(tmp_path):
    fake = tmp_path / "thicket"
    fake.write_text("#!/bin/sh\nexit 0\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    assert scene_text.timed_run(str(fake), "scene.toml", str(tmp_path / "out"), 1) >= 0


def test_side_by_side_sets_lfdem_stiffness_from_thicket_kn(tmp_path):
    """--kn K: LF_DEM's kn is 6 pi K in its stress units (1000 s is thicket's 53.05), the rest of the file kept."""
    import side_by_side
    params = tmp_path / "p.txt"
    params.write_text("disp_max = 1e-3;\ntime_end = 0.2h;\nkn = 1000s;\nkt = 0.5kn;\n")
    side_by_side.write_lfdem_params(str(params), str(tmp_path / "w"), 0.05, 0.01, kn=800.0)
    text = (tmp_path / "w" / "params.txt").read_text()
    assert "kn = 15079.6s;" in text and "kt = 0.5kn;" in text and "time_end = 0.05h;" in text
    side_by_side.write_lfdem_params(str(params), str(tmp_path / "v"), 0.05, 0.01)
    assert "kn = 1000s;" in (tmp_path / "v" / "params.txt").read_text()
