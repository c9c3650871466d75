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

# stop PID WHAT: SIGINT, then up to 30 s for PID to end (SIGKILL and a
# failure past that), so that no case can hang the suite
stop() {
  kill -INT "$1" 2> /dev/null
  local i
  for i in $(seq 300); do kill -0 "$1" 2> /dev/null || break; sleep 0.1; done
  if kill -0 "$1" 2> /dev/null; then
    fail "$2 did not end within 30 s of SIGINT"
    kill -KILL "$1"
  fi
  wait "$1" 2> /dev/null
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

# draw_scene FILE: the small scene, 10 steps, a 64x64 frame every 5 steps
# without a movie, its font (f.ttf) and shaders (sh/) given relative
draw_scene() {
  small_scene "$1" 10
  cat >> "$1" << 'YAML'
render:
  width: 64
  height: 64
  every: 5
  font: f.ttf
  shader_dir: sh
video:
  enabled: false
figure:
  plots: false
YAML
  cp /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf f.ttf
  cp -r "$HERE/../shaders" sh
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
  cp /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf "a${nl}b" # a font, of a name no script line carries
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
  for p in "" / //. "$T/../../../../../../.."; do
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
links)
  # class 2: a link planted at a temporary name (NAME.part, NAME.tmp) is
  # removed, never followed; --force and --resume remove stale ones
  small_scene s.yaml 20
  printf 'render:\n  every: 10\nvideo:\n  enabled: false\nfigure:\n  plots: false\noutput:\n  dump_every: 10\n' >> s.yaml
  echo victim > victim
  "$TAXIS" run s.yaml --out o --quiet || fail "run"
  for n in frames/000010.png.tmp frames/000020.png.part particles/000020.csv.part particles/000010.csv.tmp \
      checkpoint.part series.csv.tmp links/000020.csv.part; do
    ln -s "$T/victim" "o/$n"
  done
  "$TAXIS" run s.yaml --out o --quiet --force || fail "--force run"
  [ "$(cat victim)" = victim ] || fail "--force wrote through a planted link: $(head -c 40 victim | od -c | head -2)"
  for n in o/frames/*.tmp o/frames/*.part o/particles/*.part o/particles/*.tmp o/*.part o/*.tmp; do
    [ -e "$n" ] || [ -L "$n" ] && fail "--force left $n"
  done
  for n in o/frames/000010.png o/particles/000020.csv o/links/000020.csv; do
    [ -f "$n" ] && [ ! -L "$n" ] || fail "$n is not a file of the run"
  done
  # a resume: stale temporary names, links or not, go before it writes
  "$TAXIS" run s.yaml --out r --quiet --set output.checkpoint_every=10 --set time.steps=10 || fail "short run"
  for n in frames/000020.png.tmp particles/000020.csv.part links/000020.csv.tmp checkpoint.part; do
    ln -s "$T/victim" "r/$n"
  done
  "$TAXIS" run --resume r --quiet --set time.steps=20 || fail "resume"
  [ "$(cat victim)" = victim ] || fail "--resume wrote through a planted link"
  [ -f r/frames/000020.png ] && [ ! -L r/frames/000020.png ] || fail "the resumed run's frame 20"
  ;;
force7)
  # class 14: past step 999999 names have 7 digits (and more): --force
  # removes those of an earlier run too, never a file the user named
  quiet_scene s.yaml 5
  "$TAXIS" run s.yaml --out o --quiet || fail "run"
  mkdir -p o/frames o/particles o/links
  for n in frames/1000000.png frames/12345678.png particles/1000000.csv particles/1000000.json \
      links/1000000.csv particles/1000000.csv.part; do
    echo old > "o/$n"
  done
  echo mine > o/frames/1000000-mine.png
  "$TAXIS" run s.yaml --out o --quiet --force || fail "--force run"
  for n in frames/1000000.png frames/12345678.png particles/1000000.csv particles/1000000.json \
      links/1000000.csv particles/1000000.csv.part; do
    [ -e "o/$n" ] && fail "--force left the earlier run's $n"
  done
  [ "$(cat o/frames/1000000-mine.png)" = mine ] || fail "--force removed the user's file"
  ;;
lock)
  # classes 6 and 7: one process owns a run folder, a sweep's folder and
  # each of a sweep's runs; the second says who holds it and exits 2,
  # and a killed owner's lock is gone with it
  quiet_scene s.yaml 100000
  "$TAXIS" run s.yaml --out o --quiet --set output.checkpoint_every=5 &
  pid=$!
  for i in $(seq 300); do [ -s o/checkpoint ] && break; sleep 0.1; done
  [ -s o/checkpoint ] || fail "the first run wrote no checkpoint"
  expect_refused 2 "o is in use by process $pid" "$TAXIS" run --resume o --quiet
  expect_refused 2 "o is in use by process $pid" "$TAXIS" run s.yaml --out o --force --quiet
  [ -s o/checkpoint ] && [ -e o/series.csv.part ] || fail "a refused run changed the folder"
  kill -KILL $pid
  wait $pid 2> /dev/null
  size=$(stat -c %s o/series.csv.part)
  "$TAXIS" run --resume o --quiet --set time.steps=100000 > /dev/null 2>&1 &
  pid=$!
  # running once it has gone past the rows of the run killed (a process
  # started in the background ignores SIGINT until taxis catches it)
  for i in $(seq 300); do [ "$(stat -c %s o/series.csv.part 2> /dev/null || echo 0)" -gt "$size" ] && break; sleep 0.1; done
  kill -0 $pid 2> /dev/null || fail "the resume after a kill did not run (the lock outlived its process)"
  stop $pid "the resume after a kill"
  # sweeps: the sweep's folder, and each run
  printf 'scene: s.yaml\nseeds: 2\n' > sw.yaml
  "$TAXIS" sweep sw.yaml --out sw --jobs 1 --quiet &
  pid=$!
  for i in $(seq 300); do [ -e sw/runs/0000/series.csv.part ] && break; sleep 0.1; done
  [ -e sw/runs/0000/series.csv.part ] || fail "the sweep's first run did not start"
  expect_refused 2 "sw is in use by process $pid" "$TAXIS" sweep sw.yaml --out sw --quiet
  expect_refused 2 "sw is in use by process $pid" "$TAXIS" sweep sw.yaml --out sw --collect --quiet
  expect_refused 2 "run 0000 of sw is in use by process $pid" "$TAXIS" sweep sw.yaml --out sw --task 0 --quiet
  expect_refused 2 "runs/0000 is in use by process" "$TAXIS" run --resume sw/runs/0000 --quiet
  stop $pid "the sweep"
  # a --task running run 1 while a sweep is started: the sweep leaves
  # run 1 to it, runs the others, and says so (exit 2)
  printf 'scene: s.yaml\nseeds: 3\nset:\n  time.steps: 5\n' > sw3.yaml
  mkdir -p sw3/status
  exec 9> sw3/status/0001.lock
  flock 9
  expect_refused 2 "1 run left to the process running it" "$TAXIS" sweep sw3.yaml --out sw3
  grep -q "run 0001 of sw3 is in use by process [0-9]" err.txt || fail "the sweep did not name the run in use: $(cat err.txt)"
  [ -s sw3/status/0000.yaml ] && [ -s sw3/status/0002.yaml ] && [ ! -e sw3/status/0001.yaml ] \
    || fail "the sweep did not run the runs no one else held, or ran the one held: $(ls sw3/status)"
  exec 9>&-
  "$TAXIS" sweep sw3.yaml --out sw3 --quiet || fail "the sweep once run 0001 was free"
  ;;
fifo)
  # class 8: a FIFO (or another file that is not a regular one) where taxis
  # reads a file is refused at once, never waited on
  quiet_scene s.yaml 10
  mkfifo f.yaml f.csv f.ttf
  # within WAIT seconds, or it hangs
  within() { timeout -k 2 10 "$@"; }
  expect_refused 2 "not a regular file" within "$TAXIS" run f.yaml --out o1
  expect_refused 2 "not a regular file" within "$TAXIS" info f.yaml
  expect_refused 2 "not a regular file" within "$TAXIS" run s.yaml --out o2 --set agents.init=file --set agents.init_file=f.csv
  printf 'scene: f.yaml\nseeds: 1\n' > sw.yaml
  expect_refused 2 "not a regular file" within "$TAXIS" sweep f.yaml --out o3
  expect_refused 2 "not a regular file" within "$TAXIS" sweep sw.yaml --out o4
  "$TAXIS" run s.yaml --out r --quiet --set output.checkpoint_every=5 || fail "run"
  mv r/checkpoint r/checkpoint.real
  mkfifo r/checkpoint
  expect_refused 2 "not a regular file" within "$TAXIS" run --resume r --set time.steps=20
  rm r/checkpoint
  mv r/checkpoint.real r/checkpoint
  mv r/series.csv r/series.csv.real
  mkfifo r/series.csv
  expect_refused 2 "not a regular file" within "$TAXIS" run --resume r --set time.steps=20
  rm r/series.csv
  mv r/series.csv.real r/series.csv
  # a reference frame: the run fails (exit 1) saying which, at once; a
  # font: refused with the scene (exit 2)
  small_scene d.yaml 2
  printf 'video:\n  enabled: false\nfigure:\n  plots: false\n' >> d.yaml
  mkdir ref
  mkfifo ref/000000.png
  expect_refused 1 "not a regular file" within "$TAXIS" run d.yaml --out o5 --reference ref
  expect_refused 2 "render.font: .* is a FIFO, not a regular file" within "$TAXIS" run d.yaml --out o6 --set render.font="$T/f.ttf"
  expect_refused 2 "not a regular file" within "$TAXIS" diff ref/000000.png ref/000000.png
  ;;
yaml)
  # class 16: a "\0" escape would cut a value short: refused with
  # file:line: key:; class 17: a key both set and varied is an error
  quiet_scene s.yaml 5
  printf 'name: "ab\\0cd"\n' > n1.yaml
  expect_refused 2 'n1.yaml:1: name: a NUL character' "$TAXIS" info n1.yaml
  printf 'time:\n  steps: 5\nrender:\n  font: "/x\\0y"\n' > n2.yaml
  expect_refused 2 'n2.yaml:4: render.font: a NUL character' "$TAXIS" run n2.yaml --out o
  printf 'time:\n  steps: 5\n"a\\0b": 1\n' > n3.yaml
  expect_refused 2 'n3.yaml:3: yaml: a NUL character ("\\0") in a key' "$TAXIS" info n3.yaml
  printf 'scene: s.yaml\nset:\n  render.font: "a\\0b"\nseeds: 1\n' > w1.yaml
  expect_refused 2 'w1.yaml:3: set.render.font: a NUL character' "$TAXIS" sweep w1.yaml --out o
  printf 'scene: s.yaml\nvary:\n  agents.diffusivity: [1e-3, "2e-3\\0"]\n' > w2.yaml
  expect_refused 2 'w2.yaml:3: vary.agents.diffusivity: a NUL character' "$TAXIS" sweep w2.yaml --out o
  printf 'scene: s.yaml\nset:\n  agents.diffusivity: 1e-3\nvary:\n  agents.diffusivity: [2e-3, 3e-3]\n' > w3.yaml
  expect_refused 2 'w3.yaml:5: agents.diffusivity: both set (line 3) and varied' "$TAXIS" sweep w3.yaml --out o
  [ ! -e o ] || fail "a refused file made a folder"
  ;;
reference)
  # class 12: a --reference inside the folder the run replaces or writes
  # is an error (--force would delete the frames, then compare each new
  # frame with itself: a pass)
  small_scene d.yaml 4
  printf 'render:\n  every: 2\nvideo:\n  enabled: false\nfigure:\n  plots: false\n' >> d.yaml
  "$TAXIS" run d.yaml --out X --quiet || fail "run"
  ln -s X Y
  before=$(cd X && find . -type f | sort | xargs md5sum)
  expect_refused 2 "inside the run's folder" "$TAXIS" run d.yaml --out X --force --reference X
  expect_refused 2 "inside the run's folder" "$TAXIS" run d.yaml --out X --force --reference X/frames
  expect_refused 2 "inside the run's folder" "$TAXIS" run d.yaml --out Y --force --reference "$T/X/frames"
  expect_refused 2 "inside the run's folder" "$TAXIS" run d.yaml --out "$T/X/../X" --force --reference X
  expect_refused 2 "inside the run's folder" "$TAXIS" run d.yaml --out N --reference N/ref --update-reference
  [ "$(cd X && find . -type f | sort | xargs md5sum)" = "$before" ] || fail "a refused run changed the reference"
  "$TAXIS" run d.yaml --out Z --reference X --quiet 2> /dev/null || fail "a reference beside the run failed"
  ;;
resume)
  # classes 9, 10, 11, 18: what a resume keeps is what the checkpoint
  # recorded -- the CSV files' first bytes, the movie's packets, the frames and
  # dumps before it, the init file it began with -- or it is refused; a
  # run whose init file is gone goes on from the checkpoint's agents
  points() { awk -v s="$2" 'BEGIN { srand(s); print "x,y"; for (i = 0; i < 300; i++) printf "%.6f,%.6f\n", rand() - 0.5, rand() - 0.5 }' > "$1"; }
  points a.csv 1
  points b.csv 2
  small_scene s.yaml 100
  cat >> s.yaml << 'YAML'
render:
  width: 64
  height: 64
  every: 10
video:
  fps: 2
output:
  dump_every: 10
  checkpoint_every: 20
figure:
  plots: false
YAML
  init() { printf -- '--set\nagents.init=file\n--set\nagents.init_file=%s\n' "$T/$1"; }
  mapfile -t A < <(init a.csv)
  mapfile -t B < <(init b.csv)
  "$TAXIS" run s.yaml --out ref --quiet "${A[@]}" || fail "reference run"
  "$TAXIS" run s.yaml --out a --quiet "${A[@]}" --set time.steps=60 || fail "run a"
  "$TAXIS" run s.yaml --out b --quiet "${B[@]}" --set time.steps=60 || fail "run b"
  keep() { rm -rf a.keep && cp -a a a.keep; }
  back() { rm -rf a && cp -a a.keep a; }
  keep
  # class 10: a kept CSV edited (a note, CRLF, a row changed)
  sed -i '1s/$/\r/' a/series.csv
  expect_refused 2 "series.csv: its first .* bytes are not the ones the checkpoint recorded" "$TAXIS" run --resume a --set time.steps=100
  back
  sed -i '1s/^step/Step/' a/events.csv
  expect_refused 2 "events.csv: its first" "$TAXIS" run --resume a --set time.steps=100
  back
  sed -i '2s/,/;/' a/structures.csv
  expect_refused 2 "structures.csv: its first" "$TAXIS" run --resume a --set time.steps=100
  back
  # class 11: a frame or a dump the checkpoint counts gone
  rm a/frames/000020.png
  expect_refused 2 "frames/000020.png: missing" "$TAXIS" run --resume a --set time.steps=100
  back
  rm a/particles/000030.csv
  expect_refused 2 "particles/000030.csv: missing" "$TAXIS" run --resume a --set time.steps=100
  back
  # class 11: another run's movie of the same settings and length (the
  # checkpoint records the CRC-32 of the packets of the frames it keeps)
  cp b/movie.mp4 a/movie.mp4
  expect_refused 2 "movie.mp4: not the movie of this run (its first .* frames are not the ones its checkpoint recorded)" \
    "$TAXIS" run --resume a --set time.steps=100
  cmp -s b/movie.mp4 a/movie.mp4 || fail "a refused movie was changed"
  back
  # class 9: another run's checkpoint (another init file, the same count);
  # the init file's contents changed since the run began
  cp b/checkpoint a/checkpoint
  expect_refused 2 "another scene" "$TAXIS" run --resume a --set time.steps=100
  back
  cp a.csv a.orig
  points a.csv 3
  expect_refused 2 "not the file this run began with" "$TAXIS" run --resume a --set time.steps=100
  # class 18: the init file gone, the run goes on from its checkpoint
  rm a.csv
  "$TAXIS" run --resume a --set time.steps=100 2> err.txt || fail "resume without its init file: $(cat err.txt)"
  grep -q "is gone: the agents are the checkpoint's" err.txt || fail "the resume did not say the init file is gone: $(cat err.txt)"
  for f in series.csv events.csv structures.csv checkpoint movie.mp4 frames/000100.png particles/000100.csv; do
    cmp -s "ref/$f" "a/$f" || fail "resumed without its init file: $f differs from the run that never stopped"
  done
  ;;
sweeppaths)
  # class 13: path values in a sweep's set and vary resolve against the
  # sweep file's folder (--set's against the working folder) and are
  # absolute in sweep.resolved.yaml: the same sweep makes the same runs
  # from any folder
  mkdir -p sw elsewhere
  quiet_scene sw/s.yaml 5
  awk 'BEGIN { srand(1); print "x,y"; for (i = 0; i < 300; i++) printf "%.6f,%.6f\n", rand() - 0.5, rand() - 0.5 }' > sw/a.csv
  awk 'BEGIN { srand(2); print "x,y"; for (i = 0; i < 300; i++) printf "%.6f,%.6f\n", rand() - 0.5, rand() - 0.5 }' > sw/b.csv
  printf 'scene: s.yaml\nset:\n  agents.init: file\nvary:\n  agents.init_file: [a.csv, ./b.csv]\n' > sw/grid.yaml
  (cd elsewhere && "$TAXIS" sweep ../sw/grid.yaml --out o --quiet) || fail "the sweep from another folder"
  grep -q "agents.init_file: \[\"\?$T/sw/a.csv\"\?, \"\?$T/sw/b.csv\"\?\]" elsewhere/o/sweep.resolved.yaml \
    || fail "sweep.resolved.yaml's paths: $(grep init_file elsewhere/o/sweep.resolved.yaml)"
  for r in 0000 0001; do
    grep -q "init_file: \"\?$T/sw/[ab].csv" elsewhere/o/runs/$r/scene.resolved.yaml || fail "run $r's init file: $(grep init_file elsewhere/o/runs/$r/scene.resolved.yaml)"
  done
  (cd sw && "$TAXIS" sweep grid.yaml --out o2 --quiet) || fail "the sweep from its folder"
  cmp -s elsewhere/o/runs/0001/series.csv sw/o2/runs/0001/series.csv || fail "the same sweep made other runs from another folder"
  # a resolved sweep run again from yet another folder: the same runs
  (cd / && "$TAXIS" sweep "$T/elsewhere/o/sweep.resolved.yaml" --out "$T/o3" --quiet) || fail "the resolved sweep from /"
  cmp -s elsewhere/o/runs/0000/series.csv o3/runs/0000/series.csv || fail "the resolved sweep made other runs"
  # --set: against the working folder
  (cd sw && "$TAXIS" sweep grid.yaml --out "$T/o4" --quiet --set agents.h_min=0.09) || fail "--set sweep"
  printf 'scene: s.yaml\nset:\n  agents.init: file\nseeds: 1\n' > sw/one.yaml
  (cd sw && "$TAXIS" sweep one.yaml --out "$T/o5" --quiet --set agents.init_file=b.csv) || fail "--set of a path"
  grep -q "$T/sw/b.csv" o5/sweep.resolved.yaml || fail "--set's path is not absolute: $(grep init_file o5/sweep.resolved.yaml)"
  ;;
firstsecond)
  # a run with a movie interrupted before the movie's first whole second
  # (fps x render.every steps) has no checkpoint: --resume starts it
  # again from step 0, says so, and ends as the run that never stopped;
  # what it draws with is checked before it clears the folder
  small_scene s.yaml 420
  printf 'render:\n  width: 64\n  height: 64\n  every: 20\n  shader_dir: sh\nvideo:\n  fps: 20\nfigure:\n  plots: false\n' >> s.yaml
  cp -r "$HERE/../shaders" sh
  "$TAXIS" run s.yaml --out ref --quiet || fail "reference run"
  "$TAXIS" run s.yaml --out i --quiet &
  pid=$!
  for k in $(seq 300); do [ -s i/frames/000040.png ] && break; sleep 0.02; done
  kill -INT $pid
  wait $pid
  rc=$?
  [ "$rc" = 130 ] || fail "SIGINT: exit $rc, expected 130"
  [ ! -e i/checkpoint ] || fail "a checkpoint before the movie's first whole second (the test needs none)"
  # a shader broken since: refused before the folder is cleared to start again
  listing() { (cd "$1" && find . -printf '%p %s %T@\n' | sort && find . -type f -exec md5sum {} + | sort); }
  listing i > i.before
  cp sh/points.frag points.keep
  printf 'void main() { this is not glsl; }\n' > sh/points.frag
  expect_refused 2 "^taxis: --resume: .*render.shader_dir: shader .*sh/points.frag: compile error" "$TAXIS" run --resume i
  listing i > i.after
  cmp -s i.before i.after || fail "a resume refused for its shader changed the folder: $(diff i.before i.after | head -4)"
  cp points.keep sh/points.frag
  "$TAXIS" run --resume i 2> err.txt || fail "--resume exited $?: $(cat err.txt)"
  grep -q "holds no checkpoint .*starts again from step 0" err.txt || fail "the resume did not say it starts again: $(cat err.txt)"
  for f in series.csv structures.csv events.csv movie.mp4 checkpoint frames/000000.png frames/000420.png; do
    cmp -s "ref/$f" "i/$f" || fail "$f differs from the run that never stopped"
  done
  ;;
pathkeys)
  # a path key or option names a file or folder taxis reads: what is not
  # one, or cannot be read, is refused when the scene or command line is
  # read -- "file:line: key: what is wrong", exit 2, nothing written --
  # never when the first frame needs it
  small_scene base.yaml 5
  mkfifo fifo
  : > notafont
  mkdir emptydir
  # scene KEY VALUE: base.yaml with KEY (section.name) set to VALUE, as s.yaml
  scene() {
    cp base.yaml s.yaml
    printf '%s:\n  %s: %s\n' "${1%%.*}" "${1#*.}" "$2" >> s.yaml
  }
  line=$(($(wc -l < base.yaml) + 2))
  refused() { # KEY VALUE WORDS: from the scene's line, and from --set
    scene "$1" "$2"
    expect_refused 2 "s.yaml:$line: $1: .*$3" "$TAXIS" run s.yaml --out o
    expect_refused 2 "^taxis: --set: $1: .*$3" "$TAXIS" run base.yaml --out o --set "$1=$2"
    [ ! -e o ] || fail "$1: $2: a refused run made its folder"
    rm -rf o
  }
  refused render.font / "'/' is a folder, not a file"
  refused render.font "$T" "is a folder, not a file"
  refused render.font "$T/nothere.ttf" "no such file"
  refused render.font fifo "is a FIFO, not a regular file"
  refused render.font /dev/null "is a device, not a regular file"
  refused render.font notafont "is not a font FreeType can read"
  refused render.shader_dir notafont "is not a folder"
  refused render.shader_dir "$T/nothere" "no such folder"
  refused render.shader_dir emptydir "the folder must hold every shader"
  if [ "$(id -u)" != 0 ]; then # root reads any file
    cp /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf locked.ttf && chmod 000 locked.ttf
    refused render.font locked.ttf "cannot be read"
  fi
  # taxis info reads the scene as run does
  scene render.font /
  expect_refused 2 "s.yaml:$line: render.font: '/' is a folder" "$TAXIS" info s.yaml
  # agents.init_file, read when agents.init = file (a resume whose init
  # file is gone takes the checkpoint's agents)
  expect_refused 2 "^taxis: --set: agents.init_file: '.*/fifo' is a FIFO, not a regular file" \
    "$TAXIS" run base.yaml --out o --set agents.init=file --set agents.init_file=fifo
  # a sweep's set and vary: each run's scene, before any run is made
  quiet_scene q.yaml 5
  printf 'scene: q.yaml\nseeds: 1\nset:\n  render.font: /\n' > sw.yaml
  expect_refused 2 "render.font: '/' is a folder, not a file" "$TAXIS" sweep sw.yaml --out so
  printf 'scene: q.yaml\nseeds: 1\nvary:\n  render.shader_dir: [emptydir, notafont]\n' > sw2.yaml
  expect_refused 2 "render.shader_dir: '.*notafont' is not a folder" "$TAXIS" sweep sw2.yaml --out so
  [ ! -e so ] || fail "a refused sweep made its folder"
  # the figure's font and run folders
  expect_refused 2 "^taxis figure: --font: '$T' is a folder, not a file" "$TAXIS" figure f.png emptydir --font "$T"
  expect_refused 2 "^taxis figure: --font: 'notafont' is not a font FreeType can read" "$TAXIS" figure f.png emptydir --font notafont
  expect_refused 2 "^taxis figure: a run folder: 'notafont' is not a folder" "$TAXIS" figure f.png notafont
  [ ! -e f.png ] || fail "a refused figure was written"
  ;;
shaders)
  # a shader that does not compile or link is refused before anything is
  # written -- exit 2, the scene's line of render.shader_dir, the shader's
  # file and GL's log on one line -- by a new run (--force too: the earlier
  # run's files stay), a sweep (each point, before any run; --task: its
  # run); never at the first frame, after the run has started. `info`
  # does not load the GL stack to compile them
  small_scene base.yaml 5
  cat >> base.yaml << 'YAML'
