#!/usr/bin/env bash
# resume_test.sh TAXIS CASE: checkpoints and --resume, --force (INTERFACE.md).
#   resume   a run stopped by SIGINT or SIGKILL after a checkpoint and
#            resumed ends with every file equal, byte for byte (cmp), to the
#            run that never stopped: dumps, links, series, structures,
#            events, frames, movie.mp4, checkpoint, the montage and its
#            panels; with 1 and 2 threads, detection on, periodic/netlogo
#            and reflect/pde; a finished run
#            extended with --set time.steps equals the longer run
#   refuse   a truncated or corrupt checkpoint, another key with --set, a
#            shorter time.steps: exit 2 and the folder unchanged
#   threads  movie.mp4 is the same bytes with --threads 1 and 2 and under
#            taskset -c 0 (one core visible)
#   message  a resume says "resuming DIR from step N of M" and which steps
#            done before it stopped it runs again (from the movie's last
#            whole second); --quiet says nothing
#   paths    the paths layer changes no bit of the model, and a run
#            extended from its checkpoint draws the same trails
#   force    a folder holding a run is refused (exit 2, naming --force and
#            --resume, unchanged); --force removes the run's files and only
#            those
set -u
TAXIS=$1
CASE=$2
. "$(cd "$(dirname "$0")" && pwd)/lib.sh"
test_begin resume

small_scene "$T/s.yaml" 360
cat >> "$T/s.yaml" <<'YAML'
render:
  width: 64
  height: 64
  every: 2
video:
  fps: 5
output:
  dump_every: 50
  checkpoint_every: 25
figure:
  plots: false
YAML

# same_tree A B: every file of A is in B with the same bytes, and B has no other
same_tree() {
  local a=$1 b=$2 f
  for f in $(cd "$a" && find . -type f | sort); do
    cmp -s "$a/$f" "$b/$f" || fail "$b: $f differs from the run that never stopped"
  done
  for f in $(cd "$b" && find . -type f | sort); do
    [ -e "$a/$f" ] || fail "$b: $f is extra"
  done
}

# stopped SIGNAL DIR ARGS...: start a run, send SIGNAL once it has dumped
# step 150 (after checkpoints at 25, 50, ..., 150; 210 steps before its
# end), and wait for it
stopped() {
  local sig=$1 dir=$2
  shift 2
  "$TAXIS" run "$T/s.yaml" --out "$dir" --quiet "$@" &
  local pid=$! i
  for i in $(seq 1 3000); do [ -e "$dir/particles/000150.csv" ] && break; sleep 0.01; done
  kill -"$sig" $pid
  wait $pid
  echo $?
}

fingerprint() { (cd "$1" && find . -type f -exec md5sum {} + | sort); }

