#!/usr/bin/env bash
# CHOLMOD method (supernodal, simplicial, auto) and ordering (default, amd, metis, nesdis) on a scene, back to
# back in one invocation: steps, factorisation seconds per step (engine timing table), nnz(L), peak memory.
#   bench/solver_variants.sh SCENE.toml [extra --set ...]   (e.g. --set run.strain_end=0.01)
set -euo pipefail
bin=${BIN:-build/engine/thicket}
scene=$1
shift
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-11s %-8s %7s %12s %12s %12s %10s\n' method ordering steps 'fact s/step' 'total s/step' 'nnz(L)' 'peak MB'
for method in supernodal simplicial auto; do
  for ordering in default amd metis nesdis; do
    [[ $method != supernodal && $ordering != default ]] && continue
    out="$work/$method-$ordering"
    "$bin" run "$scene" --out "$out" --threads 1 --set "solver.method=\"$method\"" --set "solver.ordering=\"$ordering\"" \
      --set output.snapshot_interval=0 "$@" >"$out.log" 2>&1 || true
    /usr/bin/python3 - "$out" "$method" "$ordering" <<'PY'
import json, re, sys
d, method, ordering = sys.argv[1:]
s = json.load(open(f"{d}/summary.json"))
t = open(f"{d}/timing.txt").read()
fact = float(re.search(r"factorisation\s+([0-9.]+)", t).group(1))
steps = max(s["steps"], 1)
print(f"{method:<11} {ordering:<8} {s['steps']:>7} {fact / steps:>12.4f} {s['wall_seconds'] / steps:>12.4f} "
      f"{s['factor_nonzeros']:>12.0f} {s['peak_rss_mb']:>10.0f}")
PY
  done
done
