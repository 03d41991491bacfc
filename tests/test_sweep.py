#!/usr/bin/python3
"""thicket sweep: a 4-point grid of tiny scenes runs; killed (SIGKILL of the sweep) and started
again it resumes and gives the same summary.csv as an uninterrupted sweep; --plan slurm writes a job array
whose tasks, run here one by one, and --collect give that summary too; a failing point (a corrupt packing,
a physics stop) is recorded and the sweep goes on; each point gets the threads the sweep was asked for."""
import csv
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from checks import check, finish  # noqa: E402


def test_sweep(thicket, root, validate):


    SWEEP = """
    [scene.system]
    dimension = 2
    n = 60
    phi = 0.72
    [scene.run]
    strain_end = 0.6
    transient = 0.0
    [scene.output]
    progress_seconds = 0
    checkpoint_steps = 300
    snapshot_interval = 0.2
    [grid]
    "contact.mu" = [0.3, 1.0]
    "flow.stress" = [1.0, 10.0]
    """


    def rows(path):
        with open(path) as f:
            return [{k: v for k, v in r.items() if k != "wall_seconds"} for r in csv.DictReader(f)]


    work = tempfile.mkdtemp(prefix=f"thicket_sweep_{os.getpid()}_")
    try:
        sweep = os.path.join(work, "grid.toml")
        with open(sweep, "w") as f:
            f.write(SWEEP)

        # 1. uninterrupted
        a = os.path.join(work, "a")
        r = subprocess.run([thicket, "sweep", sweep, "-j", "2", "--out", a], capture_output=True, text=True)
        check(r.returncode == 0, f"the sweep finishes (exit {r.returncode}) {r.stderr[-300:]}")
        ref = rows(f"{a}/summary.csv")
        check(len(ref) == 4 and all(x["status"] == "completed" for x in ref), "4 points, all completed")
        check(set(ref[0]) >= {"d", "mu", "phi", "stress", "eta_r", "eta_r_err", "Z_L", "Z_NL", "chi", "strain", "status",
                              "run_dir"}, "summary.csv has the interface's columns")
        check([x["mu"] for x in ref] == ["0.3", "0.3", "1", "1"] and [x["stress"] for x in ref] == ["1", "10", "1", "10"],
              "points in grid order, the first key varying slowest")
        check("4/4 done" in r.stderr, "a progress line counts the points done")

        # 2. killed and started again
        b = os.path.join(work, "b")
        p = subprocess.Popen([thicket, "sweep", sweep, "-j", "2", "--out", b], stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 60
        while time.time() < deadline and not any(
                os.path.exists(os.path.join(b, d, "checkpoint.h5")) for d in (os.listdir(b) if os.path.isdir(b) else [])):
            time.sleep(0.05)
        p.send_signal(signal.SIGKILL)
        p.wait()
        time.sleep(1.0)  # the runs get SIGTERM from the kernel (parent death signal) and checkpoint
        statuses = []
        for d in sorted(os.listdir(b)):
            if os.path.exists(os.path.join(b, d, "summary.json")):
                with open(os.path.join(b, d, "summary.json")) as f:
                    statuses.append('"interrupted"' in f.read())
        check(any(statuses), f"the killed sweep left interrupted points ({statuses})")
        r = subprocess.run([thicket, "sweep", sweep, "-j", "2", "--out", b], capture_output=True, text=True)
        check(r.returncode == 0 and "already finished" in r.stderr, f"started again it resumes: {r.stderr[:200]}")
        check(rows(f"{b}/summary.csv") == ref, "the resumed sweep's summary equals the uninterrupted one")
        r = subprocess.run([thicket, "sweep", sweep, "--out", b], capture_output=True, text=True)
        check(r.returncode == 0 and "4 already finished, 0 to run" in r.stderr, "a finished sweep runs nothing again")

        # 3. Slurm plan, the array tasks run here one after the other, and collect
        c = os.path.join(work, "c")
        r = subprocess.run([thicket, "sweep", sweep, "--plan", "slurm", "--out", c], capture_output=True, text=True)
        script = open(f"{c}/sweep.slurm").read() if os.path.exists(f"{c}/sweep.slurm") else ""
        check(r.returncode == 0 and "#SBATCH --array=0-3" in script and "--point \"$SLURM_ARRAY_TASK_ID\"" in script,
              "--plan slurm writes a 4-task job array")
        for task in range(4):
            env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(task), SLURM_CPUS_PER_TASK="1")
            t = subprocess.run(["bash", f"{c}/sweep.slurm"], env=env, capture_output=True, text=True)
            check(t.returncode == 0, f"array task {task} runs its point (exit {t.returncode})")
        r = subprocess.run([thicket, "sweep", "--collect", c], capture_output=True, text=True)
        check(r.returncode == 0 and rows(f"{c}/summary.csv") == ref, "--collect merges the tasks into the same summary")

        # 4. failing points are recorded, not fatal
        good = os.path.join(work, "good.dat")
        subprocess.run([thicket, "init", "-d", "2", "-n", "60", "--phi", "0.72", "--out", good], check=True,
                       capture_output=True)
        bad = os.path.join(work, "bad.dat")
        with open(bad, "w") as f:
            f.write("# np1 np2 vf lx ly lz vf1 vf2 disp\n30 30 0.72 1 0 1\n")
        failing = os.path.join(work, "failing.toml")
        with open(failing, "w") as f:
            f.write(SWEEP.split("[grid]")[0].replace("n = 60\nphi = 0.72\n", "") +
                    '[grid]\n"system.configuration" = ["good.dat", "bad.dat"]\n"run.overlap_limit" = [0.2, 0.0001]\n')
        d = os.path.join(work, "d")
        r = subprocess.run([thicket, "sweep", failing, "-j", "2", "--out", d], capture_output=True, text=True)
        got = {(x["run_dir"].split("_")[1], x["run_dir"].split("_")[-1]): x["status"] for x in rows(f"{d}/summary.csv")}
        check(r.returncode == 0, f"a sweep with failing points still finishes (exit {r.returncode})")
        check(got.get(("configurationgood", "limit0.2")) == "completed", f"the good point completes ({got})")
        check(got.get(("configurationgood", "limit0.0001")) == "overlap", "the physics stop is recorded as 'overlap'")
        check(got.get(("configurationbad", "limit0.2")) == "bad_input" and got.get(("configurationbad", "limit0.0001")) ==
              "bad_input", "the corrupt packing is recorded as 'bad_input'")
        check("failed or stopped" in r.stderr and "bad_input" in r.stderr, "the sweep says which points failed")

        # 5. another sweep's directory is refused
        r = subprocess.run([thicket, "sweep", failing, "--out", a], capture_output=True, text=True)
        check(r.returncode == 1 and "holds another sweep's points" in r.stderr, "a directory of another sweep is refused")

        # 6. each point gets the threads the sweep was asked for (not the sweep's own, inherited)
        def thread_line(run_dir):
            with open(os.path.join(run_dir, "scene.resolved.toml")) as f:
                return next((x.strip() for x in f if x.startswith("# threads:")), "")
        env = {k: v for k, v in os.environ.items()
               if k not in ("OMP_THREAD_LIMIT", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "THICKET_THREADS_SETTLED")}
        t = os.path.join(work, "threads")
        with open(os.path.join(work, "two.toml"), "w") as f:
            f.write(SWEEP.replace("strain_end = 0.6", "strain_end = 0.05").split("[grid]")[0] + '[grid]\n"contact.mu" = [0.3, 1.0]\n')
        r = subprocess.run([thicket, "sweep", os.path.join(work, "two.toml"), "-j", "1", "--threads", "2",
                            "--solver-threads", "2", "--out", t], capture_output=True, text=True, env=env)
        lines = [thread_line(os.path.join(t, x["run_dir"])) for x in rows(f"{t}/summary.csv")]
        check(r.returncode == 0 and len(lines) == 2 and all(
            x == "# threads: 2 (TBB kernels), 2 (--solver-threads); CHOLMOD OpenMP limit 2, BLAS 2" for x in lines),
            f"--threads 2 --solver-threads 2: each point runs 2 kernel threads and 2 solver threads ({lines})")
        r = subprocess.run([thicket, "sweep", os.path.join(work, "two.toml"), "-j", "1", "--threads", "2",
                            "--out", t + "1"], capture_output=True, text=True, env=env)
        lines = [thread_line(os.path.join(t + "1", x["run_dir"])) for x in rows(f"{t}1/summary.csv")]
        check(r.returncode == 0 and len(lines) == 2 and all(
            x == "# threads: 2 (TBB kernels), 1 (--solver-threads); CHOLMOD OpenMP limit 1, BLAS 1" for x in lines),
            f"by default each point runs 1 solver thread ({lines})")
        with open(os.path.join(t + "1", rows(f"{t}1/summary.csv")[0]["run_dir"], "scene.resolved.toml")) as f:
            regions = next((x.strip() for x in f if x.startswith("# CHOLMOD's OpenMP regions:")), "")
        check(regions == "# CHOLMOD's OpenMP regions: inline (this program's GOMP_parallel)",
              f"scene.resolved.toml records the inline OpenMP path at 1 solver thread ({regions!r})")
        r = subprocess.run([thicket, "sweep", os.path.join(work, "two.toml"), "-j", "1", "--threads", "2",
                            "--solver-threads", "2", "--out", t + "u"], capture_output=True, text=True,
                           env=dict(env, OMP_THREAD_LIMIT="1"))
        lines = [thread_line(os.path.join(t + "u", x["run_dir"])) for x in rows(f"{t}u/summary.csv")]
        check(r.returncode == 0 and len(lines) == 2 and all("2 (--solver-threads); CHOLMOD OpenMP limit 1, BLAS 2" in x for x in lines),
              f"an OMP_THREAD_LIMIT the user exported reaches the points unchanged ({lines})")
    finally:
        shutil.rmtree(work, ignore_errors=True)

    finish("sweep")
