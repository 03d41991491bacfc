#!/bin/sh
# Every kernels/ header compiles on its own with only Eigen and kernels/ itself on the include path, so a
# kernel cannot reach into engine/ (or anything else) by accident.
# usage: check_kernels_alone.sh CXX EIGEN_INCLUDE_DIR REPOSITORY_ROOT
set -eu
cxx=$1 eigen=$2 root=$3
alone=$(mktemp -d)
trap 'rm -rf "$alone"' EXIT
ln -s "$root/kernels" "$alone/kernels"
count=0
for h in "$root"/kernels/*.h; do
  name=$(basename "$h")
  printf '#include "kernels/%s"\nint main() { return 0; }\n' "$name" > "$alone/main.cpp"
  if ! "$cxx" -std=c++17 -fsyntax-only -Wall -I"$alone" -I"$eigen" "$alone/main.cpp"; then
    echo "kernels/$name does not compile with only Eigen on the include path"
    exit 1
  fi
  count=$((count + 1))
done
[ "$count" -gt 0 ] || { echo "no kernels headers found under $root/kernels"; exit 1; }
echo "$count kernels headers compile alone"
