#!/usr/bin/python3
"""A sweep's Z_L, Z_NL and chi as LF_DEM's output files would count them. LF_DEM ends every stretch of time
between outputs with a step of length zero (System::timeEvolution, "last time step, compute the stress"),
which applies the friction law once more to tangential springs already scaled to the Coulomb cap, so
whether such a contact is written as sliding (3) or non-sliding (2) to its int_ file is decided by
round-off; the trajectory is not changed (docs/physics-choices.md, "Sliding contacts in LF_DEM's output").
This replays that second application on the contact snapshots of each run (traj.h5: the stored capped
spring forces, |f_t|^2 > cap^2 keeps a contact sliding), measures per run the share r of sliding contacts
that keep their label, and writes SWEEP_DIR/lfdem_labels/summary.csv with
  Z_L' = Z_L + (1 - r) Z_sliding, Z_NL' = Z_NL - (1 - r) Z_sliding, chi' = alpha Z_NL' + beta Z_L',
Z_sliding = sliding_fraction (Z_L + Z_NL), over the particles of the summary's own Z average, and
sliding_fraction' = r sliding_fraction. Runs without a snapshot holding sliding contacts take the sweep's
pooled r. Then `thicket fit` and tools/study_report.py on that directory give the numbers under LF_DEM's
counting.
    /usr/bin/python3 tools/lfdem_labels.py SWEEP_DIR [--min-strain 0.5]"""
import argparse
import csv
import json
import os
import sys
import tomllib

import h5py
import numpy as np


def cap_rule(run_dir):
    with open(os.path.join(run_dir, "scene.resolved.toml"), "rb") as f:
        contact = tomllib.load(f).get("contact", {})
    mu = float(contact.get("mu", 0.0))
    minus_f0 = contact.get("friction_cap", "mu_fn") != "mu_fn"
    return mu, minus_f0


def replay(run_dir, min_strain):
    """(sliding contacts, those still sliding after a second application of the law) over the snapshots."""
    mu, minus_f0 = cap_rule(run_dir)
    sliding = kept = 0
    with h5py.File(os.path.join(run_dir, "traj.h5"), "r") as h:
        if "contacts" not in h:
            return 0, 0
        for name in sorted(h["contacts"].keys()):
            c = h["contacts"][name]
            if float(c.attrs.get("strain", 0.0)) < min_strain:
                continue
            state = c["state"][:]
            m = state == 3
            if not m.any():
                continue
            fn = c["normal_force"][:][m]
            ft = c["tangential_force"][:][m]
            cap = mu * (fn - 1.0 if minus_f0 else fn)
            sliding += int(m.sum())
            kept += int(((ft * ft).sum(axis=1) > cap * cap).sum())
    return sliding, kept


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir")
    ap.add_argument("--min-strain", type=float, default=0.5,
                    help="leave out snapshots before this strain (default 0.5)")
    a = ap.parse_args()
    path = os.path.join(a.sweep_dir, "summary.csv")
    if not os.path.exists(path):
        sys.exit(f"error: {path}: no summary.csv")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows, columns = list(reader), reader.fieldnames
    need = {"Z_L", "Z_NL", "chi", "sliding_fraction", "alpha", "beta", "run_dir"}
    if not need <= set(columns):
        sys.exit(f"error: {path}: missing column(s) {', '.join(sorted(need - set(columns)))}")
    shares, total = {}, [0, 0]
    for r in rows:
        run_dir = os.path.join(a.sweep_dir, r["run_dir"])
        if not os.path.exists(os.path.join(run_dir, "traj.h5")):
            continue
        s, k = replay(run_dir, a.min_strain)
        total[0] += s
        total[1] += k
        if s:
            shares[r["run_dir"]] = (s, k)
    if not total[0]:
        sys.exit(f"error: {a.sweep_dir}: no contact snapshot with a sliding contact (output.snapshot_interval = 0?)")
    pooled = total[1] / total[0]
    out_rows = []
    for r in rows:
        s, k = shares.get(r["run_dir"], (0, 0))
        keep = k / s if s else pooled
        row = dict(r)
        try:
            zl, znl, sf = float(r["Z_L"]), float(r["Z_NL"]), float(r["sliding_fraction"])
            alpha, beta = float(r["alpha"]), float(r["beta"])
        except ValueError:
            out_rows.append(row)
            continue
        moved = (1 - keep) * sf * (zl + znl)
        row["Z_L"], row["Z_NL"] = zl + moved, znl - moved
        row["chi"] = alpha * (znl - moved) + beta * (zl + moved)
        row["sliding_fraction"] = keep * sf
        row["sliding_kept"] = keep
        out_rows.append(row)
    out = os.path.join(a.sweep_dir, "lfdem_labels")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns + ["sliding_kept"], extrasaction="ignore")
        w.writeheader()
        w.writerows(out_rows)
    shifts = [float(o["chi"]) - float(r["chi"]) for o, r in zip(out_rows, rows)
              if o.get("sliding_kept") is not None and r["chi"] not in ("", "nan")]
    result = {"sliding_contacts": total[0], "kept_sliding": total[1], "kept_share_pooled": pooled,
              "runs_measured": len(shares), "runs": len(rows),
              "chi_shift_mean": float(np.mean(shifts)) if shifts else None,
              "chi_shift_max": float(np.max(shifts)) if shifts else None}
    with open(os.path.join(out, "lfdem_labels.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(f"{total[0]} sliding contacts in the snapshots of {len(shares)} runs; {total[1]} keep the label "
          f"under a second application of the law (share {pooled:.3f})")
    if shifts:
        print(f"chi under LF_DEM's counting: +{np.mean(shifts):.4f} on average, at most +{np.max(shifts):.4f}")
    print(f"wrote {out}/summary.csv; next: thicket fit {out}/summary.csv; tools/study_report.py {out}")


if __name__ == "__main__":
    main()
