#!/usr/bin/env bash
# load.sh TAXIS...: how a run holds up on a shared node, for each build
# given (e.g. main's and a branch's), alternated run by run. For each agent
# count in NS (default "2500 10000 100000"), the default scene without
# frames (agents.count=N, agents.mass=1/N, agents.h_min=0.12 sqrt(2500/N)
# so that a zone holds as many agents as the scene's at every N, time.steps
# from STEPS_N, the default 300 / 60 / 20; time.cfl_action=clamp, as the
# larger counts pass the Courant limit within a few steps), times in
# seconds, medians of REPS (default 3):
#   solo     one run alone (the build's default thread count)
#   one      the same with --threads 1           (default / one: <= 1.05)
#   busy1    beside one busy loop                (busy1 / solo: <= 1.6)
#   busy2    beside two busy loops               (busy2 / solo: <= 2.6)
#   two      two runs started together, until both end (two / solo: the
#            cost of sharing the node with a copy of oneself; 2 cores: ~1)
# ENV (e.g. "OMP_WAIT_POLICY=ACTIVE" or "TAXIS_ADAPT=off") is set for
# every run; ARGS are more `taxis run` arguments. The load average before
# and after each agent count is printed beside its rows.
set -u
[ $# -ge 1 ] || { echo "usage: load.sh TAXIS..." >&2; exit 2; }
REPS=${REPS:-3}
NS=${NS:-"2500 10000 100000"}
ARGS=${ARGS:-}
ENV=${ENV:-}
SCENE=$(cd "$(dirname "$0")/.." && pwd)/scenes/default.yaml
T=$(mktemp -d "${TMPDIR:-/tmp}/taxis-load.XXXXXX")
busy=()
stop_busy() { for p in "${busy[@]}"; do kill "$p" 2> /dev/null; wait "$p" 2> /dev/null; done; busy=(); }
trap 'stop_busy; rm -rf "$T"' EXIT
steps_for() { case $1 in 2500) echo "${STEPS_2500:-300}" ;; 10000) echo "${STEPS_10000:-60}" ;;
  100000) echo "${STEPS_100000:-20}" ;; *) echo 20 ;; esac; }

one() { # TAXIS N OUT [more args]: one run
  local exe=$1 n=$2 out=$3
  shift 3
  env $ENV "$exe" run "$SCENE" --out "$out" --force --quiet --set render.enabled=false --set figure.steps=0 \
    --set time.cfl_action=clamp \
    --set agents.count="$n" --set agents.mass="$(awk "BEGIN { print 1 / $n }")" \
    --set agents.h_min="$(awk "BEGIN { print 0.12 * sqrt(2500 / $n) }")" \
    --set time.steps="$(steps_for "$n")" $ARGS "$@" > /dev/null 2> "$out.err"
  local rc=$?
  [ $rc = 0 ] || { echo "load.sh: $exe, $n agents: run failed ($rc): $(head -c 300 "$out.err")" >&2; : > "$T/failed"; }
  rm -rf "$out" "$out.err"
}
timed() { local t0=$EPOCHREALTIME; "$@"; local t1=$EPOCHREALTIME; awk "BEGIN { print $t1 - $t0 }"; }
both() { one "$1" "$2" "$T/a" & one "$1" "$2" "$T/b"; wait; }
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

printf '%-7s %-34s %7s %7s %7s %7s %7s %9s %8s %8s %8s\n' N build "solo s" "one s" "busy1 s" "busy2 s" "two s" \
  "solo/one" "busy1/s" "busy2/s" "two/s"
declare -A m
for n in $NS; do
  declare -A t=()
  load0=$(cut -d' ' -f1-3 /proc/loadavg)
  for r in $(seq 1 "$REPS"); do
    for exe in "$@"; do
      t[$exe,solo]+="$(timed one "$exe" "$n" "$T/s") "
      t[$exe,one]+="$(timed one "$exe" "$n" "$T/o" --threads 1) "
      for k in 1 2; do
        for _ in $(seq 1 $k); do sh -c 'while :; do :; done' & busy+=($!); done
        t[$exe,busy$k]+="$(timed one "$exe" "$n" "$T/c") "
        stop_busy
      done
      t[$exe,two]+="$(timed both "$exe" "$n") "
    done
  done
  for exe in "$@"; do
    for c in solo one busy1 busy2 two; do m[$c]=$(echo "${t[$exe,$c]}" | median); done
    printf '%-7s %-34s %7.2f %7.2f %7.2f %7.2f %7.2f %9.2f %8.2f %8.2f %8.2f\n' "$n" "$(echo "$exe" | tail -c 35)" "${m[solo]}" \
      "${m[one]}" "${m[busy1]}" "${m[busy2]}" "${m[two]}" "$(awk "BEGIN { print ${m[solo]} / ${m[one]} }")" \
      "$(awk "BEGIN { print ${m[busy1]} / ${m[solo]} }")" "$(awk "BEGIN { print ${m[busy2]} / ${m[solo]} }")" \
      "$(awk "BEGIN { print ${m[two]} / ${m[solo]} }")"
  done
  echo "        (load average $load0 before, $(cut -d' ' -f1-3 /proc/loadavg) after; $(steps_for "$n") steps)"
  unset t
done
echo "($(nproc) cores, $REPS alternated repetitions, medians; ENV '${ENV}')"
if [ -e "$T/failed" ]; then echo "load.sh: a run failed: these figures are not valid" >&2; exit 1; fi
