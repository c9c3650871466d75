#!/usr/bin/env bash
# bench/sweep.sh [BUILD_DIR]: the throughput of `taxis sweep` against the
# shell loop a user writes without it, on this machine's cores.
#
# RUNS runs (default 16) of the paper's Fig. 3 d-f scene without rendering,
# one seed a run, timed as:
#   loop     for s in seeds; do taxis run ...; done   (OpenMP's default threads)
#   one      the same loop with --threads 1: the sum of one-thread run times
#   sweep    taxis sweep (--jobs = the cores, one thread a run)
#   two      two such sweeps at once (into different folders)
#   mpi      mpirun -np CORES taxis sweep (when mpirun is there)
# REPS repetitions (default 3), the order rotated each time so that a
# change in the machine's load does not fall on one variant; medians.
# Figures: sweep speed-up = loop / sweep (target >= 1.3), efficiency =
# (one / cores) / sweep (target >= 0.9), two at once / two one after the
# other = two / (2 sweep) (target <= 1), mpi / sweep (target <= 1.1).
set -euo pipefail
B=${1:-build}
TAXIS=$(cd "$B" && pwd)/taxis
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RUNS=${RUNS:-16}
REPS=${REPS:-3}
CORES=$(nproc)
T=$(mktemp -d "${TMPDIR:-/tmp}/taxis-bench-sweep.XXXXXX")
trap 'rm -rf "$T"' EXIT
SCENE=$ROOT/scenes/paper/fig3-def.yaml
NR="--set render.enabled=false --set video.enabled=false --set output.dump_every=0 --set figure.plots=false --quiet"
cat > "$T/bench.yaml" <<YAML
scene: $SCENE
set:
  render.enabled: false
  video.enabled: false
  output.dump_every: 0
  figure.plots: false
seeds: $RUNS
YAML

now() { date +%s.%N; }
# each variant prints its wall seconds
v_loop() {
  local t0; t0=$(now)
  for s in $(seq 1 "$RUNS"); do "$TAXIS" run "$SCENE" --out "$T/loop/$s" --set time.seed=$s $NR; done
  awk -v a="$(now)" -v b="$t0" 'BEGIN { printf "%.3f", a - b }'
}
v_one() {
  local t0; t0=$(now)
  for s in $(seq 1 "$RUNS"); do "$TAXIS" run "$SCENE" --out "$T/one/$s" --set time.seed=$s $NR --threads 1; done
  awk -v a="$(now)" -v b="$t0" 'BEGIN { printf "%.3f", a - b }'
}
v_sweep() {
  local t0; t0=$(now)
  "$TAXIS" sweep "$T/bench.yaml" --out "$T/sweep" --quiet
  awk -v a="$(now)" -v b="$t0" 'BEGIN { printf "%.3f", a - b }'
}
v_two() {
  local t0; t0=$(now)
  "$TAXIS" sweep "$T/bench.yaml" --out "$T/two-a" --quiet &
  "$TAXIS" sweep "$T/bench.yaml" --out "$T/two-b" --quiet &
  wait
  awk -v a="$(now)" -v b="$t0" 'BEGIN { printf "%.3f", a - b }'
}
v_mpi() {
  local t0; t0=$(now)
  local root=""
  [ "$(id -u)" = 0 ] && root=--allow-run-as-root
  mpirun $root -np "$CORES" "$TAXIS" sweep "$T/bench.yaml" --out "$T/mpi" --quiet > "$T/mpi.log" 2>&1
  awk -v a="$(now)" -v b="$t0" 'BEGIN { printf "%.3f", a - b }'
}
variants=(loop one sweep two)
command -v mpirun > /dev/null && variants+=(mpi)
declare -A times
echo "# bench/sweep.sh: $RUNS runs of fig3-def (2500 agents, 300 steps, no rendering), $CORES cores, $REPS repetitions"
echo "# load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"
for rep in $(seq 1 "$REPS"); do
  n=${#variants[@]}
  for k in $(seq 0 $((n - 1))); do
    v=${variants[$(((k + rep - 1) % n))]}
    rm -rf "$T/loop" "$T/one" "$T/sweep" "$T/two-a" "$T/two-b" "$T/mpi"
    t=$(v_$v)
    times[$v]="${times[$v]:-} $t"
    printf '%-6s rep %d  %8.2f s\n' "$v" "$rep" "$t"
  done
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }
for v in "${variants[@]}"; do declare "m_$v=$(echo "${times[$v]}" | median)"; done
echo "# medians (s): loop $m_loop, one-thread sum $m_one, sweep $m_sweep, two sweeps at once $m_two${m_mpi:+, mpirun -np $CORES $m_mpi}"
awk -v l="$m_loop" -v o="$m_one" -v s="$m_sweep" -v t="$m_two" -v c="$CORES" -v r="$RUNS" 'BEGIN {
  printf "sweep vs loop: %.2fx the throughput (target >= 1.3)\n", l / s
  printf "sweep vs ideal (one-thread sum / %d cores): %.0f%% (target >= 90%%)\n", c, 100 * (o / c) / s
  printf "two sweeps at once vs one after the other: %.2f (target <= 1)\n", t / (2 * s)
  printf "runs per minute: loop %.1f, sweep %.1f\n", 60 * r / l, 60 * r / s
}'
[ -n "${m_mpi:-}" ] && awk -v m="$m_mpi" -v s="$m_sweep" 'BEGIN { printf "mpirun vs --jobs: %.2f (target <= 1.1)\n", m / s }'
echo "# load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
