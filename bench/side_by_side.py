#!/usr/bin/python3
"""LF_DEM and thicket on the same packings, one after the other in one batch: wall seconds per unit strain
and eta_r of each, and the ratio. Builds nothing: give the peer's binary (../shared/peer/README.md says how to
build it). The physics is the peer's parameter file's in both codes (thicket: its defaults with
model.preset = "lfdem" and contact.relaxation_time = -1, i.e. LF_DEM's stiffness, stresslet, friction cap and
dashpot); the numerics are each code's defaults. LF_DEM runs on one thread (its best setting here), thicket
on --threads (default 2). The scenes start from steady-state packings (bench/packings/), sigma/sigma0 = 10,
mu = 1. Each code runs each scene twice, to the scene's strain and to twice it: the seconds per unit strain
in steady state are the difference of the two wall times over the difference of the strains (each code's
start-up drops out), and the ratio is LF_DEM's over thicket's. With --rounds K each scene is measured K
times, the codes taking turns to go first, and the table gives the medians (the machine's speed drifts by
10-20 % within minutes). eta_r (from the longer run) is
sigma / (delta strain / delta time) over the run, with the standard error of --blocks equal strain blocks
(each code's output is read at 4 records per block and interpolated in strain), so over a short run it is a
check that both codes ran the same flow; the steady-state eta_r with an error bar under 5 % needs several
realisations of many strain (docs/performance.md).
    /usr/bin/python3 bench/side_by_side.py LF_DEM_BINARY [--thicket build/engine/thicket] [--out DIR]
        [--scenes n500_2d,s2,n500_3d,s3] [--strain n500_2d=0.2,s2=0.05,n500_3d=0.01,s3=0.005] [--threads 2]
        [--params clm_stress.txt] [--blocks 5] [--rounds 1]
Writes OUT/side_by_side.csv and prints a table (markdown) to paste into docs/performance.md."""
import argparse
import csv
import glob
import os
import re
import subprocess
import sys
import time

import h5py
import numpy as np

from scene_text import timed_run

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENES = {  # name: (packing in the project's format, dimension, what it is)
    "n500_2d": ("packings/n500_steady.dat", 2, "2D, N = 500, phi = 0.76"),
    "s2": ("packings/s2_startup.dat", 2, "S2: 2D, N = 2000, phi = 0.78"),
    "n500_3d": ("packings/n500_3d_steady.dat", 3, "3D, N = 500, phi = 0.56"),
    "s3": ("packings/s3_startup.dat", 3, "S3: 3D, N = 3000, phi = 0.56"),
}
STRESS = 10.0


def read_thicket_packing(path):
    with open(path) as f:
        lines = [l for l in f if l.strip()]
    if not lines[0].startswith("# thicket-packing"):
        sys.exit(f"{path}: not a thicket packing")
    dim, n, lx, ly, lz, offset, _ = lines[2].split()
    xyz = np.array([[float(v) for v in l.split()] for l in lines[3:3 + int(n)]])
    return int(dim), float(lx), float(ly), float(lz), float(offset), xyz


def write_lfdem_packing(src, dst):
    """The same particles in LF_DEM's text format (# np1 np2 vf lx ly lz vf1 vf2 disp)."""
    dim, lx, ly, lz, offset, p = read_thicket_packing(src)
    a = p[:, 3]
    vol = (lambda r: np.pi * r * r) if dim == 2 else (lambda r: 4 / 3 * np.pi * r ** 3)
    box = lx * lz if dim == 2 else lx * ly * lz
    small = a == a.min()
    v1, v2 = vol(a[small]).sum() / box, vol(a[~small]).sum() / box
    with open(dst, "w") as f:
        f.write("# np1 np2 vf lx ly lz vf1 vf2 disp\n")
        f.write(f"# {small.sum()} {(~small).sum()} {v1 + v2!r} {lx!r} {0.0 if dim == 2 else ly!r} {lz!r} {v1!r} {v2!r} {offset!r}\n")
        for x, y, z, r in p:
            f.write(f"{x!r} {0.0 if dim == 2 else y!r} {z!r} {r!r}\n")


def eta_r(strain, t, blocks):
    """eta_r over the run and the standard error of its equal-strain blocks (0 for one block)."""
    edges = np.interp(np.linspace(strain[0], strain[-1], blocks + 1), strain, t)
    block = STRESS * np.diff(edges) / ((strain[-1] - strain[0]) / blocks)
    err = block.std(ddof=1) / np.sqrt(blocks) if blocks > 1 else 0.0
    return STRESS * (t[-1] - t[0]) / (strain[-1] - strain[0]), err


