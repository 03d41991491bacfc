#!/usr/bin/python3
"""The cost at the paper's sizes: S2 (2D, N = 2000) and S3 (3D, N = 3000) in steady state at the defaults, from
the start-up packings of bench/packings/ (sheared 0.5 strain at the defaults). For each scene, variant (extra
--set options) and thread count, two runs one after the other, to the scene's strain and to three times it:
CPU seconds (user + system of the run) and wall seconds per unit strain and steps per strain from the
difference of the two (the start-up drops out), CPU seconds per step, conjugate-gradient iterations a solve,
what set the steps (summary.json's step_limits, the longer run) and the split by region (its timing.txt).
With --project, each paper-size study's CPU hours at one thread: the steps of every point of the project's
2D study (N = 500, 112 points) and 3D study (N = 300, 66 points), examples/study-*/results/summary.csv, times
the CPU seconds per step measured here (steps per strain hardly depend on N: docs/performance.md).
    /usr/bin/python3 bench/paper_size_cost.py [--thicket build/engine/thicket] [--out DIR]
        [--scenes s2,s3] [--strain s2=0.01,s3=0.002] [--threads 1,2] [--variant NAME:KEY=VALUE[;KEY=VALUE]]...
        [--project]
Writes OUT/paper_size_cost.csv and prints markdown tables for docs/performance.md."""
import argparse
import csv
import json
import os
import re
import resource
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENES = {"s2": "scenes/s2_steady.toml", "s3": "scenes/s3_steady.toml"}
STUDIES = {"s2": ("examples/study-2d/results/summary.csv", "2D N = 2 000, the 112 points"),
           "s3": ("examples/study-3d/results/summary.csv", "3D N = 3 000, the 66 points")}


def run(binary, scene, out, threads, strain, sets):
    """One run; returns (wall s, CPU s, summary, region shares)."""
    args = [binary, "run", scene, "--out", out, "--overwrite", "--threads", str(threads),
            "--set", f"run.strain_end={strain}"]
    for s in sets:
        args += ["--set", s]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    r = subprocess.run(args, capture_output=True, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {r.returncode}: {r.stderr[-400:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    regions = {}
    with open(os.path.join(out, "timing.txt")) as f:
        for line in f:
            m = re.match(r"^(\S.*?)\s+([0-9.]+)\s+([0-9.]+)%$", line.strip())
            if m:
                regions[m.group(1)] = float(m.group(3))
    return wall, cpu, summary, regions


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--thicket", default=os.path.join(ROOT, "build", "engine", "thicket"))
    ap.add_argument("--out", default="paper_size_cost")
    ap.add_argument("--scenes", default="s2,s3")
    ap.add_argument("--strain", default="s2=0.01,s3=0.002", help="the shorter run's strain per scene (the longer: 3x)")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--variant", action="append", default=[],
                    help="NAME:KEY=VALUE[;KEY=VALUE]: options beside the defaults (the defaults always run first)")
    ap.add_argument("--project", action="store_true", help="the studies' CPU hours at one thread (default variant)")
    a = ap.parse_args()
    if not os.access(a.thicket, os.X_OK):
        sys.exit(f"{a.thicket}: not an executable thicket")
    strains = dict(kv.split("=") for kv in a.strain.split(","))
    variants = [("defaults", [])]
    for v in a.variant:
        name, _, sets = v.partition(":")
        if not sets:
            sys.exit(f"--variant {v}: give NAME:KEY=VALUE")
        variants.append((name, sets.split(";")))
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for scene in a.scenes.split(","):
        if scene not in SCENES:
            sys.exit(f"--scenes: unknown scene {scene} (known: {', '.join(SCENES)})")
        path = os.path.join(HERE, SCENES[scene])
        strain = float(strains[scene])
        for name, sets in variants:
            for threads in (int(t) for t in a.threads.split(",")):
                runs = [run(a.thicket, path, os.path.join(a.out, f"{scene}_{name}_t{threads}_x{f}"), threads, f * strain,
                            sets) for f in (1, 3)]
                (w1, c1, s1, _), (w3, c3, s3, regions) = runs
                ds, dn = s3["strain"] - s1["strain"], s3["steps"] - s1["steps"]
                limits = s3.get("step_limits", {})
                total = max(1, sum(limits.values()))
                row = {"scene": scene, "variant": name, "threads": threads, "strain": strain,
                       "cpu_s_per_strain": (c3 - c1) / ds, "wall_s_per_strain": (w3 - w1) / ds,
                       "steps_per_strain": dn / ds, "cpu_s_per_step": (c3 - c1) / dn,
                       "pcg_iterations_mean": s3.get("pcg_iterations_mean", 0),
                       "step_limits": ";".join(f"{k}={100 * v / total:.0f}%" for k, v in limits.items() if v),
                       "regions": ";".join(f"{k}={v:.0f}%" for k, v in regions.items() if v >= 1)}
                rows.append(row)
                print(f"{scene} {name} {threads}t: {row['cpu_s_per_strain']:.0f} CPU s/strain, "
                      f"{row['wall_s_per_strain']:.0f} wall s/strain, {row['steps_per_strain']:.0f} steps/strain, "
                      f"{row['cpu_s_per_step']:.4f} CPU s/step, {row['pcg_iterations_mean']:.1f} iterations; "
                      f"{row['step_limits']}; {row['regions']}", flush=True)
    with open(os.path.join(a.out, "paper_size_cost.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"\n{time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores:\n")
    print("| scene | variant | threads | CPU s/strain | wall s/strain | steps/strain | CPU s/step | CG iterations | what set the steps | split |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['scene']} | {r['variant']} | {r['threads']} | {r['cpu_s_per_strain']:.0f} | {r['wall_s_per_strain']:.0f} | "
              f"{r['steps_per_strain']:.0f} | {r['cpu_s_per_step']:.4f} | {r['pcg_iterations_mean']:.1f} | "
              f"{r['step_limits'].replace(';', ', ')} | {r['regions'].replace(';', ', ')} |")
    if a.project:
        print("\n| study | points | steps (their N) | CPU s/step at the paper's N, 1 thread | CPU hours |")
        print("|---|---|---|---|---|")
        for scene, (summary, what) in STUDIES.items():
            one = [r for r in rows if r["scene"] == scene and r["variant"] == "defaults" and r["threads"] == 1]
            if not one:
                continue
            with open(os.path.join(ROOT, summary)) as f:
                points = list(csv.DictReader(f))
            steps = sum(int(float(p["steps"])) for p in points)
            hours = steps * one[0]["cpu_s_per_step"] / 3600
            print(f"| {what} | {len(points)} | {steps} | {one[0]['cpu_s_per_step']:.4f} | {hours:.0f} |")


if __name__ == "__main__":
    main()