render:
  width: 64
  height: 64
  every: 5
video:
  enabled: false
figure:
  plots: false
YAML
  cp -r "$HERE/../shaders" good
  cp -r good bad && printf 'void main() { this is not glsl; }\n' > bad/points.frag
  cp -r good nolink && printf '#version 330 core\nout vec4 c;\nvoid nomain() { c = vec4(1.0); }\n' > nolink/points.frag
  sed 's/^render:$/render:\n  shader_dir: bad/' base.yaml > s.yaml
  line=$(($(grep -n '^render:' base.yaml | cut -d: -f1) + 1))
  expect_refused 2 "^taxis: s.yaml:$line: render.shader_dir: shader [^ ]*bad/points.frag: compile error: .*error.*; .*syntax error" \
    "$TAXIS" run s.yaml --out o
  [ "$(wc -l < "$T/err.txt")" = 1 ] || fail "the compile error is not one line: $(cat "$T/err.txt")"
  [ ! -e o ] || fail "a run refused for its shader made its folder"
  expect_refused 2 "^taxis: --set: render.shader_dir: shader [^ ]*nolink/points.vert + points.frag: link error: .*main" \
    "$TAXIS" run base.yaml --out o --set render.shader_dir=nolink
  [ ! -e o ] || fail "a run refused for its shader's link made its folder"
  # --force over an earlier run: refused before the earlier run is cleared
  "$TAXIS" run base.yaml --out o --quiet --set render.shader_dir=good || fail "a run with good shaders"
  [ -s o/frames/000005.png ] || fail "the run with good shaders drew no frame"
  listing() { (cd "$1" && find . -type f -printf '%p %s %T@\n' | sort && find . -type f -exec md5sum {} + | sort); }
  listing o > o.before
  expect_refused 2 "render.shader_dir: shader [^ ]*bad/points.frag: compile error" "$TAXIS" run s.yaml --out o --force
  listing o > o.after
  cmp -s o.before o.after || fail "--force with a bad shader changed the earlier run: $(diff o.before o.after | head -5)"
  # a sweep: every point's shaders, before any run starts
  printf 'scene: base.yaml\nseeds: 1\nvary:\n  render.shader_dir: [good, bad]\n' > sw.yaml
  expect_refused 2 "^taxis sweep: sw.yaml:4: render.shader_dir: shader .*/bad/points.frag: compile error" \
    "$TAXIS" sweep sw.yaml --out so
  [ ! -e so ] || fail "a sweep refused for a shader made its folder"
  rm -rf so
  expect_refused 2 "sw.yaml:4: render.shader_dir: shader .*/bad/points.frag: compile error" \
    "$TAXIS" sweep sw.yaml --out so --task 1
  [ ! -e so/runs ] || fail "a --task refused for a shader made its run"
  "$TAXIS" sweep sw.yaml --out so --task 0 --quiet || fail "--task 0 (good shaders) was refused"
  rm -rf so
  # info reads the scene as run does, but loads no GL to compile shaders
  # (docs/ROBUSTNESS.md): it says so
  opened() { LD_DEBUG=files "$@" 2>&1 > /dev/null | grep -Eo 'file=[^ ]*(taxis-media|OSMesa)[^ ]*' | sort -u; }
  "$TAXIS" info s.yaml > info.txt || fail "info of a scene with a bad shader exited $?"
  grep -q "^# render.shader_dir .*compiled by a run" info.txt || fail "info does not say the shaders are not compiled: $(tail -3 info.txt)"
  o=$(opened "$TAXIS" info s.yaml); [ -z "$o" ] || fail "taxis info opened $o"
  # a sweep whose runs draw nothing does not build their shaders
  quiet_scene q.yaml 5
  printf 'scene: q.yaml\nseeds: 1\nvary:\n  render.shader_dir: [good, bad]\n' > swq.yaml
  "$TAXIS" sweep swq.yaml --out sq --quiet || fail "a sweep of runs that draw nothing, with a bad shader folder, failed"
  ;;
