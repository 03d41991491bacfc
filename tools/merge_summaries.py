#!/usr/bin/python3
"""Merge the summary.csv of several sweep directories into OUT/summary.csv (for thicket fit, the report and
the figures): the union of their columns, run_dir rewritten relative to OUT.
    /usr/bin/python3 tools/merge_summaries.py OUT SWEEP_DIR..."""
import csv
import os
import sys


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 1
    out, dirs = sys.argv[1], sys.argv[2:]
    rows, columns = [], []
    for d in dirs:
        path = os.path.join(d, "summary.csv")
        if not os.path.exists(path):
            print(f"error: {path}: no summary.csv (run the sweep, or thicket sweep --collect {d})", file=sys.stderr)
            return 1
        with open(path) as f:
            reader = csv.DictReader(f)
            for c in reader.fieldnames:
                if c not in columns:
                    columns.append(c)
            for r in reader:
                if r.get("run_dir"):
                    r["run_dir"] = os.path.relpath(os.path.join(d, r["run_dir"]), out)
                rows.append(r)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, restval="")
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {os.path.join(out, 'summary.csv')}: {len(rows)} points from {len(dirs)} sweeps")
    return 0


if __name__ == "__main__":
    sys.exit(main())