LFDEM_ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", OMP_THREAD_LIMIT="1")  # one thread


# LF_DEM's kn in its stress units ("s") per thicket kn in F0/a per unit sigma/sigma0: 1000 s is 53.05 (6 pi).
LFDEM_KN_PER_THICKET_KN = 6 * np.pi


def write_lfdem_params(params, work, strain, interval, kn=None):
    """WORK/params.txt: the peer's parameter file with time_end = STRAIN, the data interval INTERVAL (strain)
    and, given KN (thicket's, per unit stress), LF_DEM's kn at the same stiffness."""
    os.makedirs(work, exist_ok=True)
    with open(params) as f:
        text = re.sub(r"time_end\s*=\s*[^;]*;", f"time_end = {strain}h;", f.read())
    if kn is not None:
        text = re.sub(r"(?m)^kn\s*=\s*[^;]*;", f"kn = {LFDEM_KN_PER_THICKET_KN * kn:.6g}s;", text)
    text = re.sub(r"time_interval_output_data\s*=\s*[^;]*;", f"time_interval_output_data = {interval}h;", text)
    with open(os.path.join(work, "params.txt"), "w") as f:
        f.write(text)


def run_lfdem(binary, params, packing, strain, blocks, work, kn=None):
    write_lfdem_params(params, work, strain, strain / (4 * blocks), kn)
    t0 = time.monotonic()
    r = subprocess.run([binary, "-f", "-s", f"{STRESS:g}cl", os.path.abspath(packing), "params.txt"], cwd=work,
                       env=LFDEM_ENV, capture_output=True, text=True)
    wall = time.monotonic() - t0
    data = glob.glob(os.path.join(work, "data_*.dat"))
    if r.returncode != 0 or not data:
        sys.exit(f"LF_DEM failed in {work} (exit {r.returncode}): {r.stderr[-400:]}")
    d = np.loadtxt(data[0], ndmin=2)
    return wall, d[-1, 1] - d[0, 1], eta_r(d[:, 1], d[:, 0], blocks)


