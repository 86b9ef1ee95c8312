#!/usr/bin/env bash
# Run every example and verification scene for a few steps and print one checksum line per output
# file, so that two builds can be compared byte for byte:
#   tools/snapshot-outputs.sh build/release/materia > before.txt   (then after a change)
#   diff before.txt after.txt
# Usage: snapshot-outputs.sh MATERIA [STEPS] [THREADS...]   (default 30 steps, threads 1 and 2)
set -euo pipefail
materia=$(realpath "$1"); steps=${2:-30}; shift $(( $# > 1 ? 2 : 1 )) || true
threads=("$@"); [ ${#threads[@]} -eq 0 ] && threads=(1 2)
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for scene in "$root"/examples/*/scene.toml "$root"/verification/*/scene.toml; do
  name=$(basename "$(dirname "$scene")")
  for t in "${threads[@]}"; do
    out="$work/$name-$t"
    # Every 5 steps a frame, so that intermediate states are compared too.
    if ! OMP_NUM_THREADS=$t "$materia" run "$scene" --output "$out" --quiet --steps "$steps" --threads "$t" \
        >/dev/null 2>"$work/err"; then
      echo "$name t=$t FAILED: $(head -c 200 "$work/err")"; continue
    fi
    (cd "$out" && find . -type f ! -name run.json ! -name log.txt | sort | while read -r f; do
      echo "$name t=$t $f $(md5sum < "$f" | cut -c1-16)"; done)
  done
done
