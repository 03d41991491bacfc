#!/usr/bin/python3
"""Every figure command of docs/analysis.md §6 (tools/figures.py 1-9) runs on a small stored sweep
(examples/study-2d/results/summary.csv, with fit.json made here by thicket fit and a tiny 2D run for the
contact network) and writes a non-empty PNG; a figure without its data says what to run, with exit 1."""
import os
import shutil
import subprocess
import sys
import tempfile

thicket, root = sys.argv[1], sys.argv[2]
failures, passed = [], []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    (passed if cond else failures).append(what)


figures = [sys.executable if sys.executable.startswith("/usr/bin/") else "/usr/bin/python3",
           os.path.join(root, "tools", "figures.py")]
work = tempfile.mkdtemp(prefix=f"thicket_figures_{os.getpid()}_")
try:
    shutil.copy(os.path.join(root, "examples", "study-2d", "results", "summary.csv"), work)
    r = subprocess.run(figures + ["3", work, "--out", f"{work}/f.png"], capture_output=True, text=True)
    check(r.returncode == 1 and "run first: thicket fit" in r.stderr, "figure 3 without fit.json says what to run")
    r = subprocess.run([thicket, "fit", f"{work}/summary.csv"], capture_output=True, text=True)
    check(r.returncode == 0 and os.path.exists(f"{work}/fit.json"), f"thicket fit on the stored sweep {r.stderr[-200:]}")
    scene = os.path.join(work, "tiny.toml")
    with open(scene, "w") as f:
        f.write("[system]\nn = 40\nphi = 0.74\n[run]\nstrain_end = 0.1\n[output]\nsnapshot_interval = 0.05\n"
                "progress_seconds = 0\n")
    subprocess.run([thicket, "run", scene, "--out", f"{work}/tiny"], capture_output=True, check=True)
    for n in range(1, 10):
        out = f"{work}/fig{n}.png"
        extra = ["--run", f"{work}/tiny"] if n == 9 else []
        r = subprocess.run(figures + [str(n), work, "--out", out] + extra, capture_output=True, text=True)
        ok = r.returncode == 0 and os.path.exists(out) and os.path.getsize(out) > 1000
        if ok:
            with open(out, "rb") as f:
                ok = f.read(8) == b"\x89PNG\r\n\x1a\n"
        check(ok, f"figure {n} writes a PNG ({r.stdout.strip() or r.stderr.strip()[-200:]})")
finally:
    shutil.rmtree(work, ignore_errors=True)

print(f"figures: {len(passed)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
