#!/usr/bin/python3
"""Stability map: which (disp_max, kn) pairs stay stable, for Euler, predictor-corrector and Euler
with implicit contact springs (contact.springs = "implicit"), on a
small frictional 2D scene (N = 200, phi = 0.76, mu = 1, sigma/sigma0 = 10, 0.3 strain from a fresh packing,
or --strain S from a steady-state packing given with --packing: the harder test, since the contact network
is already loaded), and how the others fail (the engine's guards: overlap beyond run.overlap_limit, jammed, step collapse,
diverged). Runs the grid with a process pool, writes OUT/stability.csv and OUT/stability_map.png.
    /usr/bin/python3 bench/stability_map.py THICKET OUT [-j 2] [--packing FILE.dat --strain 1]
    ... --integrators "euler, implicit springs"   (run these columns only; their rows replace those in OUT/stability.csv)
A steady packing: run the scene for 2 strain, then tools/packing_from_run.py RUN_DIR FILE.dat."""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess

from scene_text import from_packing

SCENE = """[system]
dimension = 2
n = 200
phi = 0.76
seed = 5
[flow]
stress = 10.0
[contact]
mu = 1.0
[run]
strain_end = 0.3
transient = 0.0
[output]
progress_seconds = 0
snapshot_interval = 0
"""
DISP = [1e-3, 3e-3, 1e-2, 3e-2, 1e-1]
KN = [50.0, 200.0, 800.0]
SETTINGS = {  # column of the map: --set overrides
    "euler": ['run.integrator="euler"'],
    "predictor-corrector": ['run.integrator="predictor-corrector"'],
    "euler, implicit springs": ['run.integrator="euler"', 'contact.springs="implicit"'],
}
INTEGRATORS = list(SETTINGS)


def one(thicket, out, disp, kn, integ, strain):
    d = os.path.join(out, f"{integ}_kn{kn:g}_disp{disp:g}")
    d = d.replace(", ", "_").replace(" ", "_")
    args = [thicket, "run", os.path.join(out, "scene.toml"), "--out", d, "--overwrite", "--threads", "1",
            "--set", f"run.strain_end={strain}", "--set", f"run.disp_max={disp}", "--set", f"contact.kn={kn}"]
    for x in SETTINGS[integ]:
        args += ["--set", x]
    subprocess.run(args, capture_output=True, text=True)
    try:
        s = json.load(open(os.path.join(d, "summary.json")))
    except (OSError, ValueError):
        s = {"status": "crashed", "reason": "", "strain": 0, "steps": 0, "wall_seconds": 0}
    return {"integrator": integ, "kn": kn, "disp_max": disp, "status": s["status"], "reason": s.get("reason", ""),
            "strain": s.get("strain", 0), "steps": s.get("steps", 0), "wall_seconds": s.get("wall_seconds", 0)}


def plot(out, rows, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colors = {"completed": "tab:green", "overlap": "tab:red", "jammed": "tab:orange", "timestep_collapse": "tab:purple",
              "diverged": "black", "factorisation_failed": "tab:brown"}
    fig, axes = plt.subplots(1, len(INTEGRATORS), figsize=(5 * len(INTEGRATORS), 4), sharey=True)
    for ax, integ in zip(axes, INTEGRATORS):
        for r in rows:
            if r["integrator"] != integ:
                continue
            c = colors.get(r["status"], "0.5")
            ax.scatter(float(r["disp_max"]), float(r["kn"]), s=220, color=c, marker="s")
            ax.annotate(f"{float(r['strain']):.2f}\n{int(r['steps'])}", (float(r["disp_max"]), float(r["kn"])),
                        textcoords="offset points", xytext=(0, 10), ha="center", fontsize=6)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("run.disp_max (a)")
        ax.set_title(integ, pad=24)
    axes[0].set_ylabel("contact.kn (F0/a per unit σ/σ0)")
    for st, c in colors.items():
        axes[-1].scatter([], [], color=c, marker="s", label=st)
    axes[-1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.suptitle(f"2D N = 200, φ = 0.76, μ = 1, σ/σ0 = 10, {title}\nstatus (strain reached and steps taken above each point)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "stability_map.png"), dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("thicket", nargs="?")
    ap.add_argument("out")
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--packing", help="start from this packing (system.configuration) instead of a fresh one")
    ap.add_argument("--strain", type=float, default=0.3)
    ap.add_argument("--plot", action="store_true", help="draw OUT/stability.csv again")
    ap.add_argument("--integrators", default="", help="the columns to run, separated by ';' (default all); "
                    "their rows replace those of OUT/stability.csv, the others are kept")
    a = ap.parse_args()
    title = f"{a.strain:g} strain from " + ("a steady-state packing" if a.packing else "a fresh packing")
    if a.plot:
        plot(a.out, list(csv.DictReader(open(os.path.join(a.out, "stability.csv")))), title)
        return
    os.makedirs(a.out, exist_ok=True)
    scene = SCENE
    if a.packing:
        scene = from_packing(scene, a.packing)
    with open(os.path.join(a.out, "scene.toml"), "w") as f:
        f.write(scene)
    picked = [i.strip() for i in a.integrators.split(";") if i.strip()] or INTEGRATORS
    for i in picked:
        if i not in SETTINGS:
            raise SystemExit(f"--integrators: unknown column '{i}' (known: {'; '.join(INTEGRATORS)})")
    jobs = [(d, k, i, a.strain) for i in picked for k in KN for d in DISP]
    with concurrent.futures.ThreadPoolExecutor(a.j) as pool:
        rows = list(pool.map(lambda x: one(a.thicket, a.out, *x), jobs))
    path = os.path.join(a.out, "stability.csv")
    if picked != INTEGRATORS and os.path.exists(path):
        kept = [r for r in csv.DictReader(open(path)) if r["integrator"] not in picked]
        rows = kept + rows
    with open(os.path.join(a.out, "stability.csv"), "w") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(f"{r['integrator']:<24} kn {float(r['kn']):>5g} disp_max {float(r['disp_max']):>6g}: {r['status']:<18} strain "
              f"{float(r['strain']):.3f} steps {int(r['steps']):>6} {float(r['wall_seconds']):6.1f} s  {r['reason'][:70]}")
    plot(a.out, rows, title)
    print(f"wrote {a.out}/stability.csv and {a.out}/stability_map.png")


if __name__ == "__main__":
    main()
