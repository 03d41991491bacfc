#!/usr/bin/python3
"""thicket's pebble game against the paper group's own code on a run's contact snapshots.

The reference is github:mikevandernaald/rigidCluster_LFDEM (van der Naald et al.; Python, reads LF_DEM int_
files; see docs/testing.md for the version checked), fetched beside the project and never copied into it: pass its checkout or
its bare git directory. For every traj.h5 snapshot in the strain range, `thicket rigidity --contacts` gives
the frictional contacts (i, j, state) under the chosen labels (law or lfdem_output, analysis.labels) and
thicket's S_max, cluster count, redundant bonds and free pebbles; the reference plays its (3,3) game on the
same contacts (as its pebbleGame_LFDEMSnapshot does after reading an int_ file) and the two are compared.
Exit status 1 if any snapshot differs (docs/testing.md).
    /usr/bin/python3 tools/pebble_reference.py RUN_DIR --reference PATH [--labels lfdem_output]
        [--strain-min 1 --strain-max 3] [--every 1]"""
import argparse
import contextlib
import io
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from thicket_tools import require

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def reference_modules(path, scratch):
    """Configuration_LFDEM and Pebbles from a checkout, or from the HEAD of a bare git directory."""
    if not os.path.exists(os.path.join(path, "Pebbles.py")):
        archive = subprocess.run(["git", "--git-dir", path, "archive", "HEAD"], capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", scratch], input=archive, check=True)
        path = scratch
    if not hasattr(np, "int"):  # removed from numpy 1.24; the reference still spells np.int
        np.int = int
    sys.path.insert(0, path)
    import Configuration_LFDEM  # noqa: E402
    import Pebbles  # noqa: E402
    return Configuration_LFDEM, Pebbles


def reference_game(cf, pb, particles, contacts, label):
    """S_max, cluster count, redundant bonds, free pebbles of the reference's (3,3) game on (i, j, state) rows."""
    if len(contacts) == 0:
        return 0, 0, 0, 3 * particles
    conf = cf.Configuration(particles, 1.0, 0, np.zeros(particles))
    with contextlib.redirect_stdout(io.StringIO()):  # the reference prints its progress
        conf.readSimdata(np.asarray(contacts, dtype=float), label)
        game = pb.Pebbles(conf, 3, 3, "nothing", False)
        game.play_game()
        game.rigid_cluster()
    sizes = []
    cluster = np.asarray(game.cluster)
    for c in np.unique(cluster[cluster != -1]):
        members = np.concatenate([np.asarray(game.Ifull)[cluster == c], np.asarray(game.Jfull)[cluster == c]])
        sizes.append(len(np.unique(members.astype(int))))
    return (max(sizes) if sizes else 0), len(sizes), int(game.fail), int(game.freepeb)


def snapshot_strains(traj):
    import h5py
    with h5py.File(traj, "r") as h:
        return [float(h["contacts"][k].attrs.get("strain", 0.0)) for k in sorted(h["contacts"].keys())]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir", help="a 2D thicket run with traj.h5 contact snapshots")
    ap.add_argument("--reference", required=True, help="rigidCluster_LFDEM: a checkout or a bare git directory")
    ap.add_argument("--labels", default="law", choices=["law", "lfdem_output"])
    ap.add_argument("--strain-min", type=float, default=-np.inf)
    ap.add_argument("--strain-max", type=float, default=np.inf)
    ap.add_argument("--every", type=int, default=1, help="every k-th snapshot in the range")
    ap.add_argument("--thicket", default=os.path.join(ROOT, "build", "engine", "thicket"))
    a = ap.parse_args()
    traj = os.path.join(a.run_dir, "traj.h5")
    if not os.path.exists(traj):
        sys.exit(f"error: {traj}: no such file (run with output.snapshot_interval > 0)")
    with tempfile.TemporaryDirectory() as scratch:
        cf, pb = reference_modules(os.path.abspath(a.reference), scratch)
        chosen = [k for k, s in enumerate(snapshot_strains(traj)) if a.strain_min <= s <= a.strain_max][:: a.every]
        if not chosen:
            sys.exit(f"error: {traj}: no snapshot between strain {a.strain_min} and {a.strain_max}")
        differ = 0
        print(f"{'snapshot':>8} {'strain':>8}  thicket S_max clusters redundant free | reference")
        for k in chosen:
            r = require(a.thicket, "rigidity", traj, "--snapshot", k, "--labels", a.labels, "--contacts",
                        what=f"thicket rigidity on snapshot {k}")
            t = json.loads(r.stdout)
            flat = t.get("contact_list", [])
            rows = [flat[x:x + 3] for x in range(0, len(flat), 3)]
            mine = (t["s_max"], len(t["clusters"]), t["redundant_bonds"], t["free_pebbles"])
            theirs = reference_game(cf, pb, t["particles"], rows, k)
            same = tuple(mine) == tuple(theirs)
            differ += not same
            print(f"{k:>8} {t['strain']:>8.3f}  {mine[0]:>12} {mine[1]:>8} {mine[2]:>9} {mine[3]:>4} | "
                  f"{theirs[0]} {theirs[1]} {theirs[2]} {theirs[3]}{'' if same else '   DIFFERS'}")
    print(f"{len(chosen)} snapshots ({a.labels} labels): {len(chosen) - differ} identical, {differ} differ")
    sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()
