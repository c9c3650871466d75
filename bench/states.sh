#!/usr/bin/env bash
# states.sh TAXIS [OUT]: the real runs' states the core is benchmarked on
# (`taxis_bench checkpoint OUT/NAME T [STEPS]`), each a run folder with its
# checkpoint, under OUT (default build/states):
#   collapsing-1e5  bench/collapsing.yaml after 300 steps: 10^5 agents
#                   whose groups collapse (bench/peer_numpy.py's start)
#   discs-fig5      scenes/paper/fig5-learn.yaml after 300 steps: the
#                   paper's flat discs, with detection and learning
# A checkpoint is tied to the build that wrote it: make the states with the
# taxis of the taxis_bench that reads them.
set -eu
TAXIS=${1:?usage: states.sh TAXIS [OUT]}
OUT=${2:-build/states}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$OUT"
"$TAXIS" run "$ROOT/bench/collapsing.yaml" --out "$OUT/collapsing-1e5" --force --quiet
"$TAXIS" run "$ROOT/scenes/paper/fig5-learn.yaml" --out "$OUT/discs-fig5" --force --quiet \
  --set render.enabled=false --set figure.steps=0 --set time.steps=300
for d in collapsing-1e5 discs-fig5; do echo "$OUT/$d: step $(tail -1 "$OUT/$d/series.csv" | cut -d, -f1)"; done
