#!/usr/bin/python3
"""thicket analyze: the analyzer on a finished run.
1. An LF_DEM output made here (tests/data/lfdem_2d_n40): every census record against counts taken here from
   the int_ file (all particles, contacting particles, non-rattlers peeled to 2 contacts), LF_DEM's own
   contact-number column, and eta_r and chi over the window computed here from the data_ file.
2. A thicket run directory re-analysed with another z_average: the streamed variants come back unchanged.
3. Bad input: an unknown --set key, a path that is neither kind.
    /usr/bin/python3 -m pytest -c tests/pytest.ini tests/test_analyze.py"""
import gzip
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def test_analyze(thicket, root, validate):
    failures = [0]


    def check(ok, what):
        failures[0] += not ok
        print(("ok   " if ok else "FAIL ") + what)


    def run(*args):
        return subprocess.run([thicket, *args], capture_output=True, text=True)


    def blocks_of_int(path):
        """LF_DEM int_ blocks: (strain, [(i, j, state)]) read here, without thicket's reader."""
        out = []
        with open(path) as f:
            for line in f:
                if line.startswith("# cumulated strain"):
                    out.append((float(line.split(":")[1]), []))
                elif line.strip() and not line.startswith("#"):
                    c = line.split()
                    out[-1][1].append((int(c[0]), int(c[1]), int(c[2])))
        return out


    def counts(pairs, n, rattler=2):
        """(particles, frictionless, locked, sliding) for all, contacting, non-rattler."""
        live = [(i, j, s) for i, j, s in pairs if s >= 1]
        tally = lambda ps: [sum(1 for p in ps if p[2] == k) for k in (1, 2, 3)]
        touching = {i for i, j, s in live} | {j for i, j, s in live}
        alive = set(range(n))
        while True:
            kept = [p for p in live if p[0] in alive and p[1] in alive]
            degree = {i: 0 for i in alive}
            for i, j, s in kept:
                degree[i] += 1
                degree[j] += 1
            drop = {i for i in alive if degree[i] < rattler}
            if not drop:
                break
            alive -= drop
        return [(n, *tally(live)), (len(touching), *tally(live)), (len(alive), *tally(kept))]


    work = tempfile.mkdtemp(prefix=f"thicket_analyze_{os.getpid()}_")
    try:
        # 1. LF_DEM
        src = os.path.join(root, "tests", "data", "lfdem_2d_n40")
        lf = os.path.join(work, "lfdem")
        os.makedirs(lf)
        for name in os.listdir(src):
            if name.endswith(".gz"):
                with gzip.open(os.path.join(src, name)) as a, open(os.path.join(lf, name[:-3]), "wb") as b:
                    shutil.copyfileobj(a, b)
            elif name.endswith(".dat"):
                shutil.copy(os.path.join(src, name), lf)
        stem = "D2N40VF0.8_params_stress5cl_shear"
        out = os.path.join(work, "lf_out")
        r = run("analyze", lf, "--out", out, "--set", "run.transient=0.2")
        check(r.returncode == 0, f"analyze an LF_DEM directory (rc {r.returncode}) {r.stderr.strip()[-200:]}")
        check("two thirds of its sliding contacts" in r.stderr, "analyze of an LF_DEM output notes its sliding labels")
        blocks = blocks_of_int(os.path.join(lf, f"int_{stem}.dat"))
        data = np.loadtxt(os.path.join(lf, f"data_{stem}.dat"))
        t, g, zlf = data[:, 0], data[:, 1], data[:, 17]
        n, mu, stress, alpha, beta = 40, 0.5, 5.0, 0.25, 1 / 3.15  # Z_J(0.5) = 3.15 in the built-in table
        with h5py.File(f"{out}/rheo.h5", "r") as h:
            o = h["observables"]
            val = lambda k: o[k]["value"][:]
            check(len(val("strain")) == len(blocks), f"one record per int_ block ({len(blocks)})")
            check(np.allclose(val("strain"), [b[0] for b in blocks]), "record strains are the blocks' strains")
            ok_counts = ok_lfdem = True
            for k, (strain, pairs) in enumerate(blocks):
                want = counts(pairs, n)
                for name, (p, f1, f2, f3) in zip(("all", "contacting", "non_rattler"), want):
                    zl, znl = (2 * f2 / p, 2 * (f1 + f3) / p) if p else (0.0, 0.0)
                    ok_counts &= abs(val(f"Z_L_{name}")[k] - zl) < 1e-12 and abs(val(f"Z_NL_{name}")[k] - znl) < 1e-12
                    ok_counts &= abs(val(f"chi_{name}")[k] - (alpha * znl + beta * zl)) < 1e-12
                ok_counts &= val("particles_contacting")[k] == want[1][0] and val("particles_non_rattler")[k] == want[2][0]
                row = np.argmin(abs(g - strain))
                ok_lfdem &= abs(zlf[row] - 2 * sum(want[0][1:]) / n) < 1e-4
            check(ok_counts, "Z_L, Z_NL, chi of every average equal the counts taken here from int_")
            check(ok_lfdem, "Z over all particles equals LF_DEM's own contact-number column")
            check(np.array_equal(val("chi"), val("chi_non_rattler")), "chi is the non-rattler average by default")
        with open(f"{out}/summary.json") as f:
            s = json.load(f)
        w = g >= g[0] + 0.2 - 1e-12
        eta = stress / ((g[w][-1] - g[w][0]) / (t[w][-1] - t[w][0]))
        check(s["eta_r"] is not None and abs(s["eta_r"] / eta - 1) < 1e-9, f"eta_r {s['eta_r']} = sigma/<rate> over the window ({eta:.6g})")
        check(s["mu"] == mu and abs(s["beta"] - beta) < 1e-12, "mu from the input_ file, beta = 1/Z_J(mu)")
        bs = np.array([b[0] for b in blocks])
        bt = np.array([t[np.argmin(abs(g - x))] for x in bs])
        chi_nr = [alpha * 2 * (c[2][1] + c[2][3]) / c[2][0] + beta * 2 * c[2][2] / c[2][0] if c[2][0] else 0.0
                  for c in (counts(p, n) for _, p in blocks)]
        ww = bs >= 0.2 - 1e-12
        chi_mean = np.trapz(np.array(chi_nr)[ww], bt[ww]) / (bt[ww][-1] - bt[ww][0])
        check(abs(s["chi"] - chi_mean) < 1e-9, f"summary chi {s['chi']:.6f} = the time average computed here ({chi_mean:.6f})")
        check(s["chi_all"] < s["chi_contacting"] <= s["chi_non_rattler"] + 1e-12, "chi grows as rattlers leave the average")
        check(os.path.exists(f"{out}/rigidity.h5") and s["rigidity_records"] > 0, "2D: the pebble game on every network")
        r = run("analyze", os.path.join(lf, f"data_{stem}.dat"), "--out", os.path.join(work, "lf_all"),
                "--set", 'analysis.z_average="all"', "--set", "run.transient=0.2")
        with open(os.path.join(work, "lf_all", "summary.json")) as f:
            a = json.load(f)
        check(r.returncode == 0 and abs(a["chi"] - s["chi_all"]) < 1e-12, "a data_ file as PATH; z_average = all feeds chi")

        # 2. a thicket run, re-analysed
        scene = os.path.join(work, "run.toml")
        with open(scene, "w") as f:
            f.write("[system]\nn = 200\nphi = 0.78\n[flow]\nstress = 10.0\n[run]\nstrain_end = 0.3\ntransient = 0.1\n"
                    "[output]\nprogress_seconds = 0\nsnapshot_interval = 0.05\n")
        rd = os.path.join(work, "run")
        r = run("run", scene, "--out", rd, "--threads", "1")
        check(r.returncode == 0, "a short thicket run")
        r = run("analyze", rd, "--set", 'analysis.z_average="contacting"')
        check(r.returncode == 0, f"analyze a thicket run directory (rc {r.returncode}) {r.stderr.strip()[-200:]}")
        with h5py.File(f"{rd}/rheo.h5", "r") as a, h5py.File(f"{rd}/analysis/rheo.h5", "r") as b:
            same = all(np.array_equal(a[f"observables/{k}/value"][:], b[f"observables/{k}/value"][:])
                       for k in ("chi_all", "chi_contacting", "chi_non_rattler", "Z_L_non_rattler", "viscosity"))
            check(same, "the re-analysis rebuilds every streamed average from the stored counts")
            check(np.array_equal(b["observables/chi/value"][:], a["observables/chi_contacting/value"][:]),
                  "--set analysis.z_average=contacting feeds chi")
        with open(f"{rd}/summary.json") as f:
            live = json.load(f)
        with open(f"{rd}/analysis/summary.json") as f:
            again = json.load(f)
        check(live["z_average"] == "non_rattler" and again["z_average"] == "contacting", "the summaries say which average")

        # 3. bad input
        r = run("analyze", rd, "--set", "contact.kn=5")
        check(r.returncode == 1 and "analysis.* keys" in r.stderr, "a non-analysis key is refused with exit 1")
        r = run("analyze", work)
        check(r.returncode == 1 and "neither a thicket run directory" in r.stderr, "a directory of neither kind: exit 1")
        bad = os.path.join(work, "lf_bad")
        shutil.copytree(lf, bad)
        with open(os.path.join(bad, f"int_{stem}.dat"), "a") as f:
            f.write("3 4 7 0 0 0 0\n")
        r = run("analyze", bad, "--out", os.path.join(work, "lf_bad_out"))
        check(r.returncode == 1 and f"int_{stem}.dat:" in r.stderr and "contact state" in r.stderr,
              "a bad contact state in int_ names the file and line, exit 1")
        os.remove(os.path.join(bad, f"int_{stem}.dat"))
        r = run("analyze", bad, "--out", os.path.join(work, "lf_bad_out"))
        check(r.returncode == 1 and "out_data_interaction" in r.stderr, "a missing int_ file says how LF_DEM writes one")
        r = run("analyze", rd, "--set", 'analysis.z_average="some"')
        check(r.returncode == 1 and "z_average" in r.stderr, "a bad z_average names the key")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    assert not failures[0], f"{failures[0]} checks failed"
