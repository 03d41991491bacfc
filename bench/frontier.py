#!/usr/bin/python3
"""Speed-accuracy frontier: a converged reference for a 2D N = 500 frictional scene (phi = 0.76,
mu = 1, sigma/sigma0 = 10) at the 2D default stiffness (kn = 800 per unit stress; implicit springs at disp_max
2.5e-4, run for 1.5 times the strain of the others) and runs that trade accuracy for speed: the step (disp_max), the
spring scheme (contact.springs), the integrator, the lubrication cutoff xi_max, the h_min regularisation, the
stiffness itself, block-Jacobi conjugate gradients (solver.linear = "cg", the 3D default) and an exact change
(supernode setting) whose difference is chaos only. For each: steady-state eta_r and chi with block error bars
against the reference, and CPU seconds per unit strain (the process's user + system time, less sensitive than
wall time to a shared machine). Writes OUT/frontier.csv and OUT/frontier.png.
    /usr/bin/python3 bench/frontier.py THICKET OUT [-j 2] [--strain 3] [--runs 1,3,8]   (--strain 10: ~70 CPU minutes)
    /usr/bin/python3 bench/frontier.py THICKET OUT --add 13,14 (run these only; add or replace their rows)
    /usr/bin/python3 bench/frontier.py THICKET OUT --speed PACKING --strain 0.5 [--add 1,11]  (time again, one at a time:
                                                      CPU s per step there times the long run's steps per strain)
    /usr/bin/python3 bench/frontier.py --plot OUT             (the chart again from frontier.csv)
The kn = 200 frontier of the earlier sessions is in git history (bench/frontier.py and frontier_results.csv at 791207d)."""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess

from scene_text import from_packing

SCENE = """[system]
dimension = 2
n = 500
phi = 0.76
seed = 7
[flow]
stress = 10.0
[contact]
mu = 1.0
kn = 800.0
[run]
strain_end = 3.0
transient = 1.0
[output]
progress_seconds = 0
snapshot_interval = 0
"""
EXP = ["contact.springs=\"explicit\""]  # the variants of explicit springs (the default in 2D is implicit)
RUNS = [  # name, --set overrides; the first is the reference (run for 1.5 times --strain)
    ("reference (implicit springs, disp_max 2.5e-4)", ["run.disp_max=2.5e-4"]),
    ("implicit springs, disp_max 5e-4", ["run.disp_max=5e-4"]),
    ("implicit springs, disp_max 1e-3 (the default)", []),
    ("implicit springs, disp_max 2e-3", ["run.disp_max=2e-3"]),
    ("implicit springs, disp_max 4e-3", ["run.disp_max=4e-3"]),
    ("explicit springs, disp_max 1e-3", EXP + ["run.disp_max=1e-3"]),
    ("predictor-corrector, disp_max 2e-3", ["run.integrator=\"predictor-corrector\"", "run.disp_max=2e-3"]),
    ("xi_max 0.25", ["lubrication.max_gap=0.25"]),
    ("h_min (regularization) 1e-2", ["lubrication.regularization=1e-2"]),
    ("block-Jacobi cg, tolerance 1e-6 (the 3D default)", ["solver.linear=\"cg\""]),
    ("supernode_relax 3 (exact: the chaos yardstick)", ["solver.supernode_relax=3.0"]),
    ("kn 200 (the 2D default until 2026-12-20), disp_max 2e-3", ["contact.kn=200.0"]),
]
REFERENCE_STRAIN_FACTOR = 1.5  # the reference's error bar under 5 %: 1.5 strain - 1 of steady state, not strain - 1

# 3D: the scene of the 3D step and tolerance checks (bench/scenes/step_check_3d.toml) at sigma/sigma0 = 10, at the 3D
# defaults (kn = 800, implicit springs at disp_max 5e-4 by the stiffness rule, conjugate gradients to 1e-6)
SCENE_3D = SCENE.replace("dimension = 2\nn = 500\nphi = 0.76\nseed = 7",
                         "dimension = 3\nn = 300\nsize_ratio = 1.4\nphi = 0.55\nseed = 1") + "[analysis]\nrigidity_interval = 0\n"
RUNS_3D = [  # the h_min regularisation and the softer kn 200, which lost on the 2D frontier, are left out here
    ("reference (implicit springs, disp_max 2.5e-4)", ["run.disp_max=2.5e-4"]),
    ("implicit springs, disp_max 5e-4 (the default)", []),
    ("implicit springs, disp_max 1e-3", ["run.disp_max=1e-3"]),
    ("implicit springs, disp_max 2e-3", ["run.disp_max=2e-3"]),
    ("cg tolerance 1e-8", ["solver.cg_tolerance=1e-8"]),
    ("cg tolerance 1e-5", ["solver.cg_tolerance=1e-5"]),
    ("the default on another packing (seed 2: the chaos yardstick)", ["system.seed=2"]),
    ("explicit springs, disp_max 5e-4", EXP + ["run.disp_max=5e-4"]),
    ("predictor-corrector, disp_max 1e-3", ["run.integrator=\"predictor-corrector\"", "run.disp_max=1e-3"]),
    ("xi_max 0.25", ["lubrication.max_gap=0.25"]),
]
REFERENCE_STRAIN_FACTOR_3D = 2.0  # 3D N = 300 fluctuates more than 2D N = 500: 2 strain - 1 of steady state


