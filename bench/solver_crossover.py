#!/usr/bin/python3
"""Which 2D linear solver wins at which N on sheared packings: for each N, a generated packing
(phi = 0.78, seed 4) is sheared at the defaults (mu = 1, sigma/sigma0 = 10) for --shear strain, its last
state taken as the start (tools/packing_from_run.py; kept in OUT for later calls), and from it Cholesky and
block-Jacobi conjugate gradients (the defaults otherwise) each run two lengths, about --steps and twice that (from the shearing run's steps per strain), in
--rounds interleaved rounds: seconds per step are the difference of the two wall times over the difference
of the steps (start-up and the first symbolic analysis drop out). Run it on a quiet machine. Prints a
markdown table (the median over rounds) and writes OUT/solver_crossover.csv.
    /usr/bin/python3 bench/solver_crossover.py [--thicket build/engine/thicket] [--out DIR] [--n 2000,8000,32000]
        [--shear 0.3] [--steps 40] [--rounds 2] [--threads 2] [--cg-tolerances 1e-6,1e-8] [--prepare]"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys

from scene_text import timed_run

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def scene(path, packing, strain, extra=""):
    with open(path, "w") as f:
        f.write(f'[system]\nconfiguration = "{os.path.abspath(packing)}"\noverlap_tolerance = 0.2\n[flow]\nstress = 10.0\n'
                f'[contact]\nmu = 1.0\n[run]\nstrain_end = {strain}\ntransient = 0.0\n{extra}[output]\n'
                f'progress_seconds = 0\nsnapshot_interval = 0\n[analysis]\nrigidity_interval = 0\n')


def run(thicket, toml, out, threads):
    wall = timed_run(thicket, toml, out, threads)
    return json.load(open(os.path.join(out, "summary.json"))), wall


def sheared_packing(thicket, out, n, shear, threads):
    """The packing after --shear strain, and that run's steps per unit strain."""
    path = os.path.join(out, f"sheared_n{n}.dat")
    if os.path.exists(path):
        s = json.load(open(os.path.join(out, f"shear_n{n}", "summary.json")))
        return path, s["steps"] / s["strain"]
    fresh = os.path.join(out, f"fresh_n{n}.dat")
    subprocess.run([thicket, "init", "-d", "2", "-n", str(n), "--phi", "0.78", "--seed", "4", "--format", "thicket",
                    "-o", fresh], check=True, capture_output=True)
    toml = os.path.join(out, f"shear_n{n}.toml")
    scene(toml, fresh, shear)
    s, wall = run(thicket, toml, os.path.join(out, f"shear_n{n}"), threads)
    print(f"N = {n}: sheared {s['strain']:.3f} strain in {wall:.0f} s ({s['status']}, eta_r {s.get('eta_r')})", flush=True)
    subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "packing_from_run.py"), os.path.join(out, f"shear_n{n}"),
                    path], check=True)
    return path, s["steps"] / s["strain"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--thicket", default=os.path.join(ROOT, "build", "engine", "thicket"))
    ap.add_argument("--out", default="solver_crossover")
    ap.add_argument("--n", default="2000,8000,32000")
    ap.add_argument("--shear", type=float, default=0.3)
    ap.add_argument("--steps", type=int, default=40)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--cg-tolerances", default="",
                    help="conjugate-gradient tolerances to time, comma-separated (default: the engine's default only)")
    ap.add_argument("--prepare", action="store_true", help="only shear the packings (the part that needs no quiet machine)")
    a = ap.parse_args()
    tolerances = [t.strip() for t in a.cg_tolerances.split(",") if t.strip()] or [""]
    for t in tolerances:
        if t:
            try:
                float(t)
            except ValueError:
                sys.exit(f"--cg-tolerances: {t!r} is not a number")
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for n in (int(x) for x in a.n.split(",")):
        packing, steps_per_strain = sheared_packing(a.thicket, a.out, n, a.shear, a.threads)
        if a.prepare:
            continue
        variants = [("cholesky", "cholesky", "")] + [
            ("cg" if not tol else f"cg_{tol}", "cg", f"cg_tolerance = {tol}\n" if tol else "") for tol in tolerances]
        per = {name: [] for name, _, _ in variants}
        info = {}
        for _ in range(a.rounds):
            for name, linear, extra in variants:
                walls, steps = [], []
                for factor in (1, 2):
                    toml = os.path.join(a.out, f"n{n}_{name}_x{factor}.toml")
                    strain = a.steps * factor / steps_per_strain  # runs from the sheared state take 1-2x --steps
                    scene(toml, packing, strain, f'[solver]\nlinear = "{linear}"\n{extra}')
                    s, wall = run(a.thicket, toml, os.path.join(a.out, f"n{n}_{name}_x{factor}"), a.threads)
                    walls.append(wall)
                    steps.append(s["steps"])
                    info[name] = s
                if steps[1] > steps[0]:
                    per[name].append((walls[1] - walls[0]) / (steps[1] - steps[0]))
        row = {"n": n, "threads": a.threads, "factor_nonzeros": info["cholesky"]["factor_nonzeros"],
               "eta_r_cholesky": info["cholesky"].get("eta_r")}
        for name, linear, _ in variants:
            row[f"{name}_seconds_per_step"] = statistics.median(per[name]) if per[name] else float("nan")
            row[f"{name}_rounds"] = " ".join(f"{x:.4f}" for x in per[name])
            if linear == "cg":
                row[f"{name}_iterations"] = info[name]["pcg_iterations_mean"]
                row[f"eta_r_{name}"] = info[name].get("eta_r")
        rows.append(row)
        print(f"N = {n}: " + ", ".join(f"{name} {row[f'{name}_seconds_per_step']:.4f} s/step ({row[f'{name}_rounds']})"
                                       for name, _, _ in variants), flush=True)
    if a.prepare:
        return 0
    with open(os.path.join(a.out, "solver_crossover.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    cgs = [name for name, linear, _ in variants if linear == "cg"]
    print("\n| N | threads | Cholesky s/step | " + " | ".join(f"{c} s/step | {c}/Cholesky | {c} iterations" for c in cgs)
          + " | nnz(L) |\n|" + "---|" * (4 + 3 * len(cgs)))
    for r in rows:
        chol = r["cholesky_seconds_per_step"]
        print(f"| {r['n']} | {r['threads']} | {chol:.4f} | " + " | ".join(
            f"{r[f'{c}_seconds_per_step']:.4f} | {r[f'{c}_seconds_per_step'] / chol:.2f} | {r[f'{c}_iterations']:.0f}"
            for c in cgs) + f" | {r['factor_nonzeros']:.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
