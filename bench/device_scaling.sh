#!/usr/bin/env bash
# Thread scaling of S2 and S3 on a machine with more cores, in one prepared call. The device
# machines have no Debian packages, so the binary travels with its libraries:
#   here:   bench/device_scaling.sh bundle [build/engine/thicket]   -> .device_bundle/ (ignored by git)
#   there:  bench/device_scaling.sh run [OUT] [THREADS...]           -> OUT/scaling.csv and a table
# e.g. with the device tool: carry [".device_bundle"], command "bench/device_scaling.sh run $OUT".
# Runs, at each thread count (default 1 2 4 8 16, capped at the cores there): S2 steady with the defaults
# (Cholesky, 0.01 strain), S3 steady with the defaults (block-Jacobi conjugate gradients, 0.005 strain) and
# with solver.preconditioner = "dilu" (serial sweeps); first, where the bundle has thicket_bench, the
# core-to-core round trip, small dgemms from two threads at once, and the S2 kernels alone at 1, 2 and the
# most threads (OUT/micro.txt). About three minutes on 16 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bundle=.device_bundle

if [[ ${1:-} == bundle ]]; then
  bin=${2:-build/engine/thicket}
  micro=build/bench/thicket_bench  # the microbenchmarks, CoreToCoreRoundTrip among them, where built
  stage=$(mktemp -d)
  mkdir -p "$stage/lib"
  cp "$bin" "$stage/thicket"
  [[ -x $micro ]] && cp "$micro" "$stage/thicket_bench"
  # every library the binaries load, under its soname, links followed; glibc's own stay the machine's
  { ldd "$bin"; [[ -x $micro ]] && ldd "$micro"; } | awk '$3 ~ /^\// {print $1, $3}' | sort -u | while read -r soname path; do
    case $soname in libc.so.* | libm.so.* | libpthread.so.* | libdl.so.* | librt.so.* | libresolv.so.* | ld-linux*) continue ;; esac
    cp -L "$path" "$stage/lib/$soname"
  done
  rm -rf "$bundle" && mkdir -p "$bundle"
  tar -C "$stage" -cJf "$bundle/thicket-bundle.tar.xz" .  # 71 MB of libraries, OpenBLAS most: carried compressed
  rm -rf "$stage"
  du -sh "$bundle"
  exit 0
fi

[[ ${1:-} == run ]] || { echo "usage: $0 bundle [BIN] | run [OUT] [THREADS...]" >&2; exit 1; }
out=${2:-scaling_out}
shift $(($# >= 2 ? 2 : $#))
threads=("$@")
((${#threads[@]})) || threads=(1 2 4 8 16)
cores=$(nproc)
[[ -f $bundle/thicket-bundle.tar.xz ]] || { echo "$bundle/thicket-bundle.tar.xz: missing; run '$0 bundle' here first and carry $bundle" >&2; exit 1; }
unpacked=$(mktemp -d)
tar -C "$unpacked" -xJf "$bundle/thicket-bundle.tar.xz"
export LD_LIBRARY_PATH="$unpacked/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
bin="$unpacked/thicket"
"$bin" --version | head -3
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
mkdir -p "$out"
if [[ -x $unpacked/thicket_bench ]]; then  # the cost of sharing a cache line, and the S2 kernels alone
  for t in $(printf "%s\n" 1 2 "${threads[-1]}" | sort -nu); do
    ((t <= cores)) || continue
    echo "microbenchmarks, $t threads" | tee -a "$out/micro.txt"
    "$unpacked/thicket_bench" --threads "$t" --benchmark_filter='CoreToCore|DgemmFrom|PairUpdate/2|Assembly/2|StressSum/2' \
      --benchmark_repetitions=3 --benchmark_report_aggregates_only=true 2>/dev/null | grep median | tee -a "$out/micro.txt"
  done
fi
csv="$out/scaling.csv"
echo "case,threads,steps,strain,wall_s,s_per_strain,s_per_step,factorisation_s,solve_s,kernels_s,cg_s" >"$csv"
work=$(mktemp -d)
trap 'rm -rf "$work" "$unpacked"' EXIT
run_case() {  # name scene threads extra...
  local name=$1 scene=$2 t=$3
  shift 3
  "$bin" run "$scene" --out "$work/$name-$t" --threads "$t" "$@" >"$work/$name-$t.log" 2>&1 || true
  /usr/bin/env python3 - "$work/$name-$t" "$name" "$t" "$csv" <<'PY'
import json, sys
d, name, t, csv = sys.argv[1:]
s = json.load(open(f"{d}/summary.json"))
regions = {}
for line in open(f"{d}/timing.txt").readlines()[1:]:
    parts = line.rsplit(None, 2)
    if len(parts) == 3:
        regions[parts[0].strip()] = float(parts[1])
kernels = sum(regions.get(k, 0.0) for k in ("pairs", "assembly", "stress", "contact forces"))
row = [name, t, s["steps"], s["strain"], s["wall_seconds"], s["wall_seconds"] / s["strain"],
       s["wall_seconds"] / max(s["steps"], 1), regions.get("factorisation", 0.0), regions.get("solve", 0.0), kernels,
       regions.get("pcg solve", 0.0)]
open(csv, "a").write(",".join(str(x) for x in row) + "\n")
print(f"{name:<14} {t:>3} threads: {row[6]*1e3:8.2f} ms/step {row[5]:9.1f} s/strain  kernels {kernels:7.3f} s  ({s['status']})")
PY
}
for t in "${threads[@]}"; do
  ((t <= cores)) || continue
  run_case s2 bench/scenes/s2_steady.toml "$t" --set run.strain_end=0.01
  run_case s3 bench/scenes/s3_steady.toml "$t" --set run.strain_end=0.005
  run_case s3-dilu bench/scenes/s3_steady.toml "$t" --set 'solver.preconditioner="dilu"' --set run.strain_end=0.005
done
/usr/bin/env python3 - "$csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("\n| case | threads | s/step | s/strain | speed-up | efficiency | kernels s | kernel efficiency |")
print("|---|---|---|---|---|---|---|---|")
for name in dict.fromkeys(r["case"] for r in rows):
    base = next((r for r in rows if r["case"] == name and r["threads"] == "1"), None)
    for r in (r for r in rows if r["case"] == name):
        t = int(r["threads"])
        sp = float(base["wall_s"]) / float(r["wall_s"]) if base else float("nan")
        ks = float(base["kernels_s"]) / float(r["kernels_s"]) if base and float(r["kernels_s"]) > 0 else float("nan")
        print(f"| {name} | {t} | {float(r['s_per_step']):.4f} | {float(r['s_per_strain']):.1f} | {sp:.2f}x | "
              f"{100 * sp / t:.0f} % | {float(r['kernels_s']):.3f} | {100 * ks / t:.0f} % |")
PY
