#!/usr/bin/env bash
# harden_test.sh TAXIS CASE: what no input, neighbour or crafted file may
# turn against the user (docs/ROBUSTNESS.md, "Run folders, checkpoints,
# sweeps"): each case one class of defect, refused with exit 2 and a
# message naming the cause, or handled, with nothing written outside the
# run's folder and nothing lost.
set -u
TAXIS=$1
CASE=$2
HERE=$(cd "$(dirname "$0")" && pwd)
. "$HERE/lib.sh"
test_begin harden
export TMPDIR=$T
cd "$T" || exit 1

# A tiny scene without frames: 300 agents, STEPS steps.
quiet_scene() {
  small_scene "$1" "$2"
  cat >> "$1" << 'YAML'
render:
  enabled: false
video:
  enabled: false
figure:
  plots: false
YAML
}

# expect_refused CODE WORDS CMD...: CMD exits CODE and says WORDS on stderr
expect_refused() {
  local code=$1 words=$2
  shift 2
  "$@" > "$T/out.txt" 2> "$T/err.txt"
  local rc=$?
  [ "$rc" = "$code" ] || fail "$* exited $rc, not $code: $(head -c 600 "$T/err.txt")"
  grep -q -- "$words" "$T/err.txt" || fail "$*: no '$words' in: $(head -c 600 "$T/err.txt")"
}

case $CASE in
slurm)
  # class 1: the sweep file's name and --out go into the script quoted
  # for the shell, the job's name in letters of its own, '%' doubled
  quiet_scene small.yaml 5
  printf 'scene: small.yaml\nseeds: 2\n' > 'a;touch INJ1;b.yaml'
  OUT='o$(touch${IFS}INJ2)`touch${IFS}INJ3`%j'
  mkdir bin
  printf '#!/bin/sh\nprintf "%%s\\n" "$@" >> "%s/sbatch.log"\necho 123\n' "$T" > bin/sbatch
  chmod +x bin/sbatch
  "$TAXIS" sweep 'a;touch INJ1;b.yaml' --out 'o$(touch${IFS}INJ2)`touch${IFS}INJ3`%j' --slurm > job.sh \
    || fail "--slurm exited $?"
  bash -n job.sh || fail "the script is not valid bash"
  grep -q '^#SBATCH --job-name=taxis-a_touch_INJ1_b$' job.sh || fail "job name: $(grep job-name job.sh)"
  grep -q '^#SBATCH --output=.*`touch${IFS}INJ3`%%j/slurm/%A_%a.out$' job.sh || fail "#SBATCH --output: $(grep output job.sh)"
  SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_JOB_ID=7 PATH="$T/bin:$PATH" bash job.sh > task.txt 2>&1 \
    || fail "task 0 exited $?: $(cat task.txt)"
  for f in INJ1 INJ2 INJ3; do [ ! -e "$f" ] && [ ! -e "$OUT/$f" ] || fail "the script ran a command of a name ($f)"; done
  grep -qx -- '--job-name=taxis-a_touch_INJ1_b-collect' sbatch.log || fail "collect job: $(cat sbatch.log)"
  grep -qxF -- "--output=$T/${OUT//%/%%}/slurm/collect-%j.out" sbatch.log || fail "collect --output: $(cat sbatch.log)"
  [ -s "$OUT/status/0000.yaml" ] || fail "task 0 did not run its run"
  # what a script line cannot carry: refused before anything is made
  nl='new
line'
  cp 'a;touch INJ1;b.yaml' "x${nl}touch INJ4.yaml"
  expect_refused 2 "control character" "$TAXIS" sweep "x${nl}touch INJ4.yaml" --out o2 --slurm
  expect_refused 2 "control character" "$TAXIS" sweep 'a;touch INJ1;b.yaml' --out "o3${nl}x" --slurm
  expect_refused 2 "control character" "$TAXIS" sweep 'a;touch INJ1;b.yaml' --out o4 --set "render.font=a${nl}b" --slurm
  expect_refused 2 "#SBATCH line" "$TAXIS" sweep 'a;touch INJ1;b.yaml' --out 'o 5' --slurm
  expect_refused 2 "#SBATCH line" "$TAXIS" sweep 'a;touch INJ1;b.yaml' --out 'o"6' --slurm
  for d in o2 o3* o4 'o 5' 'o"6' out; do [ ! -e "$d" ] || fail "a refused --slurm made $d"; done
  ;;
paths)
  # class 3: an empty path (an unset variable) or the root folder, for
  # every folder and file option; class 19: --out naming a file, and
  # --threads out of its range, are refused before anything is done
  quiet_scene small.yaml 5
  printf 'scene: small.yaml\nseeds: 1\n' > sw.yaml
  for p in "" / // /. /.. /tmp/.. "$T/../../../../../../.."; do
    expect_refused 2 "root folder\|empty path" "$TAXIS" run small.yaml --out "$p"
    expect_refused 2 "root folder\|empty path" "$TAXIS" run --resume "$p"
    expect_refused 2 "root folder\|empty path" "$TAXIS" run small.yaml --out o --reference "$p"
    expect_refused 2 "root folder\|empty path" "$TAXIS" sweep sw.yaml --out "$p"
    expect_refused 2 "root folder\|empty path" "$TAXIS" diff "$p" small.yaml
    expect_refused 2 "root folder\|empty path" "$TAXIS" figure "$p" o
  done
  expect_refused 2 "empty path" "$TAXIS" run ""
  expect_refused 2 "empty path" "$TAXIS" info ""
  expect_refused 2 "empty path" "$TAXIS" sweep ""
  [ ! -e o ] || fail "a refused run made its folder"
  : > afile
  expect_refused 2 "afile is a file, not a folder" "$TAXIS" run small.yaml --out afile
  expect_refused 2 "afile is a file, not a folder" "$TAXIS" run small.yaml --out afile/sub
  [ "$(stat -c %s afile)" = 0 ] || fail "--out FILE wrote into it"
  expect_refused 2 "from 1 to 1024, got '100000'" "$TAXIS" run small.yaml --out o --threads 100000
  expect_refused 2 "from 1 to 1024, got ''" "$TAXIS" run small.yaml --out o --threads ""
  ;;
dotsweep)
  # class 15: a sweep file whose name begins with a dot gets a folder of
  # its own under out/, never out/ itself
  quiet_scene small.yaml 5
  printf 'scene: small.yaml\nseeds: 1\n' > .hidden.yaml
  printf 'scene: small.yaml\nseeds: 1\n' > ...yaml
  "$TAXIS" sweep .hidden.yaml --quiet || fail ".hidden.yaml exited $?"
  [ -s out/hidden/results.csv ] || fail "no out/hidden/results.csv: $(ls out)"
  "$TAXIS" sweep ...yaml --quiet || fail "...yaml exited $?"
  [ -s out/yaml/results.csv ] || fail "no out/yaml/results.csv: $(ls out)"
  [ ! -e out/runs ] && [ ! -e out/results.csv ] || fail "a sweep wrote straight into out/"
  ;;
*)
  fail "unknown case $CASE"
  ;;
esac

test_end "harden $CASE"
