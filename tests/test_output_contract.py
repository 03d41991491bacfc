#!/usr/bin/python3
"""The files a run writes, read as outside scripts read them (interface.md): h5py on rheo.h5, tomllib on
scene.resolved.toml, json on summary.json. Runs a tiny scene with the thicket binary."""
import json
import subprocess
import sys
import tempfile
import tomllib

import h5py
import numpy as np

thicket = sys.argv[1]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


with tempfile.TemporaryDirectory() as tmp:
    scene = f"{tmp}/tiny.toml"
    with open(scene, "w") as f:
        f.write("[system]\nn = 120\nphi = 0.72\n[contact]\nmu = 0.0\n[flow]\nstress = 2.0\n[run]\nstrain_end = 0.2\n"
                "transient = 0.0\n[output]\ninterval = 0.02\nprogress_seconds = 0\n")
    out = f"{tmp}/tiny"
    proc = subprocess.run([thicket, "run", scene, "--out", out, "--threads", "2"], capture_output=True, text=True)
    check(proc.returncode == 0, "run exits 0")
    check(f"output: {out}" in proc.stdout, "the run says where its output went")
    check("factorisation" in proc.stdout and "other" in proc.stdout, "timing table printed")
    with h5py.File(f"{out}/rheo.h5", "r") as h:
        check(list(h["h5md"].attrs["version"]) == [1, 1], "H5MD version attribute")
        for name in ["strain", "shear_rate", "viscosity", "dt", "max_overlap"]:
            g = h[f"observables/{name}"]
            check(set(g.keys()) >= {"step", "time", "value"}, f"{name} has step, time, value")
        strain = h["observables/strain/value"][:]
        check(strain[0] == 0.0, "first record at strain 0")
        check(np.allclose(np.diff(strain), 0.02, atol=1e-9), "records every output.interval of strain")
        eta = h["observables/viscosity/value"][:]
        rate = h["observables/shear_rate/value"][:]
        check(np.allclose(eta * rate, 2.0, rtol=1e-10), "eta_r * shear rate = sigma/sigma0 (stress control)")
        check("scene" in h["parameters"].attrs, "resolved scene stored in /parameters")
    with open(f"{out}/scene.resolved.toml", "rb") as f:
        resolved = tomllib.load(f)
    check(resolved["system"]["n"] == 120 and resolved["contact"]["kn"] == 200.0
          and resolved["contact"]["kn_scaling"] == "stress", "resolved scene has every key, defaults included")
    with open(f"{out}/summary.json") as f:
        summary = json.load(f)
    check(summary["status"] == "completed", "summary status completed")
    check(summary["steps"] > 0 and summary["wall_seconds"] > 0, "summary steps and wall time")
    check("eta_r" in summary and "eta_r_err" in summary, "summary has eta_r and its error")

print(f"output contract: {0 if failures else 1} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
