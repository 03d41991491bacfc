#!/usr/bin/env bash
# Runs every case of tests/bad_input/cases.txt (thicket run, or the subcommand a case names first): the exit status must match, stderr must contain the words,
# and a failed run must leave no output directory behind.
set -u
bin=$1
dir=$(cd "$(dirname "$0")/bad_input" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pass=0 fail=0
while IFS='|' read -r name args status words; do
  [[ -z "$name" || "$name" == \#* ]] && continue
  out="$work/$name"
  extra=(--out "$out")
  [[ "$args" == *--out* || "$args" == *--resume* || "$args" == *--collect* ]] && extra=()
  command=run  # cases name their subcommand when it is not run
  case "$args" in sweep\ * | fit\ * | rigidity\ *) command=${args%% *}; args=${args#* } ;; esac
  [[ $command == rigidity ]] && extra=()
  # shellcheck disable=SC2086
  (cd "$dir" && "$bin" $command $args "${extra[@]}" >"$work/$name.stdout" 2>"$work/$name.stderr")
  got=$?
  if [[ $got -ne $status ]]; then
    echo "FAIL $name: exit $got, expected $status"; cat "$work/$name.stderr"; fail=$((fail + 1)); continue
  fi
  if ! grep -qF -- "$words" "$work/$name.stderr"; then
    echo "FAIL $name: message lacks '$words':"; cat "$work/$name.stderr"; fail=$((fail + 1)); continue
  fi
  if [[ "$name" == earlier_run_kept ]] && ! grep -q "only checks" "$dir/earlier_run/rheo.h5"; then
    echo "FAIL $name: the earlier run was overwritten"; fail=$((fail + 1)); continue
  fi
  if [[ -e "$out" ]]; then
    echo "FAIL $name: left an output directory behind"; fail=$((fail + 1)); continue
  fi
  pass=$((pass + 1))
done <"$dir/cases.txt"
echo "bad input: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
