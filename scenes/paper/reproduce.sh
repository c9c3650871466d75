#!/usr/bin/env bash
# reproduce.sh [--quick] [OUTDIR]: regenerate every figure and table of
# scenes/paper/README.md into OUTDIR (default out/paper):
#   OUTDIR/runs/NAME/       one `taxis run` folder a run
#   OUTDIR/tables/*.txt     what analyze.py measured, one file a table
#   OUTDIR/figures/*        the montages (PDF, and PNG as in the README)
#   OUTDIR/sweep-da/        the Da sweep (results.csv, sweep.png)
# --quick: seed 1 and 100 patches only, a tenth of the 1000-step runs and a
# fifth of the 300-step ones (snapshot and dump steps scaled alike), the
# sweep cut to 60 steps: every command of the full script runs, in a few
# minutes, but the numbers are not the README's.
# TAXIS names the command (default: build/taxis of this clone); JOBS the
# runs of the sweep at a time (default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
T=$(realpath "${TAXIS:-$here/../../build/taxis}")
A="python3 $here/analyze.py"
quick=0
if [ "${1-}" = --quick ]; then
  quick=1
  shift
fi
case "${1-}" in -*) echo "usage: reproduce.sh [--quick] [OUTDIR]" >&2; exit 2 ;; esac
out=${1:-out/paper}
[ -x "$T" ] || { echo "reproduce.sh: no taxis at $T (build it, or set TAXIS)" >&2; exit 2; }
mkdir -p "$out/runs" "$out/tables" "$out/figures"
cd "$out" # the tables name the runs as runs/NAME
out=.
R=runs

# Every run: one thread (the numbers do not depend on it, the load does),
# no movie, a frame only at the end (the montage's panels are drawn from
# their own snapshots).
common=(--threads 1 --quiet --force --set video.enabled=false --set render.every=100000)
if [ $quick -eq 1 ]; then
  long=(--set time.steps=100 --set output.dump_every=10 --set figure.steps=10,50,100)
  short=(--set time.steps=60 --set output.dump_every=10 --set figure.steps=10,20,60)
  f5=(--set time.steps=60 --set output.dump_every=10 --set figure.steps=10,20,40,60)
  fig2=(--set time.steps=100 --set output.dump_every=10 --set figure.steps=0,20,100)
  at_long=10,50,100
  at_short=10,20,60
  at_f5=10,20,40,60
  patches=(100)
  seeds=(1)
  more_seeds=()
  hmins=(0.12)
else
  long=()
  short=()
  f5=()
  fig2=()
  at_long=100,500,1000
  at_short=50,100,300
  at_f5=50,100,200,300
  patches=(33 50 100)
  seeds=(1 2 3)
  more_seeds=(2 3)
  hmins=(0.12 0.06 0)
fi
S=$here
run() { # NAME SCENE ARGS...: taxis run SCENE into runs/NAME
  local name=$1 scene=$2
  shift 2
  echo "reproduce: $name" >&2
  "$T" run "$S/$scene" --out "$R/$name" "${common[@]}" "$@"
}

# ---- 1. Signal scheme and patch resolution (Fig. 3 a-c, 1-3; h_min = 0) ----
names=()
for P in "${patches[@]}"; do
  for scheme in netlogo pde; do
    run "abc_${scheme}_P${P}_s1" fig3-abc.yaml --set signal.patches=$P --set signal.scheme=$scheme "${long[@]}"
    run "123_${scheme}_P${P}_s1" fig3-123.yaml --set signal.patches=$P --set signal.scheme=$scheme "${long[@]}"
    names+=("$R/abc_${scheme}_P${P}_s1" "$R/123_${scheme}_P${P}_s1")
  done
done
for s in "${more_seeds[@]}"; do
  run "abc_netlogo_P100_s$s" fig3-abc.yaml --set time.seed=$s "${long[@]}"
  run "123_netlogo_P100_s$s" fig3-123.yaml --set time.seed=$s "${long[@]}"
  names+=("$R/abc_netlogo_P100_s$s" "$R/123_netlogo_P100_s$s")
done
# the CFL actions and the gradient form at h_min = 0
run abc_clamp fig3-abc.yaml --set time.cfl_action=clamp "${long[@]}" || true # stops when agents pile up
run abc_diff_warn fig3-abc.yaml --set signal.gradient=difference "${long[@]}"
run abc_diff_clamp fig3-abc.yaml --set signal.gradient=difference --set time.cfl_action=clamp "${long[@]}"
$A summary "${names[@]}" "$R/abc_diff_warn" "$R/abc_diff_clamp" --steps $at_long > "$out/tables/1-scheme.txt"
"$T" figure "$out/figures/fig3-abc-123.pdf" "$R/abc_netlogo_P100_s1" "$R/123_netlogo_P100_s1"

# ---- 2. h_min: which reading (Fig. 3 d-f, 4-6) ----------------------------
names=()
for h in "${hmins[@]}"; do
  for s in "${seeds[@]}"; do
    [ "$h" = 0.12 ] || [ "$s" = 1 ] || continue # the other readings: seed 1
    run "def_h${h}_s$s" fig3-def.yaml --set agents.h_min=$h --set time.seed=$s --set time.cfl_action=warn "${short[@]}"
    run "456_h${h}_s$s" fig3-456.yaml --set agents.h_min=$h --set time.seed=$s --set time.cfl_action=warn "${short[@]}"
    names+=("$R/def_h${h}_s$s" "$R/456_h${h}_s$s")
  done
