#!/usr/bin/python3
"""The figures of docs/analysis.md §6 from a sweep directory (summary.csv; fit.json and landscape.h5 from
`thicket fit DIR/summary.csv` for figures 2-5 and 8 with fitted values; traj.h5 of a point for 9).
    /usr/bin/python3 tools/figures.py N SWEEP_DIR [--out FIG.png] [options]
N: 1 flow curves, 2 master curve, 3 loss landscapes, 4 fitted vs theoretical alpha/beta, 5 eta_r against
1 - chi, 6 median S_max/N against chi (2D), 7 activation and sliding fraction, 8 DST decomposition,
9 contact-network snapshot; "all" draws every one it has the data for. Default output: SWEEP_DIR/figN.png."""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from contact_network import draw_network  # noqa: E402


class Fail(Exception):
    pass


def load_summary(d):
    path = os.path.join(d, "summary.csv")
    if not os.path.exists(path):
        raise Fail(f"{path}: no summary.csv (run thicket sweep, or thicket sweep --collect {d})")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    need = {"d", "mu", "phi", "stress", "eta_r", "Z_L", "Z_NL", "chi", "status"}
    missing = need - set(rows[0] if rows else [])
    if missing:
        raise Fail(f"{path}: missing column(s) {', '.join(sorted(missing))}")
    out = []
    for r in rows:
        v = {k: float(r[k]) if k not in ("status", "run_dir") and r[k] not in ("",) else r[k]
             for k in r if k in need | {"eta_r_err", "activation", "sliding_fraction", "s_max_fraction_median",
                                        "alpha", "beta", "chi_err", "run_dir"}}
        v["status"] = r["status"]
        v["run_dir"] = r.get("run_dir", "")
        out.append(v)
    good = [r for r in out if r["status"] == "completed" and math.isfinite(r["eta_r"])]
    if not good:
        raise Fail(f"{path}: no completed points with a steady-state eta_r")
    return good


def error_bar(row, key):
    """A point's error bar, 0 (none drawn) where the run was too short for one (nan or missing)."""
    v = row.get(key, 0)
    return v if isinstance(v, float) and math.isfinite(v) else 0.0


def load_fit(d, required=True):
    path = os.path.join(d, "fit.json")
    if not os.path.exists(path):
        if required:
            raise Fail(f"{path}: no fit.json; run first: thicket fit {os.path.join(d, 'summary.csv')}")
        return None
    with open(path) as f:
        return json.load(f)


def load_study(d):
    """A sweep directory's completed points and its fit (Fail if either is missing)."""
    return load_summary(d), load_fit(d)


def by(rows, key):
    groups = {}
    for r in rows:
        groups.setdefault(r[key], []).append(r)
    return dict(sorted(groups.items()))


def phi_colors(rows):
    phis = sorted({r["phi"] for r in rows})
    cmap = plt.get_cmap("viridis")
    return {p: cmap(k / max(1, len(phis) - 1)) for k, p in enumerate(phis)}


MARKERS = "osD^v<>p*h"


def fitted_chi(r, fit):
    m = fit["per_mu"].get(f"{r['mu']:g}")
    return None if m is None else m["alpha"] * r["Z_NL"] + m["beta"] * r["Z_L"]


def fig1(d, rows, a):
    groups = by(rows, "mu")
    colors = phi_colors(rows)
    fig, axes = plt.subplots(1, len(groups), figsize=(4.2 * len(groups), 3.8), squeeze=False)
    for ax, (mu, g) in zip(axes[0], groups.items()):
        for phi, h in by(g, "phi").items():
            h.sort(key=lambda r: r["stress"])
            ax.errorbar([r["stress"] for r in h], [r["eta_r"] for r in h], yerr=[error_bar(r, "eta_r_err") for r in h],
                        marker="o", ms=4, color=colors[phi], label=f"φ = {phi:g}", capsize=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("σ/σ0")
        ax.set_ylabel("η_r")
        ax.set_title(f"{int(g[0]['d'])}D, μ = {mu:g}")
        ax.legend(fontsize=7)
    return fig


def fig2(d, rows, a):
    fit = load_fit(d, required=False)
    panels = [("theoretical α, β", lambda r: r["chi"])]
    if fit:
        panels.append(("fitted α, β (second layer)", lambda r: fitted_chi(r, fit)))
    colors = phi_colors(rows)
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 4), squeeze=False)
    mus = sorted({r["mu"] for r in rows})
    for ax, (title, chi) in zip(axes[0], panels):
        for r in rows:
            c = chi(r)
            if c is None:
                continue
            ax.plot(c, r["eta_r"], MARKERS[mus.index(r["mu"]) % len(MARKERS)], color=colors[r["phi"]], ms=5)
        for k, mu in enumerate(mus):
            ax.plot([], [], MARKERS[k % len(MARKERS)], color="0.3", label=f"μ = {mu:g}")
        for phi, c in colors.items():
            ax.plot([], [], "s", color=c, label=f"φ = {phi:g}")
        ax.set_yscale("log")
        ax.set_xlabel("χ = α Z_NL + β Z_L")
        ax.set_ylabel("η_r")
        ax.set_title(title)
        ax.legend(fontsize=7)
    return fig


