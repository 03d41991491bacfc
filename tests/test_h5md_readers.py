#!/usr/bin/python3
"""traj.h5 read by MDAnalysis's H5MD reader with its defaults, 2D and 3D: the frames, times,
positions and velocities equal what h5py reads from the file, the box dimensions are the box's edges (a 2D
monolayer's y edge its thickness, twice the largest radius), the units are the ones the file declares; and
the extended XYZ export read by ASE, where Debian's python3-ase is installed."""
import os
import shutil
import subprocess
import sys
import tempfile
import warnings

import h5py
import numpy as np

warnings.filterwarnings("ignore", category=DeprecationWarning)
from MDAnalysis.coordinates.H5MD import H5MDReader  # noqa: E402

from checks import check, finish  # noqa: E402


def test_h5md_readers(thicket, root, validate):


    work = tempfile.mkdtemp(prefix=f"thicket_h5md_{os.getpid()}_")
    try:
        for d, n, phi in ((2, 120, 0.74), (3, 120, 0.5)):
            out = os.path.join(work, f"d{d}")
            r = subprocess.run([thicket, "run", os.path.join(root, "tests", "bad_input", "good.toml"), "--out", out,
                                "--threads", "1", "--set", f"system.dimension={d}",
                                "--set", f"system.n={n}", "--set", f"system.phi={phi}", "--set", "run.strain_end=0.06",
                                "--set", "output.snapshot_interval=0.02", "--set", "output.progress_seconds=0"],
                               capture_output=True, text=True)
            check(r.returncode == 0, f"{d}D run (exit {r.returncode}) {r.stderr[-200:]}")
            path = f"{out}/traj.h5"
            with h5py.File(path, "r") as h:
                t = h["particles/trajectory"]
                x, v, time = t["position/value"][:], t["velocity/value"][:], t["position/time"][:]
                edges, radius = t["box/edges/value"][:], t["radius"][:]
            reader = H5MDReader(path)  # MDAnalysis's defaults: convert_units=True
            check(reader.n_atoms == n and reader.n_frames == len(x), f"{d}D: {reader.n_atoms} atoms, {reader.n_frames} frames")
            check(reader.units["length"] == "Angstrom" and reader.units["time"] == "ps",
                  f"{d}D: the units the file declares pass the numbers through ({reader.units})")
            same, boxes = True, True
            for k, ts in enumerate(reader):
                same = same and np.allclose(ts.positions, x[k], rtol=1e-6, atol=1e-5) and \
                    np.allclose(ts.velocities, v[k], rtol=1e-6, atol=1e-6) and abs(ts.time - time[k]) < 1e-9 * max(1, time[k])
                ly = 2 * radius.max() if d == 2 else edges[k][1][1]
                boxes = boxes and ts.dimensions is not None and \
                    np.allclose(ts.dimensions, [edges[k][0][0], ly, edges[k][2][2], 90, 90, 90], rtol=1e-6)
            check(same, f"{d}D: every frame's positions, velocities and time equal h5py's")
            check(boxes, f"{d}D: box dimensions from the edges ({reader.ts.dimensions})")
            reader.close()
            try:
                import ase.io
            except ImportError:
                print(f"skip {d}D: the XYZ export against ASE (python3-ase not installed)")
                continue
            xyz = os.path.join(work, f"d{d}.xyz")
            subprocess.run(["/usr/bin/python3", os.path.join(root, "tools", "export_xyz.py"), path, xyz], check=True,
                           capture_output=True)
            frames = ase.io.read(xyz, index=":")
            check(len(frames) == len(x) and np.allclose(frames[-1].get_positions(), x[-1], atol=1e-8),
                  f"{d}D: ASE reads the extended XYZ export ({len(frames)} frames, positions equal)")
            cell = frames[-1].get_cell()
            check(abs(cell[0][0] - edges[-1][0][0]) < 1e-8 and abs(cell[2][2] - edges[-1][2][2]) < 1e-8,
                  f"{d}D: the XYZ lattice is the box")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("h5md readers")