case "$CASE" in
resume)
  # the second variant draws a montage with a panel before the checkpoint
  # (step 50) and one after (step 200): the resumed run makes the same one
  for variant in "periodic netlogo" "reflect pde 50,200"; do
    set -- $variant
    keys=(--set domain.boundary=$1 --set signal.scheme=$2)
    [ $# -gt 2 ] && keys+=(--set figure.steps=$3)
    "$TAXIS" run "$T/s.yaml" --out "$T/ref-$1" --quiet --threads 1 "${keys[@]}" || fail "$1: reference run"
    rc=$(stopped INT "$T/int-$1" --threads 1 "${keys[@]}")
    [ "$rc" = 130 ] || fail "$1: SIGINT: exit $rc, expected 130 (the run may have ended first)"
    "$TAXIS" run --resume "$T/int-$1" --threads 2 --quiet || fail "$1: resume after SIGINT"
    same_tree "$T/ref-$1" "$T/int-$1"
    rc=$(stopped KILL "$T/kill-$1" --threads 2 "${keys[@]}")
    [ "$rc" = 137 ] || fail "$1: SIGKILL: exit $rc, expected 137"
    "$TAXIS" run --resume "$T/kill-$1" --threads 1 --quiet || fail "$1: resume after SIGKILL"
    same_tree "$T/ref-$1" "$T/kill-$1"
  done
  [ -s "$T/ref-reflect/figure.png" ] && [ -s "$T/ref-reflect/panels/000050.png" ] || fail "the montage variant made no montage"
  # a finished run extended equals the longer run
  "$TAXIS" run "$T/s.yaml" --out "$T/short" --quiet --set time.steps=233 || fail "short run"
  "$TAXIS" run --resume "$T/short" --set time.steps=360 --quiet || fail "extension"
  same_tree "$T/ref-periodic" "$T/short"
  ;;
message)
  # a finished run of 233 steps: its checkpoint is at step 228, the end of
  # the movie's last whole second (5 frames of 2 steps), so extending it
  # runs 229-233 again
  "$TAXIS" run "$T/s.yaml" --out "$T/m" --quiet --set time.steps=233 || fail "short run"
  "$TAXIS" run --resume "$T/m" --set time.steps=240 > /dev/null 2> "$T/err.txt" || fail "extension"
  grep -qxF "taxis: resuming $T/m from step 228 of 240; steps 229-233 (5) are run again, from the movie's last whole second" \
    "$T/err.txt" || fail "the extension says: $(cat "$T/err.txt")"
  # stopped by SIGKILL: from a whole second, rerunning up to the last row
  rc=$(stopped KILL "$T/k")
  [ "$rc" = 137 ] || fail "SIGKILL: exit $rc, expected 137"
  last=$(tail -n 1 "$T/k/series.csv.part" | cut -d, -f1)
  "$TAXIS" run --resume "$T/k" > /dev/null 2> "$T/err.txt" || fail "resume after SIGKILL"
  line=$(grep 'resuming' "$T/err.txt")
  [[ $line =~ ^taxis:\ resuming\ $T/k\ from\ step\ ([0-9]+)\ of\ 360\;\ steps\ ([0-9]+)-([0-9]+)\ \(([0-9]+)\) ]] ||
    fail "after SIGKILL it says: $line"
  n=${BASH_REMATCH[1]-0}
  # a whole second: the frames of steps 0, 2, ..., n are a multiple of 5
  [ $(((n / 2 + 1) % 5)) = 0 ] && [ "${BASH_REMATCH[2]-}" = $((n + 1)) ] && [ "${BASH_REMATCH[3]-}" = "$last" ] &&
    [ "${BASH_REMATCH[4]-}" = $((last - n)) ] || fail "after SIGKILL at step $last: $line"
  "$TAXIS" run --resume "$T/m" --set time.steps=250 --quiet 2> "$T/err.txt" || fail "quiet extension"
  [ ! -s "$T/err.txt" ] || fail "--quiet printed: $(cat "$T/err.txt")"
  ;;
refuse)
  "$TAXIS" run "$T/s.yaml" --out "$T/r" --quiet --set time.steps=60 || fail "run"
  before=$(fingerprint "$T/r")
  expect2() {
    local pat=$1
    shift
    "$TAXIS" run "$@" > /dev/null 2> "$T/err.txt"
    local rc=$?
    [ "$rc" = 2 ] || fail "taxis run $*: exit $rc, expected 2"
    grep -Eq -- "$pat" "$T/err.txt" || fail "taxis run $*: '$(cat "$T/err.txt")' does not say '$pat'"
    [ "$(fingerprint "$T/r")" = "$before" ] || fail "taxis run $*: the folder changed"
  }
  expect2 "only time.steps may be set" --resume "$T/r" --set agents.sensitivity=0.2
  expect2 "can only be extended" --resume "$T/r" --set time.steps=30
  cp "$T/r/checkpoint" "$T/good"
  head -c 1000 "$T/good" > "$T/r/checkpoint"
  before=$(fingerprint "$T/r")
  expect2 "truncated" --resume "$T/r"
  cp "$T/good" "$T/r/checkpoint"
  printf 'X' | dd of="$T/r/checkpoint" bs=1 seek=5000 conv=notrunc 2> /dev/null
  before=$(fingerprint "$T/r")
  expect2 "corrupt" --resume "$T/r"
  cp "$T/good" "$T/r/checkpoint"
  # the movie cut short: the checkpoint's frames are not all there
  cp "$T/r/movie.mp4" "$T/movie.mp4"
  head -c 3000 "$T/movie.mp4" > "$T/r/movie.mp4"
  before=$(fingerprint "$T/r")
  expect2 "movie.mp4" --resume "$T/r"
  cp "$T/movie.mp4" "$T/r/movie.mp4"
  rm "$T/r/checkpoint"
  before=$(fingerprint "$T/r")
  expect2 "checkpoint: cannot open" --resume "$T/r"
  ;;