recheck)
  # a resume checks what a fresh run checks before it draws -- the font
  # FreeType reads, the shaders GL builds -- exit 2 before it touches the
  # folder; the font of the plots, read after the last step, is checked
  # before the first
  draw_scene base.yaml
  "$TAXIS" run base.yaml --out r --quiet || fail "the first run"
  listing() { (cd "$1" && find . -printf '%p %s %T@\n' | sort && find . -type f -exec md5sum {} + | sort); }
  listing r > r.before
  unchanged() { listing r > r.after; cmp -s r.before r.after || fail "$1: the refused resume changed the folder: $(diff r.before r.after | head -4)"; }
  fline=$(grep -n '^  font:' r/scene.resolved.yaml | cut -d: -f1)
  sline=$(grep -n '^  shader_dir:' r/scene.resolved.yaml | cut -d: -f1)
  cp f.ttf f.keep
  : > f.ttf
  expect_refused 2 "^taxis: --resume: .*r/scene.resolved.yaml:$fline: render.font: '.*f.ttf' is not a font FreeType can read" \
    "$TAXIS" run --resume r --set time.steps=20
  unchanged "an empty font"
  echo not-a-font > f.ttf
  expect_refused 2 "render.font: '.*f.ttf' is not a font FreeType can read" "$TAXIS" run --resume r --set time.steps=20
  unchanged "a text file as the font"
  cp f.keep f.ttf
  cp sh/points.frag points.keep
  printf 'void main() { this is not glsl; }\n' > sh/points.frag
  expect_refused 2 "^taxis: --resume: .*r/scene.resolved.yaml:$sline: render.shader_dir: shader .*sh/points.frag: compile error" \
    "$TAXIS" run --resume r --set time.steps=20
  unchanged "a shader that does not compile"
  rm sh/points.frag
  expect_refused 2 "render.shader_dir: the folder must hold every shader (points.frag)" "$TAXIS" run --resume r --set time.steps=20
  unchanged "a shader gone"
  cp points.keep sh/points.frag
  "$TAXIS" run --resume r --set time.steps=20 --quiet || fail "the resume once the files are back"
  # the plots' font (render.enabled, no frames), read after the last step
  echo not-a-font > bad.ttf
  expect_refused 2 "^taxis: --set: render.font: '.*bad.ttf' is not a font FreeType can read" \
    "$TAXIS" run base.yaml --out p --set render.png=false --set figure.plots=true --set render.font=bad.ttf
  [ ! -e p ] || fail "a run refused for its plots' font made its folder"
  ;;
