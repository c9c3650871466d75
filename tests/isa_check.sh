#!/usr/bin/env bash
# isa_check.sh TAXIS: every tuned loop gives the bytes of its plain
# reference (src/model/isa.h). Runs the same scenes with TAXIS_ISA=plain,
# avx2 and avx512 -- each that this CPU has -- and compares every dump,
# series and frame with the plain run's, byte for byte. The scenes go
# through each tuned path: the zone search (split, keep_zone, scan), the
# density sums and the chemotactic list of the cubic kernel, the other
# kernels, both gradient forms and walls, detection's id sort, the CPU link
# and disc rasters (both window widths) and the CPU composite.
set -u
TAXIS=$1
T=$(mktemp -d "${TMPDIR:-/tmp}/taxis-isa.XXXXXX")
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

cat > "$T/a.yaml" <<'YAML'
agents:
  count: 3000
  mass: 3.3e-4
  h_min: 0.03
detection:
  enabled: true
  learn_after: 4
time:
  steps: 12
  cfl_action: clamp
render:
  width: 200
  height: 200
  every: 4
  particle_radius: 0.003
output:
  dump_every: 6
video:
  enabled: false
figure:
  plots: false
YAML

levels=plain
grep -qw avx2 /proc/cpuinfo && levels="$levels avx2"
grep -qw avx512f /proc/cpuinfo && grep -qw avx512bw /proc/cpuinfo && grep -qw avx512vl /proc/cpuinfo &&
  grep -qw avx512dq /proc/cpuinfo && grep -qw avx512cd /proc/cpuinfo && levels="$levels avx512"
echo "isa_check: comparing $levels"

# case NAME SETTINGS...
run_case() {
  local name=$1
  shift
  for v in $levels; do
    TAXIS_ISA=$v "$TAXIS" run "$T/a.yaml" --out "$T/$name-$v" --quiet --threads 2 "$@" ||
      fail "$name: TAXIS_ISA=$v run failed"
  done
  local n=0
  for v in $levels; do
    [ "$v" = plain ] && continue
    while read -r f; do
      n=$((n + 1))
      cmp -s "$T/$name-plain/$f" "$T/$name-$v/$f" || fail "$name: $f differs between plain and $v"
    done < <(cd "$T/$name-plain" && find . -type f \( -name '*.csv' -o -name '*.png' \) | sort)
  done
  echo "isa_check: $name: $n files compared"
}

run_case cubic
run_case wide --set agents.h_min=0.12 --set render.particle_radius=0.012 --set render.link_width=3
run_case walls --set domain.boundary=reflect --set signal.scheme=pde --set signal.gradient=difference \
  --set detection.zone_rule=min --set detection.threshold_count=zone
run_case kernels --set agents.kernel=wendland --set agents.diffusion_kernel=spiky \
  --set render.layers=density,links,particles,overlays --set render.particle_color=density
run_case reading --set detection.similarity=zone --set detection.pairs=similar --set agents.h_min=0.06
run_case tiny --set agents.h_min=0 --set signal.patches=8 --set agents.count=2500

if [ $fails -eq 0 ]; then rm -rf "$T"; echo "isa_check: ok"; exit 0; fi
echo "isa_check: $fails failures (kept $T)" >&2
exit 1
