#!/usr/bin/python3
"""Every figure command of docs/analysis.md §6 (tools/figures.py 1-9) runs on a small stored sweep
(examples/study-2d/results/summary.csv, with fit.json made here by thicket fit and a tiny 2D run for the
contact network) and writes a non-empty PNG; a figure without its data says what to run, with exit 1."""
import os
import shutil
import subprocess
import sys
import tempfile

from checks import check, finish  # noqa: E402


def test_figures(thicket, root, validate):


    figures = [sys.executable if sys.executable.startswith("/usr/bin/") else "/usr/bin/python3",
               os.path.join(root, "tools", "figures.py")]
    work = tempfile.mkdtemp(prefix=f"thicket_figures_{os.getpid()}_")
    try:
        shutil.copy(os.path.join(root, "examples", "study-2d", "results", "summary.csv"), work)
        r = subprocess.run(figures + ["3", work, "--out", f"{work}/f.png"], capture_output=True, text=True)
        check(r.returncode == 1 and "run first: thicket fit" in r.stderr, "figure 3 without fit.json says what to run")
        r = subprocess.run([thicket, "fit", f"{work}/summary.csv"], capture_output=True, text=True)
        check(r.returncode == 0 and os.path.exists(f"{work}/fit.json"), f"thicket fit on the stored sweep {r.stderr[-200:]}")
        scene = os.path.join(work, "tiny.toml")
        with open(scene, "w") as f:
            f.write("[system]\nn = 40\nphi = 0.74\n[run]\nstrain_end = 0.1\n[output]\nsnapshot_interval = 0.05\n"
                    "progress_seconds = 0\n")
        subprocess.run([thicket, "run", scene, "--out", f"{work}/tiny"], capture_output=True, check=True)
        for n in range(1, 10):
            out = f"{work}/fig{n}.png"
            extra = ["--run", f"{work}/tiny"] if n == 9 else []
            r = subprocess.run(figures + [str(n), work, "--out", out] + extra, capture_output=True, text=True)
            ok = r.returncode == 0 and os.path.exists(out) and os.path.getsize(out) > 1000
            if ok:
                with open(out, "rb") as f:
                    ok = f.read(8) == b"\x89PNG\r\n\x1a\n"
            check(ok, f"figure {n} writes a PNG ({r.stdout.strip() or r.stderr.strip()[-200:]})")
        shutil.copy(os.path.join(root, "examples", "study-2d", "results", "rigidity_onset.json"), work)
        r = subprocess.run(figures + ["6", work, "--out", f"{work}/fig6_onset.png"], capture_output=True, text=True)
        check(r.returncode == 0 and os.path.getsize(f"{work}/fig6_onset.png") > 1000,
              f"figure 6 with the binned snapshots of rigidity_onset.json {r.stderr.strip()[-200:]}")
        # 3D: the network is a slice in y; the bonds drawn are those between two particles within the slab
        scene3 = os.path.join(work, "tiny3.toml")
        with open(scene3, "w") as f:
            f.write("[system]\ndimension = 3\nn = 60\nphi = 0.55\n[contact]\nmu = 1\n[flow]\nstress = 3\n"
                    "[run]\nstrain_end = 0.1\n[output]\nsnapshot_interval = 0.05\nprogress_seconds = 0\n")
        subprocess.run([thicket, "run", scene3, "--out", f"{work}/tiny3"], capture_output=True, check=True)
        import importlib.util
        import h5py
        import matplotlib.pyplot as plt
        import numpy as np
        spec = importlib.util.spec_from_file_location("contact_network", os.path.join(root, "tools", "contact_network.py"))
        contact_network = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(contact_network)
        draw_network = contact_network.draw_network
        with h5py.File(f"{work}/tiny3/traj.h5", "r") as h:
            t = h["particles/trajectory"]
            x, r = t["position/value"][-1], t["radius"][:]
            ly = t["box/edges/value"][-1][1][1]
            c = h[f"contacts/{t['position/value'].shape[0] - 1:06d}"]
            ci, cj, cs = c["i"][:], c["j"][:], c["state"][:]
        for slab in (1.4, 3.0, 1e9):
            dy = x[:, 1] - ly / 2
            inside = np.abs(dy - ly * np.round(dy / ly)) < slab
            both = inside[ci] & inside[cj]
            fig, ax = plt.subplots()
            locked, other, _, _ = draw_network(ax, f"{work}/tiny3/traj.h5", -1, slab)
            plt.close(fig)
            check(len(ci) > 0 and (locked, other) == (int((both & (cs == 2)).sum()), int((both & (cs != 2)).sum())),
                  f"3D slice |y - ly/2| < {slab:g}: {locked} locked + {other} other bonds drawn of {len(ci)}")
        r = subprocess.run(figures + ["9", work, "--out", f"{work}/fig9_3d.png", "--run", f"{work}/tiny3"],
                           capture_output=True, text=True)
        check(r.returncode == 0 and os.path.getsize(f"{work}/fig9_3d.png") > 1000, "figure 9 draws a 3D slice")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("figures")
