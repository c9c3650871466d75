#!/usr/bin/env bash
# vtk_test.sh TAXIS PYTHON: a small run with output.format [csv, vtk], its
# VTK files read back with VTK's Python readers (vtk_readback.py) equal to
# its CSV dumps to the bit; then a run with [vtk] alone writes no CSV dump;
# then a run with differentiation, whose type array is read back too.
set -u
TAXIS=$1
PY=$2
HERE=$(cd "$(dirname "$0")" && pwd)
T=$(mktemp -d "${TMPDIR:-/tmp}/taxis-vtk.XXXXXX")
trap 'rm -rf "$T"' EXIT
cat > "$T/s.yaml" <<'YAML'
domain:
  boundary: reflect
agents:
  count: 400
  mass: 0.0025
  h_min: 0.07
signal:
  patches: 30
detection:
  enabled: true
  learn_after: 4
time:
  steps: 24
  cfl_action: clamp
render:
  enabled: false
output:
  dump_every: 8
  format: [csv, vtk]
YAML
"$TAXIS" run "$T/s.yaml" --out "$T/run" --quiet || { echo "FAIL: run"; exit 1; }
"$PY" "$HERE/vtk_readback.py" "$T/run" || exit 1
"$TAXIS" run "$T/s.yaml" --out "$T/vtk" --quiet --set output.format=vtk || { echo "FAIL: vtk run"; exit 1; }
if ls "$T/vtk/particles/"*.csv > /dev/null 2>&1 || [ -e "$T/vtk/links" ]; then
  echo "FAIL: output.format = [vtk] wrote CSV dumps"; exit 1
fi
cmp "$T/run/particles/000024.vtu" "$T/vtk/particles/000024.vtu" || { echo "FAIL: .vtu differs"; exit 1; }
# differentiation after 8 steps: the type array equals the CSV's type column,
# and some agents are of type 1 by step 24
"$TAXIS" run "$T/s.yaml" --out "$T/diff" --quiet --set differentiation.enabled=true \
  --set differentiation.after=8 || { echo "FAIL: differentiated run"; exit 1; }
"$PY" "$HERE/vtk_readback.py" "$T/diff" || exit 1
typed=$(awk -F, 'NR > 1 && $NF == 1' "$T/diff/particles/000024.csv" | wc -l)
[ "$typed" -gt 0 ] || { echo "FAIL: no differentiated agent at step 24"; exit 1; }
echo "vtk_test: ok"
