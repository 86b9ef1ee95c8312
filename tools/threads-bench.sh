#!/bin/bash
# Wall time of `materia run` at 1 and 2 threads under OpenMP's passive wait policy and libgomp's
# default, on an idle machine and beside one busy process (docs/performance.md, "Threads and the
# wait policy"). Usage: tools/threads-bench.sh [BUILD_DIR] (default build/release); about 2 minutes.
set -u
M=${1:-build/release}/materia
S=examples/04_dam_break/scene.toml
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"; [ -n "${LOAD:-}" ] && kill "$LOAD" 2>/dev/null' EXIT
run() {  # load policy threads cell_size steps
  local envs=""
  [ "$2" = passive ] && envs="OMP_WAIT_POLICY=passive"
  [ "$2" = default ] && envs="GOMP_SPINCOUNT=300000"  # libgomp's default spin count, set to skip materia's choice
  local t
  t=$({ /usr/bin/time -f %e env $envs "$M" run "$S" --output "$OUT/r" --overwrite --quiet --steps "$5" \
        --threads "$3" --set grid.cell_size="$4" >/dev/null; } 2>&1 | tail -1)
  local np
  np=$(grep -o '"particles": [0-9]*' "$OUT/r/run.json" | head -1 | grep -o '[0-9]*$')
  printf '%-10s %-8s %8s particles %d thread(s) %4s steps: %6s s\n' "$1" "$2" "$np" "$3" "$5" "$t"
}
for load in idle busy; do
  LOAD=""
  if [ $load = busy ]; then yes >/dev/null & LOAD=$!; fi
  for h in 0.0025 0.00125 0.000625; do
    for pol in passive default; do
      for t in 1 2; do
        [ $t = 1 ] && [ $pol = default ] && continue
        run $load $pol $t $h 200
      done
    done
  done
  [ -n "$LOAD" ] && kill "$LOAD" && LOAD=""
done