done
run def_h0.12_diff fig3-def.yaml --set signal.gradient=difference "${short[@]}"
$A summary "${names[@]}" "$R/def_h0.12_diff" --steps $at_short > "$out/tables/2-hmin.txt"
"$T" figure "$out/figures/fig3-def-456.pdf" "$R/def_h0.12_s1" "$R/456_h0.12_s1" --columns 3 --labels d-f,4-6
"$T" figure "$out/figures/fig3-def-456.png" "$R/def_h0.12_s1" "$R/456_h0.12_s1" --columns 3 --labels d-f,4-6

# ---- 3. Fig. 2: diffusion, spread against 4 Da t --------------------------
run fig2 fig2-diffusion.yaml "${fig2[@]}"
$A spread "$R/fig2" > "$out/tables/3-fig2.txt"
"$T" figure "$out/figures/fig2.pdf" "$R/fig2"

# ---- 4. Fig. 5: detection against density clustering ----------------------
run f5_nolearn fig5-nolearn.yaml "${f5[@]}"
run f5_learn fig5-learn.yaml "${f5[@]}"
run f5_learn_zone fig5-learn.yaml --set detection.threshold_count=zone "${f5[@]}"
run f5_learn_h0 fig5-learn.yaml --set agents.h_min=0 --set time.cfl_action=warn "${f5[@]}"
run f5a_nolearn fig5-nolearn-agent.yaml "${f5[@]}"
run f5a_learn fig5-learn-agent.yaml "${f5[@]}"
for n in f5_nolearn f5_learn f5_learn_zone f5_learn_h0 f5a_nolearn f5a_learn; do
  echo "== $n"
  $A groups "$R/$n" --steps $at_f5
done > "$out/tables/4-fig5.txt"
"$T" figure "$out/figures/fig5.pdf" "$R/f5_nolearn" "$R/f5_learn" --labels a-d,1-4
"$T" figure "$out/figures/fig5.png" "$R/f5_nolearn" "$R/f5_learn" --labels a-d,1-4

# ---- 6. The deposit: per agent or per patch (1000 steps) ------------------
if [ $quick -eq 1 ]; then
  dep=(--set time.steps=100 --set output.dump_every=10 --set figure.steps=10,50,100 --set time.cfl_action=warn)
  at_dep=10,50,100
else
  dep=(--set time.steps=1000 --set output.dump_every=50 --set figure.steps=50,100,300 --set time.cfl_action=warn)
  at_dep=100,300,1000
fi
for s in "${seeds[@]}"; do
  run "def_patch_spiky_s$s" fig3-def.yaml --set time.seed=$s "${dep[@]}"
  run "456_patch_spiky_s$s" fig3-456.yaml --set time.seed=$s "${dep[@]}"
  run "def_agent_cubic_s$s" fig3-def-agent.yaml --set time.seed=$s "${dep[@]}"
  run "456_agent_cubic_s$s" fig3-456-agent.yaml --set time.seed=$s "${dep[@]}"
done
run def_agent_spiky_s1 fig3-def-agent.yaml --set agents.diffusion_kernel=spiky "${dep[@]}"
run def_patch_cubic_s1 fig3-def.yaml --set agents.diffusion_kernel=same "${dep[@]}"
# dt/2 with the per-step fractions halved (dumps every 100 = the same times)
if [ $quick -eq 1 ]; then
  half=(--set time.steps=200 --set output.dump_every=20 --set figure.steps=20,100,200)
else
  half=(--set time.steps=2000 --set output.dump_every=100 --set figure.steps=100,200,600)
fi
run def_patch_spiky_half fig3-def.yaml --set time.cfl_action=warn --set time.dt=5e-4 "${half[@]}" \
  --set signal.diffusivity=0.1 --set signal.evaporation=0.05 --set signal.production=0.15
for n in def_patch_spiky_s1 456_patch_spiky_s1 def_agent_cubic_s1 456_agent_cubic_s1 def_agent_spiky_s1 \
  def_patch_cubic_s1 def_patch_spiky_half; do
  echo "== $n"
  $A discs "$R/$n" --steps $at_dep
done > "$out/tables/6-deposit.txt"
names=()
for s in "${seeds[@]}"; do names+=("$R/def_patch_spiky_s$s" "$R/456_patch_spiky_s$s" "$R/def_agent_cubic_s$s" "$R/456_agent_cubic_s$s"); done
$A summary "${names[@]}" --steps $at_dep > "$out/tables/6-groups.txt"

# ---- the Da sweep (Fig. 3's question) -------------------------------------
sweep=()
[ $quick -eq 0 ] || sweep=(--set time.steps=60 --set render.every=60 --set output.dump_every=60)
echo "reproduce: sweep-da" >&2
"$T" sweep "$S/sweep-da.yaml" --out "$out/sweep-da" --jobs "${JOBS:-2}" --quiet "${sweep[@]}"

echo "reproduce: tables in $PWD/tables, figures in $PWD/figures, the sweep in $PWD/sweep-da" >&2
