#!/usr/bin/env bash
# Whole-run benchmark: wall seconds per unit strain and steps per strain of the S2 and S3 scenes at 1 and 2
# TBB threads, measured back to back in one invocation (compare ratios, not absolute numbers).
#   bench/run_scenes.sh [build/engine/thicket] [scenes...] [-- thicket run options]
# e.g. implicit springs at twice the step (bench/README.md, "fifth pass"):
#   bench/run_scenes.sh build/engine/thicket bench/scenes/s2_steady.toml -- \
#     --set 'contact.springs="implicit"' --set run.disp_max=2e-3 --set run.strain_end=0.03
set -euo pipefail
bin=${1:-build/engine/thicket}
shift || true
scenes=()
while (($#)) && [[ $1 != -- ]]; do scenes+=("$1"); shift; done
[[ ${1:-} == -- ]] && shift
extra=("$@")
((${#scenes[@]})) || scenes=(bench/scenes/s2.toml bench/scenes/s3.toml)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-10s %7s %10s %14s %14s %12s\n' scene threads strain steps/strain s/strain s/step
for scene in "${scenes[@]}"; do
  for t in 1 2; do
    name=$(basename "$scene" .toml)
    "$bin" run "$scene" --out "$work/$name-$t" --threads "$t" "${extra[@]}" >"$work/$name-$t.log" 2>&1 || true
    /usr/bin/python3 - "$work/$name-$t/summary.json" "$name" "$t" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
strain, steps, wall = s["strain"], s["steps"], s["wall_seconds"]
print(f"{sys.argv[2]:<10} {sys.argv[3]:>7} {strain:>10.3g} {steps / strain:>14.0f} {wall / strain:>14.1f} "
      f"{wall / max(steps, 1):>12.4f}  ({s['status']})")
PY
  done
done