def fig3(d, rows, a):
    import h5py
    fit = load_fit(d)
    path = os.path.join(d, fit.get("landscape", "landscape.h5"))
    with h5py.File(path, "r") as h:
        alpha, beta = h["alpha"][:], h["beta"][:]
        land = [(float(h[g].attrs["mu"]), h[g]["loss"][:]) for g in sorted(h) if g.startswith("mu_")]
    fig, axes = plt.subplots(1, len(land), figsize=(4.2 * len(land), 3.8), squeeze=False)
    for ax, (mu, loss) in zip(axes[0], land):
        m = fit["per_mu"][f"{mu:g}"]
        im = ax.pcolormesh(alpha, beta, np.log10(loss.T), shading="auto", cmap="magma_r")
        fig.colorbar(im, ax=ax, label="log10 L")
        ax.axvline(m["alpha_theory"], color="w", ls="--", lw=1)
        ax.axhline(m["beta_theory"], color="w", ls="--", lw=1)
        ax.errorbar(m["alpha0"], m["beta0"], xerr=m["alpha0_err"], yerr=m["beta0_err"], color="0.6", lw=1.5,
                    capsize=3, label="α⁰, β⁰ ± 1 s.e.")
        ax.plot(m["alpha"], m["beta"], "x", color="k", ms=9, mew=2, label="second layer")
        ax.set_xlabel("α")
        ax.set_ylabel("β")
        ax.set_title(f"μ = {mu:g}")
        ax.legend(fontsize=7, loc="lower right")
    return fig


def fig4(d, rows, a):
    fit = load_fit(d)
    per = sorted(fit["per_mu"].values(), key=lambda m: m["mu"])
    mu = np.array([max(m["mu"], 1e-3) for m in per])
    fig, ax = plt.subplots(figsize=(5, 4))
    for key, color, label in (("alpha", "tab:blue", "α"), ("beta", "tab:red", "β")):
        ax.errorbar(mu, [m[key + "0"] for m in per], yerr=[m[key + "0_err"] for m in per], fmt="o", color=color,
                    capsize=3, label=f"{label}⁰ (landscape)")
        ax.plot(mu, [m[key] for m in per], "x", color=color, ms=8, mew=2, label=f"{label} (second layer)")
        ax.plot(mu, [m[key + "_theory"] for m in per], "--", color=color, label=f"{label} theory")
    ax.set_xscale("log")
    ax.set_xlabel("μ")
    ax.set_ylabel("coefficient")
    ax.legend(fontsize=7)
    return fig