drawhash)
  # the contents of render.font and render.shader_dir decide the frames
  # after a resume as the keys do: a resume with another font that
  # FreeType reads, or a shader edited that still compiles, is refused
  # with exit 2 before the folder is touched, not drawn otherwise
  draw_scene base.yaml
  "$TAXIS" run base.yaml --out r --quiet || fail "the first run"
  "$TAXIS" run base.yaml --out whole --quiet --set time.steps=20 || fail "the unbroken run"
  listing() { (cd "$1" && find . -printf '%p %s %T@\n' | sort && find . -type f -exec md5sum {} + | sort); }
  listing r > r.before
  cp f.ttf f.keep
  cp /usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf f.ttf
  expect_refused 2 "written for another scene .*render.font or render.shader_dir" \
    "$TAXIS" run --resume r --set time.steps=20
  cp f.keep f.ttf
  cp sh/points.frag points.keep
  printf '\n// an edit that still compiles\n' >> sh/points.frag
  expect_refused 2 "written for another scene .*render.font or render.shader_dir" \
    "$TAXIS" run --resume r --set time.steps=20
  cp points.keep sh/points.frag
  listing r > r.after
  cmp -s r.before r.after || fail "a refused resume changed the folder: $(diff r.before r.after | head -4)"
  "$TAXIS" run --resume r --set time.steps=20 --quiet || fail "the resume with the files as they were"
  for f in 000015.png 000020.png; do
    cmp -s r/frames/$f whole/frames/$f || fail "resumed with the same files: frames/$f differs from the unbroken run's"
  done
  ;;
