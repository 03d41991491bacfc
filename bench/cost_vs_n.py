#!/usr/bin/python3
"""How the cost grows with N: short runs from generated packings (2D phi = 0.78, 3D phi = 0.56; mu = 1,
sigma/sigma0 = 10, the defaults otherwise) at each N, with each linear solver that applies (2D: Cholesky and
block-Jacobi conjugate gradients; 3D: conjugate gradients), at 1 and 2 threads. Per run: seconds per step
(after the first, whose symbolic analysis and start-up are excluded by timing two run lengths), steps per
unit strain of the short run, peak memory, nnz(L) or the mean iterations per solve. Fits the exponent of
seconds per unit strain against N per (dimension, solver, threads). Writes OUT/cost_vs_n.csv and prints
markdown tables and OUT/cost_vs_n.png (log-log, seconds per step against N, with the fitted exponents).
    /usr/bin/python3 bench/cost_vs_n.py [--thicket build/engine/thicket] [--out DIR]
        [--n2d 500,2000,8000,32000] [--n3d 500,3000,10000] [--steps 30] [--threads 1,2]
    /usr/bin/python3 bench/cost_vs_n.py --plot DIR/cost_vs_n.csv [--out DIR]   (the chart again)
With --lfdem BINARY the peer runs too, on the same generated packings at the sizes of --lfdem-n2d and --lfdem-n3d,
on one thread, with its own numerics and the physics of --params (../shared/peer/clm_stress.txt: LF_DEM's
stiffness, 53.05 per unit stress): seconds per step from two run lengths (its t_ file counts the steps),
steps per unit strain, peak memory; those rows have linear = "lfdem"."""
import argparse
import csv
import json
import math
import os
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
AUTO_CG_FROM_2D = 7000  # solver.linear = "auto" in 2D: kConjugateGradientsFrom2D, engine/config/defaults.h


def auto_rows(rows):
    """The 2D rows that the default solver choice would have run: Cholesky below AUTO_CG_FROM_2D, CG from it."""
    return [r for r in rows if str(r["d"]) == "2" and r["linear"] in ("cholesky", "cg")
            and (r["linear"] == "cg") == (int(r["n"]) >= AUTO_CG_FROM_2D)]


def generated_packing(thicket, out, d, n):
    """OUT/packing_dD_nN.dat, generated once (2D phi = 0.78, 3D phi = 0.56, seed 4)."""
    packing = os.path.join(out, f"packing_d{d}_n{n}.dat")
    if not os.path.exists(packing):
        subprocess.run([thicket, "init", "-d", str(d), "-n", str(n), "--phi", str(0.78 if d == 2 else 0.56), "--seed", "4",
                        "--format", "thicket", "-o", packing], check=True, capture_output=True)
    return packing


def run(thicket, out, d, n, linear, threads, steps_wanted):
    """One run of about steps_wanted steps: the summary, and the wall seconds of the loop alone."""
    packing = generated_packing(thicket, out, d, n)
    # a strain that gives about steps_wanted steps: strain per step is at most disp_max, and fresh packings
    # take steps of about a third of that
    strain = steps_wanted * 3e-4
    res = []
    for factor in (1, 2):  # two lengths: the difference is the cost of the steps alone
        d_out = os.path.join(out, f"d{d}_n{n}_{linear}_t{threads}_x{factor}")
        scene = d_out + ".toml"
        with open(scene, "w") as f:
            f.write(f'[system]\nconfiguration = "{os.path.abspath(packing)}"\n[flow]\nstress = 10.0\n[contact]\nmu = 1.0\n'
                    f'[run]\nstrain_end = {strain * factor}\ntransient = 0.0\n[solver]\nlinear = "{linear}"\n'
                    f'[output]\nprogress_seconds = 0\nsnapshot_interval = 0\ninterval = {strain}\n[analysis]\n'
                    f'rigidity_interval = 0\n')
        t0 = time.monotonic()
        r = subprocess.run([thicket, "run", scene, "--out", d_out, "--overwrite", "--threads", str(threads)],
                           capture_output=True, text=True)
        wall = time.monotonic() - t0
        if r.returncode != 0:
            print(f"  d{d} n{n} {linear} t{threads}: exit {r.returncode}: {r.stderr.strip()[-200:]}", flush=True)
            return None
        res.append((json.load(open(os.path.join(d_out, "summary.json"))), wall))
    (s1, w1), (s2, w2) = res
    steps = s2["steps"] - s1["steps"]
    per_step = (w2 - w1) / steps if steps > 0 else float("nan")
    return {"d": d, "n": n, "linear": linear, "threads": threads, "seconds_per_step": per_step,
            "steps_per_strain": s2["steps"] / s2["strain"], "seconds_per_strain": per_step * s2["steps"] / s2["strain"],
            "peak_mb": s2["peak_rss_mb"], "factor_nonzeros": s2["factor_nonzeros"],
            "cg_iterations": s2["pcg_iterations_mean"]}


