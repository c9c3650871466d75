#!/usr/bin/env bash
# startup.sh BASE NEW [REPS]: start-up of two builds' `taxis`, in
# milliseconds (medians of REPS, default 11, the two alternated run by run):
#   info     taxis info scenes/default.yaml
#   help     taxis --help
#   run      a 10-agent, 1-step run without frames (render.enabled: false)
# and the shared libraries each loads for `info` (ldd). The load average is
# printed with the table: on a shared machine compare the ratio, not the
# milliseconds.
set -u
base=${1:?base taxis}; new=${2:?new taxis}; reps=${3:-11}
src=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d "${TMPDIR:-/tmp}/taxis-startup.XXXXXX")
trap 'rm -rf "$T"' EXIT
ms() { # command...: its wall time in ms
  local t0=$EPOCHREALTIME
  "$@" > /dev/null 2>&1 || echo "startup.sh: failed: $*" >&2
  local t1=$EPOCHREALTIME
  awk "BEGIN { printf \"%.2f\", ($t1 - $t0) * 1000 }"
}
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
declare -A t
load0=$(cut -d' ' -f1-3 /proc/loadavg)
for r in $(seq 1 "$reps"); do
  for w in base new; do
    exe=${!w}
    t[$w,info]+="$(ms "$exe" info "$src/scenes/default.yaml") "
    t[$w,help]+="$(ms "$exe" --help) "
    t[$w,run]+="$(ms "$exe" run "$src/scenes/default.yaml" --out "$T/$w" --force --quiet --set agents.count=10 \
                  --set time.steps=1 --set render.enabled=false --set figure.steps=0) "
  done
done
printf '%-8s %10s %10s %8s\n' "command" "base ms" "new ms" "new/base"
for c in info help run; do
  b=$(echo "${t[base,$c]}" | median); n=$(echo "${t[new,$c]}" | median)
  printf '%-8s %10.1f %10.1f %8.2f\n' "$c" "$b" "$n" "$(awk "BEGIN { print $n / $b }")"
done
echo "shared libraries loaded: base $(ldd "$base" | wc -l), new $(ldd "$new" | wc -l)"
echo "($(nproc) cores, load average $load0 before, $(cut -d' ' -f1-3 /proc/loadavg) after, $reps alternated repetitions, medians)"
