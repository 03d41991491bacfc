#!/usr/bin/python3
"""Same bits before and after a refactor: run a fixed set of short scenes with one binary, then compare
every dataset of their rheo.h5, traj.h5 and rigidity.h5 with another binary's (docs/testing.md).

  tools/bitcheck.py run BINARY DIR        # the scenes below into DIR/<name>
  tools/bitcheck.py compare DIR_A DIR_B   # exit 1 when any dataset differs in any bit
"""
import os
import subprocess
import sys

import h5py
import numpy as np

BASE = ["output.progress_seconds=0", "system.n=500", "run.transient=0", "output.snapshot_interval=0.05",
        "analysis.rigidity_interval=0.05"]
SCENES = {
    "default_2d": ["run.strain_end=0.2"],
    "explicit_pc": ["run.strain_end=0.1", "contact.springs=explicit", "run.integrator=predictor-corrector",
                    "flow.stress=50"],
    "lfdem_preset": ["run.strain_end=0.1", "model.preset=lfdem", "contact.relaxation_time=-1", "flow.stress=100",
                     "analysis.labels=lfdem_output"],
    "coulomb_rate": ["run.strain_end=0.1", "contact.friction_law=coulomb", "contact.mu=0.3", "flow.control=rate"],
    "frictionless_normal": ["run.strain_end=0.1", "contact.mu=0", "lubrication.model=normal", "system.phi=0.8"],
    "adaptive_kn": ["run.strain_end=0.1", "contact.kn_scaling=adaptive", "contact.kn=2000", "flow.stress=3"],
    "cg_3d": ["run.strain_end=0.02", "system.dimension=3", "system.n=300", "system.phi=0.55",
              "analysis.rigidity_interval=0", "output.snapshot_interval=0.01"],
}
FILES = ("rheo.h5", "traj.h5", "rigidity.h5")


def run(binary, out):
    os.makedirs(out, exist_ok=True)
    for name, sets in SCENES.items():
        scene = os.path.join(out, "empty.toml")
        with open(scene, "w") as f:
            f.write("[run]\n")
        args = [binary, "run", scene, "--out", os.path.join(out, name), "--threads", "1"]
        for s in BASE + sets:
            args += ["--set", s]
        r = subprocess.run(args, capture_output=True, text=True)
        print(f"{name}: rc {r.returncode}", flush=True)
        if r.returncode not in (0, 2):
            sys.stderr.write(r.stderr)


def datasets(path):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and "wall" not in name:
                out[name] = obj[()]
        f.visititems(visit)
    return out


def compare(a, b):
    differ = same = 0
    for name in SCENES:
        for fname in FILES:
            pa, pb = os.path.join(a, name, fname), os.path.join(b, name, fname)
            if not os.path.exists(pa) and not os.path.exists(pb):
                continue
            if not (os.path.exists(pa) and os.path.exists(pb)):
                print(f"{name}/{fname}: in one run only")
                differ += 1
                continue
            da, db = datasets(pa), datasets(pb)
            for key in sorted(set(da) | set(db)):
                x, y = da.get(key), db.get(key)
                ok = x is not None and y is not None and np.asarray(x).shape == np.asarray(y).shape and \
                    np.array_equal(np.asarray(x), np.asarray(y), equal_nan=np.asarray(x).dtype.kind == "f")
                if ok:
                    same += 1
                else:
                    differ += 1
                    print(f"{name}/{fname}:{key} differs")
    print(f"{same} datasets identical, {differ} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "run":
        run(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(compare(sys.argv[2], sys.argv[3]))
    else:
        sys.exit(__doc__)