def run_lfdem(binary, params, thicket, out, d, n, steps_wanted):
    """LF_DEM on the generated packing of (d, n), one thread, two run lengths: seconds per step of the steps alone."""
    from side_by_side import LFDEM_ENV, write_lfdem_packing, write_lfdem_params
    packing = generated_packing(thicket, out, d, n)
    lf_packing = os.path.join(out, f"packing_d{d}_n{n}_lfdem.dat")
    write_lfdem_packing(packing, lf_packing)
    strain = steps_wanted * 2.5e-4  # LF_DEM takes about 4 000 steps per strain from these fresh packings
    res = []
    for factor in (1, 2):
        work = os.path.join(out, f"d{d}_n{n}_lfdem_x{factor}")
        write_lfdem_params(params, work, strain * factor, strain)
        t0 = time.monotonic()
        r = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", os.path.join(work, "peak_kb"), binary, "-f", "-s", "10cl",
                            os.path.abspath(lf_packing), "params.txt"], cwd=work, env=LFDEM_ENV, capture_output=True,
                           text=True)
        wall = time.monotonic() - t0
        tfile = [f for f in os.listdir(work) if f.startswith("t_")]
        if r.returncode != 0 or not tfile:
            print(f"  d{d} n{n} LF_DEM: exit {r.returncode}: {r.stderr.strip()[-200:]}", flush=True)
            return None
        last = [l for l in open(os.path.join(work, tfile[0])) if l.strip() and not l.startswith("#")][-1].split()
        peak = float(open(os.path.join(work, "peak_kb")).read().split()[-1]) / 1024
        res.append((int(last[3]), wall, peak))
    (n1, w1, _), (n2, w2, peak) = res
    per_step = (w2 - w1) / (n2 - n1) if n2 > n1 else float("nan")
    per_strain_steps = n2 / (2 * strain)
    return {"d": d, "n": n, "linear": "lfdem", "threads": 1, "seconds_per_step": per_step,
            "steps_per_strain": per_strain_steps, "seconds_per_strain": per_step * per_strain_steps, "peak_mb": peak,
            "factor_nonzeros": 0, "cg_iterations": 0}


def exponent(rows):
    pts = [(math.log(r["n"]), math.log(r["seconds_per_strain"])) for r in rows if r and r["seconds_per_strain"] > 0]
    if len(pts) < 2:
        return float("nan")
    mx = sum(x for x, _ in pts) / len(pts)
    my = sum(y for _, y in pts) / len(pts)
    return sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)