def fig5(d, rows, a):
    fit = load_fit(d, required=False)
    chi = [fitted_chi(r, fit) if fit else r["chi"] for r in rows]
    x = np.array([1 - c for c in chi])
    y = np.array([r["eta_r"] for r in rows])
    ok = x > 0
    slope, intercept = np.polyfit(np.log10(x[ok]), np.log10(y[ok]), 1)
    colors = phi_colors(rows)
    mus = sorted({r["mu"] for r in rows})
    fig, ax = plt.subplots(figsize=(5, 4))
    for r, xx in zip(rows, x):
        if xx > 0:
            ax.plot(xx, r["eta_r"], MARKERS[mus.index(r["mu"]) % len(MARKERS)], color=colors[r["phi"]], ms=5)
    xs = np.logspace(np.log10(x[ok].min()), np.log10(x[ok].max()), 50)
    ax.plot(xs, 10 ** intercept * xs ** slope, "k--", label=f"slope {slope:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("1 − χ" + (" (fitted α, β)" if fit else " (theoretical α, β)"))
    ax.set_ylabel("η_r")
    ax.legend()
    fig.slope = slope
    return fig


def chi_p(points, threshold):
    """The chi at which the median S_max/N first reaches the threshold (linear between sorted points)."""
    pts = sorted(points)
    for (c0, s0), (c1, s1) in zip(pts, pts[1:]):
        if s0 < threshold <= s1:
            return c0 + (threshold - s0) * (c1 - c0) / (s1 - s0)
    return None


def fig6(d, rows, a):
    if a.labels == "lfdem_output":
        d = os.path.join(d, "lfdem_labels")
        if not os.path.exists(os.path.join(d, "summary.csv")):
            raise Fail(f"{d}/summary.csv: none (run tools/lfdem_labels.py SWEEP_DIR first)")
        rows = load_summary(d)
    if any(r["d"] != 2 for r in rows):
        raise Fail("figure 6 is for 2D sweeps: no deterministic pebble game exists in 3D")
    pts = [(r["chi"], r["s_max_fraction_median"]) for r in rows
           if math.isfinite(r.get("s_max_fraction_median", float("nan")))]
    if not pts:
        raise Fail("summary.csv has no s_max_fraction_median values (analysis.rigidity_interval = 0?)")
    colors = phi_colors(rows)
    mus = sorted({r["mu"] for r in rows})
    fig, ax = plt.subplots(figsize=(5, 4))
    for r in rows:
        if math.isfinite(r.get("s_max_fraction_median", float("nan"))):
            ax.plot(r["chi"], r["s_max_fraction_median"], MARKERS[mus.index(r["mu"]) % len(MARKERS)],
                    color=colors[r["phi"]], ms=5)
    cp = chi_p(pts, a.threshold)
    if cp is not None:
        ax.axvline(cp, color="k", ls="--", label=f"χ_p = {cp:.3f} (median S_max/N = {a.threshold:g})")
    onset = os.path.join(d, "rigidity_onset.json")  # every snapshot, binned (tools/rigidity_onset.py)
    if os.path.exists(onset):
        with open(onset) as f:
            pooled = json.load(f)["pooled"]
        bins = pooled["bins"]
        ax.plot([b["chi"] for b in bins], [b["median"] for b in bins], "k-", lw=1, label="all snapshots: median per bin")
        ax.plot([b["chi"] for b in bins], [b["spanning_fraction"] for b in bins], "k:", lw=1,
                label="all snapshots: share spanning")
    if cp is not None or os.path.exists(onset):
        ax.legend(fontsize=7)
    right = max(c for c, _ in pts)
    if os.path.exists(onset) and bins:
        right = max(right, bins[-1]["chi"])
    ax.set_xlim(min(c for c, _ in pts) - 0.03, right + 0.03)  # the points' range (snapshot bins reach chi = 0)
    fig.chi_p = cp
    ax.set_xlabel("χ")
    ax.set_ylabel("median S_max / N")
    ax.set_title("contact labels: " + ("LF_DEM's output" if a.labels == "lfdem_output" else "the friction law's"), fontsize=9)
    return fig


def fig7(d, rows, a):
    groups = by(rows, "mu")
    colors = phi_colors(rows)
    fig, axes = plt.subplots(2, len(groups), figsize=(4 * len(groups), 6.5), squeeze=False)
    for k, (mu, g) in enumerate(groups.items()):
        for phi, h in by(g, "phi").items():
            h.sort(key=lambda r: r["stress"])
            s = [r["stress"] for r in h]
            axes[0][k].plot(s, [r["activation"] for r in h], "o-", color=colors[phi], ms=4, label=f"φ = {phi:g}")
            axes[1][k].plot(s, [r["sliding_fraction"] for r in h], "o-", color=colors[phi], ms=4)
        axes[0][k].set_title(f"μ = {mu:g}")
        axes[0][k].set_ylabel("f = Z_L/(Z_L + Z_NL)")
        axes[1][k].set_ylabel("sliding fraction")
        for ax in axes[:, k]:
            ax.set_xscale("log")
            ax.set_xlabel("σ/σ0")
        axes[0][k].legend(fontsize=7)
    return fig


def fig8(d, rows, a):
    mus = sorted({r["mu"] for r in rows})
    mu = a.mu if a.mu is not None else mus[-1]
    g = [r for r in rows if r["mu"] == mu]
    if not g:
        raise Fail(f"no completed points at mu = {mu:g}")
    colors = phi_colors(g)
    dim = int(g[0]["d"])
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    names = ["α Z_NL", "β Z_L", "χ", "d log η_r / dχ", "dχ / d log σ", "d log η_r / d log σ"]
    for phi, h in by(g, "phi").items():
        h.sort(key=lambda r: r["stress"])
        if len(h) < 3:
            continue
        s = np.array([r["stress"] for r in h])
        alpha = np.array([r.get("alpha", 1 / (2 * dim)) for r in h])
        beta = np.array([r.get("beta", float("nan")) for r in h])
        znl, zl = np.array([r["Z_NL"] for r in h]), np.array([r["Z_L"] for r in h])
        chi = np.array([r["chi"] for r in h])
        log_eta, log_s = np.log(np.array([r["eta_r"] for r in h])), np.log(s)
        dchi = np.gradient(chi, log_s)      # central differences in log sigma
        deta = np.gradient(log_eta, log_s)
        with np.errstate(divide="ignore", invalid="ignore"):
            deta_dchi = deta / dchi
        series = [alpha * znl, beta * zl, chi, deta_dchi, dchi, deta]
        for ax, y in zip(axes.flat, series):
            ax.plot(s, y, "o-", color=colors[phi], ms=4, label=f"φ = {phi:g}")
        onset = next((k for k in range(len(s) - 1) if deta[k] < 1 <= deta[k + 1]), None)
        if onset is not None:  # the onset of DST, d log eta / d log sigma = 1, interpolated in log sigma
            t = (1 - deta[onset]) / (deta[onset + 1] - deta[onset])
            s_on = math.exp(log_s[onset] + t * (log_s[onset + 1] - log_s[onset]))
            for ax, y in zip(axes.flat, series):
                y_on = np.interp(math.log(s_on), log_s, np.nan_to_num(y))
                ax.plot(s_on, y_on, "o", color="red", ms=7, zorder=5)
    for ax, n in zip(axes.flat, names):
        ax.set_xscale("log")
        ax.set_xlabel("σ/σ0")
        ax.set_ylabel(n)
    axes[1][2].axhline(1, color="red", ls=":", lw=1)
    axes[0][0].legend(fontsize=7)
    fig.suptitle(f"{dim}D, μ = {mu:g}: DST onset (red) where d log η_r / d log σ = 1")
    return fig


def fig9(d, rows, a):
    if a.run:
        run = a.run
    else:  # the point nearest eta_r = 100 at the largest mu, as in the paper's Fig. 3
        mus = sorted({r["mu"] for r in rows})
        cands = [r for r in rows if r["mu"] == mus[-1]]
        run = os.path.join(d, min(cands, key=lambda r: abs(math.log(r["eta_r"] / 100)))["run_dir"])
    traj = os.path.join(run, "traj.h5")
    if not os.path.exists(traj):
        raise Fail(f"{traj}: no trajectory (output.snapshot_interval = 0?)")
    fig, ax = plt.subplots(figsize=(7, 7))
    locked, other, k, _ = draw_network(ax, traj, a.frame, a.slab)
    where = f" ({ax.get_title()})" if ax.get_title() else ""
    ax.set_title(f"{os.path.basename(run)}, snapshot {k}{where}: {locked} locked (red), {other} non-locked (blue)",
                 fontsize=9)
    return fig


FIGURES = {str(k): f for k, f in enumerate([fig1, fig2, fig3, fig4, fig5, fig6, fig7, fig8, fig9], start=1)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("figure", choices=list(FIGURES) + ["all"])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out", help="PNG path (default SWEEP_DIR/figN.png; with 'all', a directory)")
    ap.add_argument("--mu", type=float, help="figure 8: the friction coefficient (default: the largest)")
    ap.add_argument("--threshold", type=float, default=0.5, help="figure 6: median S_max/N that defines chi_p")
    ap.add_argument("--labels", choices=["law", "lfdem_output"], default="law",
                    help="figure 6: the contact labels: the law's (the sweep's own census) or LF_DEM's output "
                         "(SWEEP_DIR/lfdem_labels, written by tools/lfdem_labels.py and tools/rigidity_onset.py)")
    ap.add_argument("--run", help="figure 9: a run directory (default: the point nearest eta_r = 100)")
    ap.add_argument("--frame", type=int, default=-1, help="figure 9: the snapshot (default: the last)")
    ap.add_argument("--slab", type=float, help="figure 9, 3D: half-width of the y slice (default: the largest radius)")
    a = ap.parse_args()
    try:
        rows = load_summary(a.sweep_dir)
        todo = list(FIGURES) if a.figure == "all" else [a.figure]
        if a.figure == "all" and a.out:
            os.makedirs(a.out, exist_ok=True)
        for n in todo:
            out = a.out if a.out and a.figure != "all" else os.path.join(a.out or a.sweep_dir, f"fig{n}.png")
            try:
                fig = FIGURES[n](a.sweep_dir, rows, a)
            except Fail as e:
                if a.figure != "all":
                    raise
                print(f"figure {n} skipped: {e}", file=sys.stderr)
                continue
            fig.tight_layout()
            fig.savefig(out, dpi=110)
            extra = "".join(f", {k} = {getattr(fig, k):.4g}" for k in ("slope", "chi_p")
                            if getattr(fig, k, None) is not None)
            print(f"wrote {out}{extra}")
            plt.close(fig)
    except Fail as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
