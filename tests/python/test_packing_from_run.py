"""tools/packing_from_run.py --lfdem-binary: a run's checkpoint as LF_DEM's binary configuration, read back
field by field as LF_DEM's readBinaryBaseConfiguration reads it (Configuration.h)."""
import struct
import subprocess

import h5py
import numpy as np

import packing_from_run

SCENE = """[system]
n = 60
phi = 0.78
[flow]
stress = 10
[contact]
mu_rolling = 0.1
[run]
strain_end = 0.05
[output]
progress_seconds = 0
snapshot_interval = 0
[analysis]
rigidity_interval = 0
"""


def read_lfdem_binary(path):
    with open(path, "rb") as f:
        b = f.read()
    switch, fmt, n = struct.unpack_from("<iii", b, 0)
    vf, lx, ly, lz, dx, dy = struct.unpack_from("<6d", b, 12)
    o = 12 + 48
    xa = np.array(struct.unpack_from(f"<{4 * n}d", b, o)).reshape(n, 4)
    o += 32 * n
    (m,) = struct.unpack_from("<I", b, o)
    o += 4
    contacts = [struct.unpack_from("<II6d", b, o + 56 * k) for k in range(m)]
    assert o + 56 * m == len(b)
    return switch, fmt, vf, (lx, ly, lz, dx, dy), xa, contacts


def test_lfdem_binary_holds_the_state_and_the_springs(thicket, tmp_path):
    scene = tmp_path / "s.toml"
    scene.write_text(SCENE)
    subprocess.run([thicket, "run", str(scene), "--out", str(tmp_path / "run"), "--threads", "1"], check=True,
                   capture_output=True)
    out = tmp_path / "conf.bin"
    packing_from_run.write_lfdem_binary(out, *_state(tmp_path / "run"))
    switch, fmt, vf, box, xa, contacts = read_lfdem_binary(out)
    assert (switch, fmt) == (-1, 2)
    with h5py.File(tmp_path / "run" / "checkpoint.h5") as h:
        d = h["dynamics"]
        label, x, a = d["label"][:], d["position"][:], d["radius"][:]
        state, first, second = d["pair_state"][:], d["pair_first"][:], d["pair_second"][:]
        stretch, rolling = d["pair_stretch"][:], d["pair_rolling_stretch"][:]
        lx, ly, lz, offset = d["box"][:]
    assert box == (lx, ly, lz, offset, 0.0)
    assert abs(vf - np.pi * (a ** 2).sum() / (lx * lz)) < 1e-12
    np.testing.assert_array_equal(xa[label, :3], x)  # input order
    np.testing.assert_array_equal(xa[label, 3], a)
    expected = {}
    for k in np.nonzero(state >= 1)[0]:
        i, j = label[first[k]], label[second[k]]
        sign = 1 if i < j else -1
        expected[(min(i, j), max(i, j))] = np.concatenate([sign * stretch[k], sign * rolling[k]])
    assert len(contacts) == len(expected) > 0
    for c in contacts:
        assert c[0] < c[1]
        np.testing.assert_array_equal(np.array(c[2:]), expected[(c[0], c[1])])
    assert any(np.any(np.array(c[5:]) != 0) for c in contacts), "the rolling springs are written"


def _state(run):
    x, a, box, dim, strain, contacts = packing_from_run.read_state(run)
    return x, a, box, dim, contacts
