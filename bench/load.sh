#!/usr/bin/env bash
# load.sh [TAXIS [SCENE]]: how a run holds up on a shared node. Times, in
# seconds (medians of REPS, default 3):
#   solo     one run alone
#   two      two runs started together, until both end, against two solo
#            runs one after the other (the ratio: <= 1.15 is graceful)
#   beside   one run with a busy loop on another process, against solo
#            (speed kept: solo / beside, >= 0.45 is graceful)
# Each configuration in ENVS (default: as built, then OMP_WAIT_POLICY=ACTIVE
# to see what spinning costs) is measured in turn, alternated over REPS.
# The run: scenes/default.yaml (2500 agents with detection, 300 steps,
# 512x512 frames and the movie) unless SCENE is given; extra `taxis run` arguments in ARGS.
set -u
TAXIS=${1:-build/taxis}
SCENE=${2:-}
REPS=${REPS:-3}
ARGS=${ARGS:-}
T=$(mktemp -d "${TMPDIR:-/tmp}/taxis-load.XXXXXX")
trap 'rm -rf "$T"' EXIT
[ -n "$SCENE" ] || SCENE=$(cd "$(dirname "$0")/.." && pwd)/scenes/default.yaml
IFS=';' read -r -a ENVS <<< "${ENVS:-as built;OMP_WAIT_POLICY=ACTIVE}"

now() { date +%s.%N; }
one() {  # one run in env $1, output dir $2
  if [ "$1" = "as built" ]; then "$TAXIS" run "$SCENE" --out "$2" --quiet $ARGS > /dev/null 2>&1
  else env $1 "$TAXIS" run "$SCENE" --out "$2" --quiet $ARGS > /dev/null 2>&1; fi
  local rc=$?
  [ $rc = 0 ] || { echo "load.sh: run failed ($rc)" >&2; : > "$T/failed"; }
  rm -rf "$2"
}
median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

declare -A solo two beside
for r in $(seq 1 "$REPS"); do
  for e in "${ENVS[@]}"; do
    t0=$(now); one "$e" "$T/s"; t1=$(now)
    solo[$e]+="$(awk "BEGIN { print $t1 - $t0 }") "
    t0=$(now); one "$e" "$T/a" & one "$e" "$T/b" & wait; t1=$(now)
    two[$e]+="$(awk "BEGIN { print $t1 - $t0 }") "
    sh -c 'while :; do :; done' & busy=$!
    t0=$(now); one "$e" "$T/c"; t1=$(now)
    kill $busy; wait $busy 2> /dev/null
    beside[$e]+="$(awk "BEGIN { print $t1 - $t0 }") "
  done
done
printf '%-28s %8s %8s %8s %12s %12s\n' "configuration" "solo s" "two s" "beside s" "two/(2 solo)" "solo/beside"
for e in "${ENVS[@]}"; do
  s=$(echo ${solo[$e]} | tr ' ' '\n' | median)
  w=$(echo ${two[$e]} | tr ' ' '\n' | median)
  b=$(echo ${beside[$e]} | tr ' ' '\n' | median)
  printf '%-28s %8.2f %8.2f %8.2f %12.2f %12.2f\n' "$e" "$s" "$w" "$b" "$(awk "BEGIN { print $w / (2 * $s) }")" \
         "$(awk "BEGIN { print $s / $b }")"
done
echo "($(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg), $REPS repetitions, medians)"
if [ -e "$T/failed" ]; then echo "load.sh: a run failed: these figures are not valid" >&2; exit 1; fi
