#!/usr/bin/env bash
# runfiles_test.sh TAXIS TEST_RUNFILES: the run folder's table
# (src/io/runfiles.h) is every file a run writes. A run of every output
# (frames and their reference diffs, movie, every dump format, checkpoint,
# montage, plots) leaves only files the table names, one at least of each
# row; --force then removes exactly the table's files: the user's stay,
# and a run that writes fewer leaves nothing of the earlier one.
set -u
TAXIS=$1
RUNFILES=$2
HERE=$(cd "$(dirname "$0")" && pwd)
. "$HERE/lib.sh"
test_begin runfiles
cd "$T" || exit 1

small_scene s.yaml 20
cat >> s.yaml <<'YAML'
render:
  width: 64
  height: 64
  every: 5
video:
  fps: 2
output:
  dump_every: 10
  format: [csv, vtk]
  checkpoint_every: 10
figure:
  steps: [0, 20]
  plots: true
YAML
"$TAXIS" run s.yaml --out ref --quiet || fail "the reference run"
# frames unlike the reference's: each gets its NNNNNN.diff.png (exit 1)
"$TAXIS" run s.yaml --out o --quiet --set agents.count=200 --reference ref
[ $? = 1 ] || fail "a run unlike its reference: not exit 1"
"$RUNFILES" o --every || fail "a run of every output wrote a file the table does not name"
"$RUNFILES" ref || fail "the reference run wrote a file the table does not name"

# --force: the table's files go, the user's stay
echo mine > o/notes.txt
echo mine > o/frames/my-frame.png
echo mine > o/particles/000010.csv.orig
mkdir o/mine && echo mine > o/mine/000010.png
"$TAXIS" run s.yaml --out o --quiet --force --set render.enabled=false --set video.enabled=false \
    --set output.dump_every=0 --set output.checkpoint_every=0 --set detection.enabled=false \
    --set figure.steps= --set figure.plots=false || fail "the --force run"
(cd o && find . -mindepth 1 | sort) > left.txt
cat > want.txt <<'LIST'
./.taxis-lock
./checkpoint
./events.csv
./frames
./frames/my-frame.png
./mine
./mine/000010.png
./notes.txt
./particles
./particles/000010.csv.orig
./scene.resolved.yaml
./series.csv
./structures.csv
LIST
diff want.txt left.txt > diff.txt || fail "after --force, the folder holds other than the user's files and the new run's: $(cat diff.txt)"
test_end "runfiles"
