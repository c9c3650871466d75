#!/usr/bin/env bash
# scale.sh TAXIS...: a step's time and the bytes an agent through the
# command at large agent counts, for each build given (e.g. main's and a
# branch's), alternated run by run. For each N in NS (default "1000000
# 10000000"), bench/scale.yaml with agents.count=N, agents.mass=1/N, runs
# of S1 and S2 steps (STEPS_N="S1 S2", default "3 13" at 10^6 and "2 5"
# otherwise), REPS times (default 3). A step is the median over the
# repetitions of (t(S2) - t(S1)) / (S2 - S1), so that the start (drawing
# the positions, the preparing zone pass) and the end-of-run checkpoint
# cancel; peak RSS is the S2 runs' largest (/usr/bin/time). ENV is set for
# every run; ARGS are more `taxis run` arguments (e.g. "--set
# time.dt=5e-5" at 10^6, 4e-6 at 10^7, for a Courant number below 1: with
# the scene's 1e-3 most agents move a clamped h every step). The runs go
# in TMPDIR: one on a RAM file system (TMPDIR=/dev/shm) keeps the write of
# the end-of-run checkpoint (720 MB at 10^7) out of the differences. The
# first steps differ from build to build in how the thread controller
# starts, so S1 is best past them (5). The load average before and after
# each N is printed beside its rows.
set -u
[ $# -ge 1 ] || { echo "usage: scale.sh TAXIS..." >&2; exit 2; }
REPS=${REPS:-3}
NS=${NS:-"1000000 10000000"}
ARGS=${ARGS:-}
ENV=${ENV:-}
SCENE=$(cd "$(dirname "$0")" && pwd)/scale.yaml
T=$(mktemp -d "${TMPDIR:-/tmp}/taxis-scale.XXXXXX")
trap 'rm -rf "$T"' EXIT
steps_for() {
  local v
  v=$(printenv "STEPS_$1")
  [ -n "$v" ] && echo "$v" && return
  case $1 in 1000000) echo "3 13" ;; *) echo "2 5" ;; esac
}

# TAXIS N STEPS: "seconds peak-KiB" of one run
one() {
  local exe=$1 n=$2 s=$3
  rm -rf "$T/run"
  env $ENV /usr/bin/time -f '%e %M' -o "$T/time" "$exe" run "$SCENE" --out "$T/run" --force --quiet \
    --set agents.count="$n" --set agents.mass="$(awk "BEGIN { print 1 / $n }")" --set time.steps="$s" \
    $ARGS > /dev/null 2> "$T/err" \
    || { echo "scale.sh: $exe, $n agents, $s steps: failed: $(head -c 300 "$T/err")" >&2 && : > "$T/failed"; }
  tail -1 "$T/time"
}
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }

printf '%-9s %-34s %12s %12s %10s %12s\n' N build "s a step" "peak MB" "B/agent" "runs"
for n in $NS; do
  read -r s1 s2 <<< "$(steps_for "$n")"
  declare -A step=() peak=()
  load0=$(cut -d' ' -f1-3 /proc/loadavg)
  for _ in $(seq 1 "$REPS"); do
    for exe in "$@"; do
      read -r t1 _ <<< "$(one "$exe" "$n" "$s1")"
      read -r t2 k2 <<< "$(one "$exe" "$n" "$s2")"
      step[$exe]+="$(awk "BEGIN { print ($t2 - $t1) / ($s2 - $s1) }") "
      [ "${peak[$exe]:-0}" -ge "$k2" ] || peak[$exe]=$k2
    done
  done
  for exe in "$@"; do
    printf '%-9s %-34s %12.3f %12.0f %10.0f %12s\n' "$n" "$(echo "$exe" | tail -c 35)" \
      "$(echo "${step[$exe]}" | median)" "$(awk "BEGIN { print ${peak[$exe]} * 1024 / 1e6 }")" \
      "$(awk "BEGIN { print ${peak[$exe]} * 1024 / $n }")" "$s1,$s2 steps"
  done
  echo "          (load average $load0 before, $(cut -d' ' -f1-3 /proc/loadavg) after; steps: ${step[*]})"
  unset step peak
done
echo "($(nproc) cores, $REPS alternated repetitions, medians; ENV '${ENV}')"
if [ -e "$T/failed" ]; then echo "scale.sh: a run failed: these figures are not valid" >&2; exit 1; fi