def run_thicket(binary, packing, strain, threads, blocks, work, kn=None):
    scene = os.path.join(work + ".toml")
    stiffness = f"kn = {kn}\n" if kn is not None else ""
    with open(scene, "w") as f:
        f.write(f'[system]\nconfiguration = "{os.path.abspath(packing)}"\noverlap_tolerance = 0.2\n[flow]\nstress = {STRESS}\n[contact]\nmu = 1.0\n{stiffness}'
                f'relaxation_time = -1.0\n[model]\npreset = "lfdem"\n[run]\nstrain_end = {strain}\ntransient = 0.0\n'
                f'[output]\nprogress_seconds = 0\nsnapshot_interval = 0\ninterval = {strain / (4 * blocks)}\n[analysis]\nrigidity_interval = 0\n')
    wall = timed_run(binary, scene, work, threads)
    with h5py.File(os.path.join(work, "rheo.h5"), "r") as h:
        s, t = h["observables/strain/value"][:], h["observables/strain/time"][:]
    return wall, s[-1] - s[0], eta_r(s, t, blocks)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("lfdem")
    ap.add_argument("--thicket", default=os.path.join(ROOT, "build", "engine", "thicket"))
    ap.add_argument("--params", default=os.path.join(ROOT, "..", "shared", "peer", "clm_stress.txt"))
    ap.add_argument("--out", default="side_by_side")
    ap.add_argument("--scenes", default="n500_2d,s2,n500_3d,s3")
    ap.add_argument("--strain", default="n500_2d=0.2,s2=0.05,n500_3d=0.01,s3=0.005",
                    help="the shorter run's strain, per scene or per dimension (2d=..., 3d=...); a scene's own wins")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--kn", type=float, default=None,
                    help="both codes at this stiffness (thicket's F0/a per unit stress; LF_DEM's kn = 6 pi times it, in "
                         "its stress units); default: the parameter file's (1000 s, thicket's 53.05)")
    ap.add_argument("--blocks", type=int, default=5, help="equal-strain blocks for eta_r's error bar")
    ap.add_argument("--rounds", type=int, default=1,
                    help="times each scene is measured, the codes taking turns to go first; the table gives the medians")
    a = ap.parse_args()
    for path, what in ((a.lfdem, "the LF_DEM binary"), (a.thicket, "the thicket binary"), (a.params, "the peer's parameter file")):
        if not os.path.exists(path):
            sys.exit(f"{path}: {what} is not there")
    if a.blocks < 1 or a.rounds < 1:
        sys.exit(f"--blocks {a.blocks}, --rounds {a.rounds}: each needs at least 1")
    strains = {}
    for kv in a.strain.split(","):
        key, _, value = kv.partition("=")
        if key not in SCENES and key not in ("2d", "3d") or not value:
            sys.exit(f"--strain: {kv!r} is not SCENE=STRAIN or 2d=/3d=STRAIN (scenes: {', '.join(SCENES)})")
        strains[key] = float(value)
    os.makedirs(a.out, exist_ok=True)
    version = subprocess.run([a.thicket, "--version"], capture_output=True, text=True).stdout.split("\n")[0]
    rows = []
    for name in a.scenes.split(","):
        if name not in SCENES:
            sys.exit(f"--scenes: unknown scene {name} (known: {', '.join(SCENES)})")
        rel, dim, what = SCENES[name]
        packing = os.path.join(HERE, rel)
        lf_packing = os.path.join(a.out, f"{name}_lfdem.dat")
        write_lfdem_packing(packing, lf_packing)
        strain = strains.get(name, strains.get(f"{dim}d"))
        if strain is None:
            sys.exit(f"--strain: no strain for {name} (give {name}=... or {dim}d=...)")
        def work(code, factor):
            return os.path.join(a.out, f"{name}_{code}_x{factor}")
        def lfdem():
            return [run_lfdem(a.lfdem, a.params, lf_packing, f * strain, a.blocks, work("lfdem", f), a.kn) for f in (1, 2)]

        def thicket():
            return [run_thicket(a.thicket, packing, f * strain, a.threads, a.blocks, work("thicket", f), a.kn) for f in (1, 2)]

        rounds = []
        for k in range(a.rounds):  # the codes take turns going first, so a slow spell of the machine hits both
            if k % 2 == 0:
                lf, th = lfdem(), thicket()
            else:
                th, lf = thicket(), lfdem()
            (lw1, ls1, _), (lw2, ls2, (le, lerr)) = lf
            (tw1, ts1, _), (tw2, ts2, (te, terr)) = th
            lps, tps = (lw2 - lw1) / (ls2 - ls1), (tw2 - tw1) / (ts2 - ts1)
            rounds.append((lps, tps, lw2 / ls2, tw2 / ts2))
            print(f"{name}, round {k + 1}: LF_DEM {lps:.1f} s/strain, thicket {tps:.1f} s/strain, ratio {lps / tps:.1f} "
                  f"(whole runs {lw2 / ls2:.1f}, {tw2 / ts2:.1f}); eta_r {le:.0f} +- {lerr:.0f} / {te:.0f} +- {terr:.0f}",
                  flush=True)
        lps, tps, lwhole, twhole = (float(np.median([r[i] for r in rounds])) for i in range(4))
        ratios = [r[0] / r[1] for r in rounds]
        rows.append({"scene": name, "what": what, "strain": strain, "rounds": a.rounds, "lfdem_s_per_strain": lps,
                     "thicket_s_per_strain": tps, "ratio": float(np.median(ratios)), "ratio_lowest": min(ratios),
                     "ratio_highest": max(ratios), "lfdem_s_per_strain_whole": lwhole,
                     "thicket_s_per_strain_whole": twhole, "lfdem_eta_r": le, "lfdem_eta_r_err": lerr,
                     "thicket_eta_r": te, "thicket_eta_r_err": terr})
    with open(os.path.join(a.out, "side_by_side.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"\n{time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores, {version}, LF_DEM {a.lfdem} on 1 thread, thicket on {a.threads}:\n")
    print(f"(medians of {a.rounds} round(s); the ratio's lowest and highest round in brackets)\n" if a.rounds > 1 else "", end="")
    print("| scene | strain, then twice it | LF_DEM s/strain | thicket s/strain | ratio | η_r LF_DEM | η_r thicket |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        spread = f" ({r['ratio_lowest']:.1f}–{r['ratio_highest']:.1f})" if a.rounds > 1 else ""
        print(f"| {r['what']} | {r['strain']:g} | {r['lfdem_s_per_strain']:.0f} | {r['thicket_s_per_strain']:.1f} | "
              f"{r['ratio']:.1f}×{spread} | {r['lfdem_eta_r']:.0f} ± {r['lfdem_eta_r_err']:.0f} | "
              f"{r['thicket_eta_r']:.0f} ± {r['thicket_eta_r_err']:.0f} |")


if __name__ == "__main__":
    main()
