#!/usr/bin/python3
"""How close a stress-controlled flow came to thicket's stopped-flow rule (docs/physics.md §7): the least
strain it advanced over a trailing window, as a fraction of what its mean rate before the window gives
(the rule says `jammed` at 0.01). Reads a thicket run (rheo.h5) or an LF_DEM output (data_ file), at the
resolution of their records, so a stall after the last record is not seen.

    /usr/bin/python3 tools/flow_margin.py RUN [RUN...] [--kn KN]

KN is the contact stiffness in use (the shortest window is 10^4 contact times 1/KN; thicket runs: read from
rheo.h5's kn stream; LF_DEM: give it, e.g. 5305 for kn = 53.05 per unit stress at sigma/sigma0 = 100)."""
import argparse
import glob
import os
import sys

import numpy as np

FRACTION = 0.01          # the rule's threshold (engine/analysis/flow_watch.h)
WINDOW_STRAIN = 1.0      # the window is at most the time the mean flow takes for this strain
WINDOW_CONTACT_TIMES = 1e4


def least_advance(time, strain, kn):
    """min over records of (strain advanced over the window) / (what the mean rate before it gives), with
    the record's time, strain and window; None when the series is too short."""
    time, strain = np.asarray(time, float), np.asarray(strain, float)
    t0, g0 = time[0], strain[0]
    min_window = WINDOW_CONTACT_TIMES / kn
    best = None
    for k in range(1, len(time)):
        elapsed = time[k] - t0
        if elapsed < 2 * min_window:
            continue
        mean = (strain[k] - g0) / elapsed
        window = elapsed / 2
        if mean > 0:
            window = min(window, WINDOW_STRAIN / mean)
        window = max(window, min_window)
        before = np.interp(time[k] - window, time, strain) - g0
        before_time = elapsed - window
        if before <= 0 or before_time <= 0:
            continue
        ratio = (strain[k] - g0 - before) / (before / before_time * window)
        if best is None or ratio < best[0]:
            best = (ratio, time[k], strain[k], window)
    return best


def read(path, kn):
    if os.path.isdir(path) and os.path.exists(os.path.join(path, "rheo.h5")):
        import h5py
        with h5py.File(os.path.join(path, "rheo.h5"), "r", libver="latest", swmr=True) as f:
            o = f["observables"]
            return o["strain/time"][()], o["strain/value"][()], kn or float(o["kn/value"][-1])
    files = [path] if os.path.isfile(path) else sorted(glob.glob(os.path.join(path, "data_*.dat")))
    if not files:
        sys.exit(f"error: {path}: neither a thicket run (rheo.h5) nor an LF_DEM output (data_*.dat)")
    if not kn:
        sys.exit(f"error: {path}: an LF_DEM output: give its stiffness with --kn")
    d = np.loadtxt(files[0], comments="#", usecols=(0, 1))
    return d[:, 0], d[:, 1], kn


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--kn", type=float, default=0.0)
    a = p.parse_args()
    for run in a.runs:
        t, g, kn = read(run, a.kn)
        best = least_advance(t, g, kn)
        if best is None:
            print(f"{run}: too short to judge")
            continue
        ratio, at_t, at_g, w = best
        print(f"{run}: least advance {ratio:.3f} of the expected (jammed at {FRACTION}) over {w:.3g} time units "
              f"ending at time {at_t:.4g}, strain {at_g:.4g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
