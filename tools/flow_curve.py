#!/usr/bin/python3
"""Runs one scene at several stresses and plots the flow curve eta_r(sigma/sigma0).

    /usr/bin/python3 tools/flow_curve.py SCENE.toml [--stresses 0.1,0.3,...] [-j 2] [--out DIR]

Each stress runs as `thicket run SCENE --set flow.stress=S --out DIR/stress_S --threads 1`, at most -j at
once; a point whose summary.json says completed or jammed is not run again, an interrupted one is
resumed from its checkpoint. Writes DIR/flow_curve.csv and
DIR/flow_curve.png (eta_r with its block-average error bar against sigma/sigma0, log-log; points that
shear-jammed are drawn as red triangles above the curve). Exit 0 when every point completed or jammed."""
import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_BIN = os.path.join(HERE, "..", "build", "engine", "thicket")


def run_point(binary, scene, stress, out, extra):
    d = os.path.join(out, f"stress_{stress:g}")
    summary = os.path.join(d, "summary.json")
    if os.path.exists(summary):
        with open(summary) as f:
            if json.load(f).get("status") in ("completed", "jammed"):  # final outcomes
                return stress, d, 0
    if os.path.exists(os.path.join(d, "checkpoint.h5")):  # an interrupted point continues where it stopped
        cmd = [binary, "run", "--resume", d, "--threads", "1"]
    else:
        cmd = [binary, "run", scene, "--set", f"flow.stress={stress:g}", "--out", d, "--threads", "1",
               "--overwrite"] + extra
    with open(os.path.join(out, f"stress_{stress:g}.log"), "w") as log:
        code = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT).returncode
    return stress, d, code


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--stresses", default="0.1,0.3,1,3,10,30,100")
    ap.add_argument("-j", "--jobs", type=int, default=2)
    ap.add_argument("--out", default="flow-curve")
    ap.add_argument("--thicket", default=DEFAULT_BIN)
    ap.add_argument("--set", action="append", default=[], help="extra scene override, key=value")
    a = ap.parse_args()
    stresses = [float(s) for s in a.stresses.split(",")]
    os.makedirs(a.out, exist_ok=True)
    extra = [x for kv in a.set for x in ("--set", kv)]
    rows = []
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        futures = [pool.submit(run_point, a.thicket, a.scene, s, a.out, extra) for s in stresses]
        for k, fut in enumerate(cf.as_completed(futures), 1):
            stress, d, code = fut.result()
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)
            rows.append((stress, s.get("eta_r"), s.get("eta_r_err"), s["status"], d))
            print(f"[{k}/{len(stresses)}] sigma/sigma0 = {stress:g}: {s['status']}, eta_r = {s.get('eta_r')}",
                  flush=True)
    rows.sort()
    with open(os.path.join(a.out, "flow_curve.csv"), "w") as f:
        f.write("stress,eta_r,eta_r_err,status,run_dir\n")
        for r in rows:
            f.write(",".join("" if v is None else str(v) for v in r) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in rows if r[1] is not None]
    jammed = [r for r in rows if r[3] == "jammed"]
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.errorbar([r[0] for r in ok], [r[1] for r in ok], yerr=[r[2] for r in ok], marker="o", capsize=3,
                label="steady state")
    if jammed:  # shear jammed: no finite viscosity; drawn above the largest one
        top = 3 * max([r[1] for r in ok] or [1.0])
        ax.plot([r[0] for r in jammed], [top] * len(jammed), "r^", label="jammed")
        ax.legend(loc="upper left")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\sigma/\sigma_0$")
    ax.set_ylabel(r"$\eta_r$")
    ax.set_title(os.path.basename(a.scene))
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "flow_curve.png"), dpi=120)
    print(f"wrote {a.out}/flow_curve.csv and {a.out}/flow_curve.png")
    return 0 if all(r[3] in ("completed", "jammed") for r in rows) else 2


if __name__ == "__main__":
    sys.exit(main())