relpaths)
  # relative render.font and render.shader_dir are the working folder's,
  # recorded absolute, so that a resume (or a rerun of scene.resolved.yaml)
  # from another folder reads the files the run began with; the plots at
  # the end take the run's own name and count, not its scene.resolved.yaml
  # read again with a new run's checks
  draw_scene base.yaml
  "$TAXIS" run base.yaml --out r --quiet || fail "the first run"
  "$TAXIS" run base.yaml --out whole --quiet --set time.steps=20 || fail "the unbroken run"
  grep -q "^  font: \"$T/f.ttf\"" r/scene.resolved.yaml || fail "render.font not recorded absolute: $(grep font: r/scene.resolved.yaml)"
  grep -q "^  shader_dir: \"$T/sh\"" r/scene.resolved.yaml || fail "render.shader_dir not recorded absolute: $(grep shader_dir: r/scene.resolved.yaml)"
  # from another folder, where f.ttf is not a font and sh is not there:
  # the files the run began with, and the frames of the unbroken run
  mkdir elsewhere && echo not-a-font > elsewhere/f.ttf
  (cd elsewhere && "$TAXIS" run --resume ../r --set time.steps=20 --quiet) || fail "a resume from another folder"
  for f in 000010.png 000015.png 000020.png; do
    cmp -s r/frames/$f whole/frames/$f || fail "resumed from another folder: frames/$f differs from the unbroken run's"
  done
  (cd elsewhere && "$TAXIS" run ../r/scene.resolved.yaml --out ../again --quiet --set time.steps=20) || fail "a rerun of scene.resolved.yaml from another folder"
  cmp -s again/frames/000020.png whole/frames/000020.png || fail "scene.resolved.yaml rerun from another folder: another frame"
  # a run whose init file is gone since it began resumes (from the
  # checkpoint's agents) and ends with its plots
  awk 'BEGIN { srand(3); print "x,y"; for (i = 0; i < 300; i++) printf "%.6f,%.6f\n", rand() - 0.5, rand() - 0.5 }' > init.csv
  "$TAXIS" run base.yaml --out i --quiet --set render.png=false --set figure.plots=true \
    --set agents.init=file --set agents.init_file=init.csv || fail "a run from an init file"
  rm init.csv i/active.png i/structures.png
  "$TAXIS" run --resume i --set time.steps=20 --quiet > /dev/null 2> i.err || fail "the resume of a run whose init file is gone exited $?: $(cat i.err)"
  [ -s i/active.png ] && [ -s i/structures.png ] || fail "the resume of a run whose init file is gone made no plots"
  ;;