force)
  "$TAXIS" run "$T/s.yaml" --out "$T/f" --quiet --set time.steps=20 --set output.dump_every=10 \
      --set output.format=csv,vtk || fail "run"
  echo "mine" > "$T/f/notes.txt"
  echo "mine" > "$T/f/frames/my-frame.png"
  before=$(fingerprint "$T/f")
  "$TAXIS" run "$T/s.yaml" --out "$T/f" --quiet --set time.steps=20 2> "$T/err.txt"
  rc=$?
  [ "$rc" = 2 ] || fail "a folder holding a run: exit $rc, expected 2"
  grep -q -- "--force" "$T/err.txt" && grep -q -- "--resume" "$T/err.txt" ||
      fail "the refusal names neither --force nor --resume: $(cat "$T/err.txt")"
  [ "$(fingerprint "$T/f")" = "$before" ] || fail "the refused run changed the folder"
  # --force: a run without dumps or movie leaves none of the old ones
  "$TAXIS" run "$T/s.yaml" --out "$T/f" --quiet --force --set time.steps=10 \
      --set output.dump_every=0 --set video.enabled=false || fail "--force run"
  for gone in particles links signal structures particles.pvd signal.pvd movie.mp4 frames/000020.png; do
    [ -e "$T/f/$gone" ] && fail "--force left the earlier run's $gone"
  done
  [ "$(cat "$T/f/notes.txt")" = mine ] || fail "--force removed the user's notes.txt"
  [ "$(cat "$T/f/frames/my-frame.png")" = mine ] || fail "--force removed the user's frames/my-frame.png"
  [ -e "$T/f/frames/000010.png" ] && [ ! -e "$T/f/frames/000012.png" ] || fail "--force run's frames"
  [ "$(wc -l < "$T/f/series.csv")" = 11 ] || fail "--force: series.csv is not the new run's"
  ;;
threads)
  # The movie is the same bytes whatever the machine: the encoder's thread
  # count is fixed (TAXIS_VIDEO_THREADS), not taken from the cores, which
  # x264's output would follow. 256 x 256 frames, so that x264 has rows
  # enough for every thread.
  keys=(--set time.steps=120 --set render.width=256 --set render.height=256 --set output.dump_every=0
        --set output.checkpoint_every=0)
  "$TAXIS" run "$T/s.yaml" --out "$T/t1" --quiet --threads 1 "${keys[@]}" || fail "--threads 1"
  "$TAXIS" run "$T/s.yaml" --out "$T/t2" --quiet --threads 2 "${keys[@]}" || fail "--threads 2"
  taskset -c 0 "$TAXIS" run "$T/s.yaml" --out "$T/c0" --quiet --threads 2 "${keys[@]}" || fail "taskset -c 0"
  [ "$(taskset -c 0 nproc)" = 1 ] || fail "taskset -c 0 leaves $(taskset -c 0 nproc) cores visible"
  [ -s "$T/t1/movie.mp4" ] || fail "no movie"
  cmp "$T/t1/movie.mp4" "$T/t2/movie.mp4" || fail "movie.mp4 differs between --threads 1 and 2"
  cmp "$T/t1/movie.mp4" "$T/c0/movie.mp4" || fail "movie.mp4 differs under taskset -c 0 (one core)"
  cmp -s "$T/t1/frames/000120.png" "$T/c0/frames/000120.png" || fail "the frames themselves differ"
  ;;
paths)
  # The paths layer's trails: a run with them has the model's bits of one
  # without them (data files and dumps), and a run extended from its
  # checkpoint at step 20 draws the frames of steps 30-60 (trails of steps
  # 1-30 and on) as the run that never stopped, whatever the threads.
  P=$(cd "$(dirname "$0")" && pwd)/golden/paths.yaml
  keys=(--set render.every=10 --set output.dump_every=20)
  "$TAXIS" run "$P" --out "$T/p-ref" --quiet --threads 1 "${keys[@]}" || fail "paths: reference run"
  "$TAXIS" run "$P" --out "$T/p-none" --quiet --threads 2 "${keys[@]}" \
    --set render.layers=signal,structures,particles,overlays || fail "paths: the run without the layer"
  for f in series.csv joins.csv structures.csv events.csv particles/000060.csv; do
    cmp -s "$T/p-ref/$f" "$T/p-none/$f" || fail "paths: $f differs from the run without the layer"
  done
  cmp -s "$T/p-ref/frames/000030.png" "$T/p-none/frames/000030.png" && fail "paths: the layer draws nothing"
  "$TAXIS" run "$P" --out "$T/p-ext" --quiet --threads 2 "${keys[@]}" --set time.steps=20 || fail "paths: short run"
  "$TAXIS" run --resume "$T/p-ext" --set time.steps=60 --threads 1 --quiet || fail "paths: extension"
  same_tree "$T/p-ref" "$T/p-ext"
  ;;
*)
  echo "unknown case $CASE" >&2
  exit 2
  ;;
esac
test_end "resume_test $CASE"