def one(thicket, out, k, name, sets, strain):
    d = os.path.join(out, f"r{k:02d}")
    args = ["/usr/bin/time", "-f", "%U %S", "-o", f"{d}.time", thicket, "run", os.path.join(out, "scene.toml"),
            "--out", d, "--overwrite", "--threads", "1", "--set", f"run.strain_end={strain}"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, capture_output=True, text=True)
    s = json.load(open(os.path.join(d, "summary.json")))
    user, sys_ = (float(x) for x in open(f"{d}.time").read().split()[-2:])
    row = {"name": name, "status": s["status"], "strain": s["strain"], "steps": s["steps"],
           "cpu_per_strain": (user + sys_) / max(s["strain"], 1e-9), "wall_per_strain": s["wall_seconds"] / max(s["strain"], 1e-9)}
    for key in ("eta_r", "eta_r_err", "chi", "chi_err"):
        row[key] = s.get(key) if s.get(key) is not None else float("nan")
    return row


def pareto(points):
    """The frontier: the (cost, |deviation|) points that no other point beats on both, by cost."""
    front, best = [], math.inf
    for x, y in sorted(points):
        if y < best:
            front.append((x, y))
            best = y
    return front


def plot(out, rows, title=None, scene="2D N = 500, φ = 0.76"):
    """Signed deviation from the reference against cost, one panel each for eta_r and chi: every run a
    numbered marker (the legend beside the panels names it), its bar its error combined with the
    reference's, the reference's own error bar a grey band, and the frontier (the runs that no other beats
    on both cost and |deviation|) a line through them."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ref = rows[0]
    markers = "osD^v<>phH*Xd8P"
    fig, axes = plt.subplots(1, 2, figsize=(15, 5.8))
    handles = {}
    for ax, key in zip(axes, ("eta_r", "chi")):
        r0, e0 = float(ref[key]), float(ref[key + "_err"])
        ax.axhspan(-e0 / abs(r0), e0 / abs(r0), color="0.88", zorder=0)
        ax.axhline(0, color="0.5", lw=0.8, zorder=0.5)
        points = {}
        for k, r in enumerate(rows[1:], start=1):
            if not math.isfinite(float(r[key])):
                continue
            dev = (float(r[key]) - r0) / abs(r0)
            bar = math.hypot(float(r[key + "_err"]), e0) / abs(r0)
            x = float(r["cpu_per_strain"])
            color = "red" if "(the default)" in r["name"] else plt.cm.tab20((k - 1) % 20)
            handles[k] = ax.errorbar(x, dev, yerr=bar, fmt=markers[(k - 1) % len(markers)], color=color, ms=7,
                                     capsize=3, zorder=3)
            ax.annotate(str(k), (x, dev), fontsize=7, xytext=(4, 4), textcoords="offset points", zorder=4)
            points[(x, abs(dev))] = dev
        front = pareto(list(points))
        ax.plot([p[0] for p in front], [points[p] for p in front], "-", color="black", lw=1.3, zorder=2)
        ax.set_xscale("log")
        ax.set_xlabel("CPU seconds per unit strain (one thread)")
        ax.set_ylabel(f"({key} − reference) / reference")
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    fig.legend([Patch(color="0.88"), Line2D([], [], color="black", lw=1.3)] + [handles[k] for k in sorted(handles)],
               ["reference error bar", "frontier"] + [f"{k}: {rows[k]['name']}" for k in sorted(handles)],
               loc="center right", fontsize=8, frameon=False)
    fig.suptitle(title or f"{scene}, μ = 1, σ/σ0 = 10, kn = 800: reference "
                 f"({float(ref['cpu_per_strain']):.0f} CPU s/strain) η_r = {float(ref['eta_r']):.1f} ± "
                 f"{float(ref['eta_r_err']):.1f}, χ = {float(ref['chi']):.4f} ± {float(ref['chi_err']):.4f}")
    fig.tight_layout(rect=(0, 0, 0.72, 1))
    fig.savefig(os.path.join(out, "frontier.png"), dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("thicket", nargs="?")
    ap.add_argument("out")
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--dimension", type=int, choices=(2, 3), default=2,
                    help="2: the 2D N = 500 scene (default); 3: the 3D N = 300 scene of the 3D step checks")
    ap.add_argument("--plot", action="store_true")
    ap.add_argument("--title", help="the chart's title (default: the scene and the reference)")
    ap.add_argument("--strain", type=float, default=3.0, help="strain per run (the first 1 is discarded)")
    ap.add_argument("--speed", metavar="PACKING",
                    help="time the runs in OUT/frontier.csv again, one at a time, for --strain from PACKING (a steady "
                         "state: tools/packing_from_run.py OUT/r00 FILE, or bench/packings/n500_steady.dat), and put "
                         "their CPU s per step, times each long run's steps per strain, on the chart")
    ap.add_argument("--add", default="", help="comma-separated indices into RUNS (RUNS_3D with --dimension 3): run only these and add (or replace) "
                    "their rows in OUT/frontier.csv, keeping the reference and the other rows")
    ap.add_argument("--runs", default="", help="comma-separated indices into RUNS or RUNS_3D (default all; 0, the reference, is always run)")
    a = ap.parse_args()
    scene, runs, ref_factor = ((SCENE_3D, RUNS_3D, REFERENCE_STRAIN_FACTOR_3D) if a.dimension == 3
                               else (SCENE, RUNS, REFERENCE_STRAIN_FACTOR))
    path = os.path.join(a.out, "frontier.csv")
    if a.plot:
        rows = list(csv.DictReader(open(path)))
    elif a.speed:  # the accuracy columns stay; the speed is measured again on an otherwise quiet machine
        rows = list(csv.DictReader(open(path)))
        with open(os.path.join(a.out, "speed.toml"), "w") as f:
            f.write(from_packing(scene, a.speed).replace("transient = 1.0", "transient = 0.0"))
        names = [r[0] for r in runs]
        only = {runs[int(k)][0] for k in a.add.split(",") if k}  # --add with --speed: time only these rows
        for r in rows:
            if only and r["name"] not in only:
                continue
            k = names.index(r["name"])
            d = os.path.join(a.out, f"speed{k:02d}")
            args = ["/usr/bin/time", "-f", "%U %S", "-o", f"{d}.time", a.thicket, "run", os.path.join(a.out, "speed.toml"),
                    "--out", d, "--overwrite", "--threads", "1", "--set", f"run.strain_end={a.strain}"]
            for x in runs[k][1]:
                if not x.startswith("run.strain_end"):
                    args += ["--set", x]
            subprocess.run(args, capture_output=True, text=True)
            user, sys_ = (float(x) for x in open(f"{d}.time").read().split()[-2:])
            steps = json.load(open(os.path.join(d, "summary.json")))["steps"]
            # the quiet per-step cost times the long run's steps per strain: a short window's own step
            # count depends on the packing's state (bench/README.md, "seventh pass")
            r.setdefault("cpu_per_strain_shared", r["cpu_per_strain"])
            r["cpu_per_step"] = (user + sys_) / max(steps, 1)
            r["cpu_per_strain"] = r["cpu_per_step"] * float(r["steps"]) / float(r["strain"])
        with open(path, "w") as f:  # with --add, untimed rows may lack cpu_per_step
            w = csv.DictWriter(f, fieldnames=list(dict.fromkeys(k for r in rows for k in r)), restval="")
            w.writeheader()
            w.writerows(rows)
    else:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "scene.toml"), "w") as f:
            f.write(scene)
        old = list(csv.DictReader(open(path))) if a.add and os.path.exists(path) else []
        if a.add and not old:
            raise SystemExit(f"--add: {path} does not exist (run the whole frontier first)")
        with concurrent.futures.ThreadPoolExecutor(a.j) as pool:
            if a.add:
                picked = sorted({int(k) for k in a.add.split(",") if k})
            else:
                picked = sorted({0} | {int(k) for k in a.runs.split(",") if k}) if a.runs else range(len(runs))
            rows = list(pool.map(lambda k: one(a.thicket, a.out, k, *runs[k],
                                               a.strain * (ref_factor if k == 0 else 1)), picked))
        if a.add:
            new = {r["name"]: r for r in rows}
            rows = [new.pop(r["name"], r) for r in old] + list(new.values())
            for r in rows:  # rows read back from the csv lack the columns only --speed adds
                for key in old[0]:
                    r.setdefault(key, "")
        with open(path, "w") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    for r in rows:
        print(f"{r['name']:<46} {r['status']:<10} eta_r {float(r['eta_r']):8.2f} +- {float(r['eta_r_err']):6.2f}  chi "
              f"{float(r['chi']):.4f} +- {float(r['chi_err']):.4f}  cpu/strain {float(r['cpu_per_strain']):7.1f} s  steps {r['steps']}")
    plot(a.out, rows, a.title, "3D N = 300, φ = 0.55" if a.dimension == 3 else "2D N = 500, φ = 0.76")
    print(f"wrote {path} and {a.out}/frontier.png")


if __name__ == "__main__":
    main()