sigrace)
  # SIGINT between a sweep's fork and its run's exec (the child holds the
  # sweep's handler then: strace holds its dup2 of the log for a second to
  # open that window wide), or before the run has its own handlers, is
  # neither swallowed by the run nor lost by the sweep: the sweep ends
  # within seconds, its runs marked interrupted, nothing half-written; the
  # same through --task
  strace -f -qq -o /dev/null true 2> /dev/null || { echo "harden sigrace: skipped (no strace, or no ptrace here)"; exit 0; }
  # LeakSanitizer cannot run under ptrace (it stops every process at exit
  # with a fatal error): in a sanitized build the traced ones go without it
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
  quiet_scene long.yaml 1000000
  printf 'scene: long.yaml\nseeds: 2\n' > sw.yaml
  # sweep_held OUT ARGS...: the sweep under strace, SIGINT once both runs
  # are in the window (their logs are open; their execve is held)
  sweep_held() {
    local out=$1
    shift
    strace -f -qq -o /dev/null -e trace=dup2 -e inject=dup2:delay_exit=1000000 \
      "$TAXIS" sweep sw.yaml --out "$out" --quiet "$@" 2> "$out.err" &
    local tracer=$! sweep="" k logs
    [ "$1" = --task ] && logs=1 || logs=2
    for k in $(seq 200); do
      sweep=$(pgrep -P $tracer | head -1)
      [ -n "$sweep" ] && [ "$(ls "$out"/status/*.log 2> /dev/null | wc -l)" -ge "$logs" ] && break
      sleep 0.05
    done
    [ -n "$sweep" ] || fail "$out: no sweep process under strace"
    kill -INT "$sweep"
    for k in $(seq 200); do kill -0 $tracer 2> /dev/null || break; sleep 0.1; done
    if kill -0 $tracer 2> /dev/null; then
      fail "$out: the sweep did not end within 20 s of SIGINT (the signal was lost)"
      kill -KILL $(pgrep -P "$sweep") "$sweep" $tracer
    fi
    wait $tracer
    rc=$?
  }
  sweep_held o --jobs 2
  [ "$rc" = 130 ] || fail "SIGINT: the sweep exited $rc, not 130: $(cat o.err)"
  for r in 0000 0001; do
    grep -q 'status: interrupted' "o/status/$r.yaml" 2> /dev/null \
      || fail "run $r is not marked interrupted: $(cat "o/status/$r.yaml" 2> /dev/null)"
  done
  [ -z "$(find o -name '*.part' -o -name '*.tmp')" ] || fail "half-written files: $(find o -name '*.part' -o -name '*.tmp')"
  sweep_held t --task 1
  [ "$rc" = 130 ] || fail "SIGINT: --task 1 exited $rc, not 130: $(cat t.err)"
  grep -q 'status: interrupted' t/status/0001.yaml 2> /dev/null \
    || fail "--task 1: the run is not marked interrupted: $(cat t/status/0001.yaml 2> /dev/null)"
  ;;
*)
  fail "unknown case $CASE"
  ;;
esac

test_end "harden $CASE"