def plot(rows, path):
    """Seconds per step against N, log-log: one line per (dimension, solver, threads), its exponent in the
    legend, and N^1 and N^1.3 guides through the first 2D point."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 5.5))
    styles = {("2", "cholesky"): ("tab:blue", "o"), ("2", "cg"): ("tab:orange", "s"), ("3", "cg"): ("tab:green", "^"),
              ("2", "lfdem"): ("black", "x"), ("3", "lfdem"): ("tab:gray", "+")}
    for key in sorted({(str(r["d"]), r["linear"], int(r["threads"])) for r in rows}):
        sel = sorted((r for r in rows if (str(r["d"]), r["linear"], int(r["threads"])) == key), key=lambda r: int(r["n"]))
        color, marker = styles.get(key[:2], ("black", "x"))
        ax.plot([int(r["n"]) for r in sel], [float(r["seconds_per_step"]) for r in sel], marker=marker, color=color,
                ls="-" if key[2] == 2 else "--",
                label=f"{key[0]}D {'LF_DEM' if key[1] == 'lfdem' else key[1]}, {key[2]} thread(s): N^{exponent(sel):.2f}")
    first = min((r for r in rows if str(r["d"]) == "2"), key=lambda r: int(r["n"]), default=None)
    if first:
        n0, t0 = int(first["n"]), float(first["seconds_per_step"])
        ns = [n0, max(int(r["n"]) for r in rows)]
        for p, ls in ((1.0, ":"), (1.3, "-.")):
            ax.plot(ns, [t0 * (n / n0) ** p for n in ns], ls, color="0.5", lw=1, label=f"N^{p:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("N")
    ax.set_ylabel("seconds per step")
    ax.legend(fontsize=8)
    ax.set_title("cost per step against N (steps per strain about flat in N)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--thicket", default=os.path.join(ROOT, "build", "engine", "thicket"))
    ap.add_argument("--out", default="cost_vs_n")
    ap.add_argument("--n2d", default="500,2000,8000,32000")
    ap.add_argument("--n3d", default="500,3000,10000")
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--plot", metavar="CSV", help="draw the chart from a cost_vs_n.csv and stop")
    ap.add_argument("--lfdem", metavar="BINARY", help="the peer's binary: run it too (one thread) at the sizes below")
    ap.add_argument("--params", default=os.path.join(ROOT, "..", "shared", "peer", "clm_stress.txt"))
    ap.add_argument("--lfdem-n2d", default="500,2000,8000")
    ap.add_argument("--lfdem-n3d", default="500,3000")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if a.plot:
        rows = list(csv.DictReader(open(a.plot)))
        for r in rows:
            r["n"], r["seconds_per_strain"] = int(r["n"]), float(r["seconds_per_strain"])
        plot(rows, os.path.join(a.out, "cost_vs_n.png"))
        print(f"wrote {os.path.join(a.out, 'cost_vs_n.png')}")
        return
    rows = []
    cases = [(2, int(n), lin) for n in a.n2d.split(",") if n for lin in ("cholesky", "cg")]
    cases += [(3, int(n), "cg") for n in a.n3d.split(",") if n]
    for d, n, linear in cases:
        for t in (int(x) for x in a.threads.split(",")):
            r = run(a.thicket, a.out, d, n, linear, t, a.steps)
            if r:
                rows.append(r)
                print(f"{d}D N = {n:>6} {linear:>8} {t} thread(s): {r['seconds_per_step']:.4f} s/step, "
                      f"{r['steps_per_strain']:.0f} steps/strain, {r['peak_mb']:.0f} MB, nnz(L) {r['factor_nonzeros']:.3g}, "
                      f"CG iterations {r['cg_iterations']:.1f}", flush=True)
    if a.lfdem:
        for d, ns in ((2, a.lfdem_n2d), (3, a.lfdem_n3d)):
            for n in (int(x) for x in ns.split(",") if x):
                r = run_lfdem(a.lfdem, a.params, a.thicket, a.out, d, n, a.steps)
                if r:
                    rows.append(r)
                    print(f"{d}D N = {n:>6}   LF_DEM 1 thread: {r['seconds_per_step']:.4f} s/step, "
                          f"{r['steps_per_strain']:.0f} steps/strain, {r['peak_mb']:.0f} MB", flush=True)
    with open(os.path.join(a.out, "cost_vs_n.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("\n| d | N | solver | threads | s/step | steps/strain | s/strain | peak MB | nnz(L) | CG iterations |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['d']} | {r['n']} | {r['linear']} | {r['threads']} | {r['seconds_per_step']:.4f} | "
              f"{r['steps_per_strain']:.0f} | {r['seconds_per_strain']:.0f} | {r['peak_mb']:.0f} | "
              f"{r['factor_nonzeros']:.3g} | {r['cg_iterations']:.1f} |")
    plot(rows, os.path.join(a.out, "cost_vs_n.png"))
    print("\nfitted exponent of s/strain against N:")
    for key in sorted({(r["d"], r["linear"], r["threads"]) for r in rows}):
        sel = [r for r in rows if (r["d"], r["linear"], r["threads"]) == key]
        print(f"  {key[0]}D {key[1]} {key[2]} thread(s): N^{exponent(sel):.2f} over N = {', '.join(str(r['n']) for r in sel)}")
    for t in sorted({r["threads"] for r in rows}):
        sel = [r for r in auto_rows(rows) if r["threads"] == t]
        upto = [r for r in sel if int(r["n"]) <= 32000]
        print(f"  2D default solver (auto: CG from N = {AUTO_CG_FROM_2D}) {t} thread(s): N^{exponent(sel):.2f} over "
              f"N = {', '.join(str(r['n']) for r in sel)}"
              + (f"; up to 32 000: N^{exponent(upto):.2f}" if 2 <= len(upto) < len(sel) else ""))


if __name__ == "__main__":
    main()
