#!/usr/bin/python3
"""thicket fit and thicket rigidity from the command line: fit.json carries the interface's keys
per mu and the landscape its arrays; NaN rows are dropped with a warning that counts them; rigidity on a 2D
traj.h5 agrees with the run's own rigidity.h5 stream; a 3D traj.h5 is refused with the reason."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

from checks import check, finish  # noqa: E402


def test_fit_rigidity_cli(thicket, root, validate):


    work = tempfile.mkdtemp(prefix=f"thicket_fitcli_{os.getpid()}_")
    try:
        rng = np.random.default_rng(3)
        lines = ["d,mu,phi,stress,eta_r,eta_r_err,Z_L,Z_NL,chi,strain,status,run_dir"]
        for mu, beta in ((0.1, 0.27), (1.0, 0.32)):
            for k in range(30):
                znl, zl = rng.uniform(0.5, 3.0), rng.uniform(0, 2.4)
                chi = 0.25 * znl + beta * zl
                if chi >= 0.97:
                    continue
                lines.append(f"2,{mu},0.7,1,{10 ** (4.477 - 5 * (1 - chi)):.6g},0,{zl},{znl},{chi},3,completed,p{k}")
        lines += ["2,1.0,0.7,1,nan,nan,1,2,0.5,3,completed,x", "2,1.0,0.7,1,50,1,nan,2,0.5,3,completed,y",
                  "2,1.0,0.7,1,50,1,1,2,0.5,1.2,jammed,z"]
        with open(f"{work}/summary.csv", "w") as f:
            f.write("\n".join(lines) + "\n")
        r = subprocess.run([thicket, "fit", f"{work}/summary.csv", "--out", f"{work}/fit", "--grid", "41"],
                           capture_output=True, text=True)
        check(r.returncode == 0, f"fit runs (exit {r.returncode}) {r.stderr[-200:]}")
        check("dropped 2 of" in r.stderr and "without a finite eta_r" in r.stderr, "NaN rows dropped with a counted warning")
        check("dropped 1 of" in r.stderr and "status is not 'completed'" in r.stderr, "a jammed row dropped with a warning")
        fit = json.load(open(f"{work}/fit/fit.json"))
        keys = {"alpha0", "beta0", "alpha0_err", "beta0_err", "alpha", "beta", "alpha_theory", "beta_theory", "loss"}
        check(sorted(fit["per_mu"]) == ["0.1", "1"] and all(keys <= set(m) for m in fit["per_mu"].values()),
              "fit.json has the interface's keys per mu")
        check(abs(fit["per_mu"]["1"]["alpha_theory"] - 0.25) < 1e-12 and fit["d"] == 2, "theoretical alpha = 1/(2d)")
        with h5py.File(f"{work}/fit/landscape.h5") as h:
            check(h["alpha"].shape == (41,) and h["mu_1/loss"].shape == (41, 41) and
                  abs(h["mu_1"].attrs["mu"] - 1.0) < 1e-12, "landscape.h5 holds the axes and one loss array per mu")

        scene = f"{work}/s.toml"
        with open(scene, "w") as f:
            f.write("[system]\nn = 120\nphi = 0.78\n[flow]\nstress = 10.0\n[run]\nstrain_end = 0.15\n"
                    "[output]\nsnapshot_interval = 0.05\nprogress_seconds = 0\n[analysis]\nrigidity_interval = 0.05\n")
        subprocess.run([thicket, "run", scene, "--out", f"{work}/r2"], capture_output=True, check=True)
        r = subprocess.run([thicket, "rigidity", f"{work}/r2/traj.h5"], capture_output=True, text=True)
        j = json.loads(r.stdout) if r.returncode == 0 else {}
        with h5py.File(f"{work}/r2/rigidity.h5", "r") as h:
            stream = {k: h[f"observables/{k}/value"][-1] for k in ("s_max", "bonds", "redundant_bonds", "free_pebbles")}
        check(j and all(j[k] == stream[k] for k in stream), f"rigidity on traj.h5 matches rigidity.h5 ({j.get('bonds')}, {stream})")
        check(j.get("particles") == 120 and j.get("format") == "traj-h5", "the traj.h5 format is detected")
        with open(scene, "w") as f:
            f.write("[system]\ndimension = 3\nn = 40\nphi = 0.5\n[run]\nstrain_end = 0.02\n"
                    "[output]\nsnapshot_interval = 0.01\nprogress_seconds = 0\n")
        subprocess.run([thicket, "run", scene, "--out", f"{work}/r3"], capture_output=True, check=True)
        check(not os.path.exists(f"{work}/r3/rigidity.h5"), "a 3D run streams no pebble game")
        r = subprocess.run([thicket, "rigidity", f"{work}/r3/traj.h5"], capture_output=True, text=True)
        check(r.returncode == 1 and "no deterministic pebble game exists for 3D" in r.stderr, "3D traj.h5 refused with the reason")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("fit/rigidity cli")
