#!/usr/bin/python3
"""What the repulsive-force model and rolling friction cost, off and on. Two binaries (--before: a build
without the models; --after: one with them) run the same scenes in interleaved rounds, one after the
other in each round, and the table gives the median wall seconds and the median ratio after/before:
- "off": the scene with the models at their defaults (contact.mu_rolling = 0, repulsion.force = 0), in both
  binaries; the two must also write the same eta_r to the last digit (the models cost nothing when off,
  in time and in bits);
- "rolling on", "repulsion on": the after binary alone, with the model switched on, against its own "off".
The scene is bench/scenes/s2_steady.toml (2D, N = 2000, phi = 0.78, mu = 1, sigma/sigma0 = 10, from a steady
packing), shortened to --strain, and the same at mu = 0 (no friction: nothing tangential, nothing rolling).
    /usr/bin/python3 bench/model_cost.py --before OLD_BINARY [--after build/engine/thicket] [--rounds 3]
        [--strain 0.02] [--threads 2] [--out DIR]
Prints a markdown table for docs/performance.md."""
import argparse
import json
import os
import statistics
import tempfile

from scene_text import timed_run

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

VARIANTS = {  # name: (extra scene lines, runs on the before binary too)
    "off": ("", True),
    "rolling on": ("[contact]\nmu_rolling = 0.1\n", False),
    "repulsion on": ('[contact]\nfriction_law = "coulomb"\n[repulsion]\nforce = 1.0\n', False),
}


def scene_text(strain, mu, extra):
    """bench/scenes/s2_steady.toml at STRAIN (and MU when given), with the variant's keys added to the tables
    they name (TOML takes each table once)."""
    text = open(os.path.join(HERE, "scenes", "s2_steady.toml")).read()
    text = text.replace('"../packings/', f'"{os.path.join(HERE, "packings")}/')
    text = text.replace("strain_end = 0.01", f"strain_end = {strain}")
    if mu is not None:
        text = text.replace("mu = 1.0\n", f"mu = {mu}\n")
    for block in extra.strip().split("\n[") if extra else []:
        head, _, body = block.lstrip("[").partition("]\n")
        if f"[{head}]\n" in text:
            text = text.replace(f"[{head}]\n", f"[{head}]\n{body}\n", 1)
        else:
            text += f"[{head}]\n{body}\n"
    return text


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--before", required=True)
    p.add_argument("--after", default=os.path.join(ROOT, "build", "engine", "thicket"))
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--strain", type=float, default=0.02)
    p.add_argument("--threads", default="2")
    p.add_argument("--out", default=None)
    a = p.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="model_cost_")
    os.makedirs(out, exist_ok=True)
    times, eta = {}, {}
    for mu in (None, 0.0):
        for name, (extra, both) in VARIANTS.items():
            if mu == 0.0 and name == "rolling on":
                continue  # rolling friction needs sliding friction
            scene = os.path.join(out, f"{name.replace(' ', '_')}_mu{mu}.toml")
            with open(scene, "w") as f:
                f.write(scene_text(a.strain, mu, extra))
            for binary in ("before", "after") if both else ("after",):
                times[(mu, name, binary)] = []
    for r in range(a.rounds):
        for (mu, name, binary) in times:
            scene = os.path.join(out, f"{name.replace(' ', '_')}_mu{mu}.toml")
            run = os.path.join(out, f"run_{name.replace(' ', '_')}_mu{mu}_{binary}")
            times[(mu, name, binary)].append(timed_run(getattr(a, binary), scene, run, a.threads))
            eta[(mu, name, binary)] = json.load(open(os.path.join(run, "summary.json"))).get("eta_r")
    print(f"| scene | variant | before s | after s | after/before | eta_r before, after |")
    print("|---|---|---|---|---|---|")
    for mu in (None, 0.0):
        label = "S2 steady, mu = 1" if mu is None else "S2 steady, mu = 0"
        off_after = statistics.median(times[(mu, "off", "after")])
        for name in VARIANTS:
            if (mu, name, "after") not in times:
                continue
            t_after = statistics.median(times[(mu, name, "after")])
            if name == "off":
                t_before = statistics.median(times[(mu, name, "before")])
                ratios = [x / y for x, y in zip(times[(mu, name, "after")], times[(mu, name, "before")])]
                same = "identical" if eta[(mu, name, "before")] == eta[(mu, name, "after")] else "DIFFER"
                print(f"| {label} | off | {t_before:.2f} | {t_after:.2f} | {statistics.median(ratios):.3f} | "
                      f"{eta[(mu, name, 'before')]}, {eta[(mu, name, 'after')]} ({same}) |")
            else:
                print(f"| {label} | {name} | (off: {off_after:.2f}) | {t_after:.2f} | "
                      f"{t_after / off_after:.3f} (against off) | {eta[(mu, name, 'after')]} |")


if __name__ == "__main__":
    main()
