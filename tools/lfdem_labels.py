#!/usr/bin/python3
"""A sweep counted with LF_DEM's output labels (analysis.labels = "lfdem_output", docs/analysis.md §1).

For every run of SWEEP_DIR/summary.csv that kept contact snapshots (traj.h5), `thicket analyze RUN --set
analysis.labels="lfdem_output"` relabels each sliding contact as LF_DEM's output files would and counts the
snapshots again: the census, χ and, in 2D, the pebble game (into SWEEP_DIR/lfdem_labels/RUN_DIR/). This
writes SWEEP_DIR/lfdem_labels/summary.csv: the sweep's rows with Z_L, Z_NL, χ, the activation, the sliding
fraction and the median S_max/N (with their error bars) from those analyses, η_r and the rest as the run
gave them (the trajectory is the same under either labels), and run_dir naming the analysis, so that
`thicket fit`, tools/study_report.py and tools/rigidity_onset.py read it as a sweep. Runs without snapshots
keep their law-label values and are listed.
    /usr/bin/python3 tools/lfdem_labels.py SWEEP_DIR [--thicket build/engine/thicket] [-j 2]"""
import argparse
import concurrent.futures
import csv
import json
import os
import sys
from thicket_tools import call, summary

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FROM_ANALYSIS = ("Z_L", "Z_NL", "chi", "activation", "sliding_fraction")


def analyze(thicket, run_dir, out_dir):
    r = call(thicket, "analyze", run_dir, "--out", out_dir, "--set", 'analysis.labels="lfdem_output"')
    if r.returncode != 0:
        return None, r.stderr.strip()
    return summary(out_dir), ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweep_dir")
    ap.add_argument("--thicket", default=os.path.join(ROOT, "build", "engine", "thicket"))
    ap.add_argument("-j", "--jobs", type=int, default=2)
    a = ap.parse_args()
    path = os.path.join(a.sweep_dir, "summary.csv")
    if not os.path.exists(path):
        sys.exit(f"error: {path}: no summary.csv")
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        rows, columns = list(reader), reader.fieldnames
    if "run_dir" not in columns:
        sys.exit(f"error: {path}: no run_dir column")
    out = os.path.join(a.sweep_dir, "lfdem_labels")
    jobs = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for r in rows:
            run = os.path.join(a.sweep_dir, r["run_dir"])
            if os.path.exists(os.path.join(run, "traj.h5")):
                jobs[r["run_dir"]] = pool.submit(analyze, a.thicket, run, os.path.join(out, r["run_dir"]))
    out_rows, missing, failed, shifts = [], [], [], []
    for r in rows:
        row = dict(r)
        job = jobs.get(r["run_dir"])
        summary, why = job.result() if job else (None, "no traj.h5")
        if summary is None:
            (missing if not job else failed).append(f"{r['run_dir']}: {why}")
        else:
            for name in FROM_ANALYSIS:
                for key in (name, name + "_err"):
                    if key in columns:
                        v = summary.get(key)
                        row[key] = "nan" if v is None else v
            if "s_max_fraction_median" in columns and summary.get("s_max_fraction_median") is not None:
                row["s_max_fraction_median"] = summary["s_max_fraction_median"]
            # relative to SWEEP_DIR/lfdem_labels, where the analysis lies: the new sweep directory
            row["run_dir"] = r["run_dir"]
            try:
                shifts.append(float(row["chi"]) - float(r["chi"]))
            except (ValueError, TypeError):
                pass
        out_rows.append(row)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(out_rows)
    finite = [s for s in shifts if s == s]
    result = {"runs": len(rows), "analysed": len(rows) - len(missing) - len(failed), "without_snapshots": missing,
              "failed": failed, "chi_shift_mean": sum(finite) / len(finite) if finite else None,
              "chi_shift_max": max(finite) if finite else None}
    with open(os.path.join(out, "lfdem_labels.json"), "w") as f:
        json.dump(result, f, indent=1)
    print(f"{result['analysed']} of {len(rows)} runs counted with LF_DEM's output labels")
    for m in missing + failed:
        print(f"  kept the law's labels: {m}")
    if finite:
        print(f"chi under LF_DEM's labels: {result['chi_shift_mean']:+.4f} on average, at most {result['chi_shift_max']:+.4f}")
    print(f"wrote {out}/summary.csv; next: thicket fit {out}/summary.csv; tools/study_report.py {out}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
