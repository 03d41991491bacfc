#!/usr/bin/python3
"""The same scene and seed give bit-identical rheo.h5 values and final state at 1, 2 and 3 TBB threads, for a
2D and a 3D frictional run solved by Cholesky, a 3D one solved by conjugate gradients and a 2D one with implicit
contact springs (gathers instead of scatters, sums over fixed chunks in chunk order, fixed-chunk pair lists)."""
import json
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def test_determinism(thicket, root, validate):
    failures, passed = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for d, n, phi, linear, springs in ((2, 200, 0.77, "auto", "explicit"), (3, 120, 0.55, "cholesky", "explicit"),
                                           (3, 120, 0.55, "cg", "explicit"), (2, 200, 0.77, "auto", "implicit")):
            scene = f"{tmp}/d{d}_{linear}_{springs}.toml"
            with open(scene, "w") as f:
                f.write(f"[system]\ndimension = {d}\nn = {n}\nphi = {phi}\n[flow]\nstress = 10.0\n"
                        f"[contact]\nsprings = \"{springs}\"\n[run]\n"
                        f"strain_end = 0.1\n[solver]\nlinear = \"{linear}\"\n[output]\nprogress_seconds = 0\n")
            runs = []
            # 3 on 2 cores: more threads than cores, other chunk-to-thread assignments
            for t in (1, 2, 3):
                out = f"{tmp}/d{d}_{linear}_{springs}_t{t}"
                code = subprocess.run([thicket, "run", scene, "--out", out, "--threads", str(t)],
                                      capture_output=True).returncode
                runs.append((out, code))
            ok = all(code == 0 for _, code in runs)
            if ok:
                for other in runs[1:]:
                    with h5py.File(f"{runs[0][0]}/rheo.h5", "r", libver="latest", swmr=True) as a, \
                            h5py.File(f"{other[0]}/rheo.h5", "r", libver="latest", swmr=True) as b:
                        ok = ok and all(np.array_equal(a[f"observables/{k}/value"][:], b[f"observables/{k}/value"][:], equal_nan=True)
                                        for k in a["observables"])
                    with h5py.File(f"{runs[0][0]}/checkpoint.h5") as a, h5py.File(f"{other[0]}/checkpoint.h5") as b:
                        ok = ok and np.array_equal(a["dynamics/position"][:], b["dynamics/position"][:])
            if ok and linear == "cg":  # the case is about conjugate gradients: they must have run
                ok = json.load(open(f"{runs[0][0]}/summary.json"))["pcg_solves"] > 0
            solver = "conjugate gradients" if linear == "cg" else "Cholesky"  # 2D "auto" is Cholesky
            what = f"{d}D, {solver}" + (", implicit springs" if springs == "implicit" else "")
            print(("ok   " if ok else "FAIL ") + f"{what}: 1, 2 and 3 threads give bit-identical streams and final state")
            (passed if ok else failures).append(what)
    print(f"determinism: {len(passed)} passed, {len(failures)} failed")
    assert not failures, failures
