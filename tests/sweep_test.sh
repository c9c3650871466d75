#!/usr/bin/env bash
# sweep_test.sh TAXIS CASE: end-to-end checks of `taxis sweep` (INTERFACE.md,
# "Sweeps"): the table against each run's series.csv, runs equal to `taxis
# run`, resume after a kill, interruption, failing points, bad sweep files,
# the figure, MPI ranks against --jobs 1, a real Slurm job array.
set -u
TAXIS=$1
CASE=$2
HERE=$(cd "$(dirname "$0")" && pwd)
. "$HERE/lib.sh"
test_begin sweep
# the sweeps' core slots (docs/SWEEPS.md) in the test's own folder, so that
# tests running side by side do not wait for each other's cores
export TMPDIR=$T

# A tiny scene: 300 agents, 20 steps, detection, no frames.
small_scene "$T/small.yaml" 20
cat >> "$T/small.yaml" <<'YAML'
render:
  enabled: false
video:
  enabled: false
output:
  dump_every: 10
figure:
  plots: false
YAML

# 2 values x 2 values x 2 seeds = 8 runs
cat > "$T/grid.yaml" <<'YAML'
scene: small.yaml
set:
  time.steps: 30
vary:
  agents.diffusivity: [1e-3, 1e-2]
  agents.sensitivity: [0.05, 0.5]
seeds: [1, 2]
YAML

# col FILE NAME: the column number of NAME in FILE's header
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }

# check_table DIR: every row of DIR/results.csv against its run's series.csv
check_table() {
  local d=$1 tab=$1/results.csv
  head -1 "$tab" | grep -qx 'run,agents.diffusivity,agents.sensitivity,seed,status,message,steps,wall_seconds,structures,active,max_density,signal_total,cfl,structures_mean,groups,ari,joins,join_closest,join_youngest,join_least_dense,join_smallest' \
    || fail "results.csv header: $(head -1 "$tab")"
  [ "$(tail -n +2 "$tab" | wc -l)" = 8 ] || fail "results.csv should have 8 rows"
  local run D S seed st msg steps wall str act maxd sig cfl smean groups ari joins jc jy jl js
  while IFS=, read -r run D S seed st msg steps wall str act maxd sig cfl smean groups ari joins jc jy jl js; do
    local s=$d/runs/$run/series.csv
    [ "$st" = ok ] || { fail "run $run: status $st"; continue; }
    [ -s "$s" ] || { fail "run $run: no series.csv"; continue; }
    # the last row's figures, as series.csv writes them
    local want
    want=$(tail -1 "$s" | awk -F, -v a="$(col "$s" step)" -v b="$(col "$s" structures)" -v c="$(col "$s" active)" \
           -v e="$(col "$s" max_density)" -v f="$(col "$s" signal_total)" -v g="$(col "$s" cfl)" \
           '{ print $a "," $b "," $c "," $e "," $f "," $g }')
    [ "$steps,$str,$act,$maxd,$sig,$cfl" = "$want" ] || fail "run $run: table $steps,$str,$act,$maxd,$sig,$cfl, series.csv $want"
    # structures_mean: over the last tenth of the rows
    local mean
    mean=$(awk -F, -v c="$(col "$s" structures)" 'NR > 1 { v[NR] = $c; n = NR } END { k = int((n - 1) / 10); if (k < 1) k = 1; for (i = n - k + 1; i <= n; i++) s += v[i]; printf "%.6f", s / k }' "$s")
    awk -v a="$smean" -v b="$mean" 'BEGIN { exit !((a - b) ^ 2 < 1e-12) }' || fail "run $run: structures_mean $smean, from series.csv $mean"
    # groups and ari: the last row that counted them
    local gwant
    gwant=$(awk -F, -v g="$(col "$s" groups)" -v r="$(col "$s" ari)" 'NR > 1 && $g != "" { w = $g "," $r } END { print w }' "$s")
    [ -n "$gwant" ] && [ "$groups,$ari" = "$gwant" ] || fail "run $run: table groups,ari $groups,$ari, series.csv $gwant"
    # the joins: counted from joins.csv, empty without detection
    local j=$d/runs/$run/joins.csv want_j=",,,,"
    [ -f "$j" ] && want_j=$(awk -F, 'NR > 1 { n++; for (q = 9; q <= 12; q++) s[q] += $q }
      END { if (n) printf "%d,%.6f,%.6f,%.6f,%.6f", n, s[9] / n, s[10] / n, s[11] / n, s[12] / n; else printf "0,,,," }' "$j")
    local got_j
    got_j=$(awk -F, -v a="$joins" -v b="$jc" -v c="$jy" -v e="$jl" -v f="$js" 'BEGIN {
      if (b == "") printf "%s,,,,", a; else printf "%d,%.6f,%.6f,%.6f,%.6f", a, b, c, e, f }')
    [ "$got_j" = "$want_j" ] || fail "run $run: joins $got_j in the table, $want_j in joins.csv"
    # the run was made with its row's keys
    grep -q "diffusivity: $(awk -v v="$D" 'BEGIN { printf "%g", v }')\$" "$d/runs/$run/scene.resolved.yaml" || fail "run $run: not Da = $D"
    grep -q "seed: $seed\$" "$d/runs/$run/scene.resolved.yaml" || fail "run $run: not seed $seed"
  done < <(tail -n +2 "$tab")
}

case "$CASE" in
table)
  (cd "$T" && "$TAXIS" sweep grid.yaml --jobs 2 --quiet) || fail "sweep exited $?"
  [ -s "$T/out/grid/sweep.resolved.yaml" ] || fail "default DIR out/grid lacks sweep.resolved.yaml"
  check_table "$T/out/grid"
  [ -z "$(find "$T/out/grid" -name '*.part' -o -name '*.tmp*')" ] || fail "temporary files left behind"
  # the seeds differ, the values differ: the runs are not copies
  cmp -s "$T/out/grid/runs/0000/series.csv" "$T/out/grid/runs/0001/series.csv" && fail "seeds 1 and 2 gave the same run"
  cmp -s "$T/out/grid/runs/0000/series.csv" "$T/out/grid/runs/0004/series.csv" && fail "Da 1e-3 and 1e-2 gave the same run"
  # the figure: a heatmap for two keys, a line for one
  head -c 8 "$T/out/grid/sweep.png" | od -An -c | grep -q 'P   N   G' || fail "sweep.png is not a PNG"
  "$TAXIS" sweep "$T/grid.yaml" --out "$T/one" --set agents.sensitivity=0.1 --quiet 2> "$T/err.txt" \
    && fail "--set of a varied key accepted"
  printf 'scene: small.yaml\nvary:\n  agents.diffusivity: [1e-3, 1e-2, 1e-1]\nseeds: 2\nset:\n  render.enabled: true\n  render.width: 64\n  render.height: 64\n  render.every: 10\n' > "$T/line.yaml"
  "$TAXIS" sweep "$T/line.yaml" --out "$T/line" --quiet || fail "line sweep"
  [ -s "$T/line/sweep.png" ] || fail "no sweep.png for one key"
  [ -s "$T/line/montage.png" ] || fail "rendered runs but no montage.png"
  [ -e "$T/out/grid/montage.png" ] && fail "montage.png without frames"
  ;;
metric)
  # sweep.png plots the column --metric names: structures by default (the
  # same bytes as --metric structures), another column another picture; an
  # unknown one exits 2 with the figure untouched
  printf 'scene: small.yaml\nvary:\n  agents.diffusivity: [1e-3, 1e-2, 1e-1]\nseeds: 2\n' > "$T/line.yaml"
  "$TAXIS" sweep "$T/line.yaml" --out "$T/m" --quiet || fail "line sweep"
  cp "$T/m/sweep.png" "$T/default.png"
  "$TAXIS" sweep "$T/line.yaml" --out "$T/m" --collect --metric structures --quiet || fail "--metric structures"
  cmp -s "$T/m/sweep.png" "$T/default.png" || fail "--metric structures differs from the default plot"
  "$TAXIS" sweep "$T/line.yaml" --out "$T/m" --collect --metric max_density --quiet || fail "--metric max_density"
  cmp -s "$T/m/sweep.png" "$T/default.png" && fail "--metric max_density plots the same as structures"
  cp "$T/m/sweep.png" "$T/maxd.png"
  "$TAXIS" sweep "$T/line.yaml" --out "$T/m" --collect --metric nonesuch 2> "$T/err.txt"
  [ $? = 2 ] && grep -q 'nonesuch: not a column' "$T/err.txt" || fail "--metric nonesuch: $(cat "$T/err.txt")"
  cmp -s "$T/m/sweep.png" "$T/maxd.png" || fail "a refused --metric changed sweep.png"
  ;;
equal)
  "$TAXIS" sweep "$T/grid.yaml" --out "$T/sw" --jobs 2 --quiet || fail "sweep exited $?"
  # run 0005 is Da = 1e-2, chi = 0.05, seed 2; taxis run with the same keys
  "$TAXIS" run "$T/small.yaml" --out "$T/by-hand" --quiet --threads 1 --set time.steps=30 \
    --set agents.diffusivity=1e-2 --set agents.sensitivity=0.05 --set time.seed=2 || fail "taxis run"
  for f in series.csv structures.csv events.csv particles/000010.csv particles/000030.csv links/000030.csv scene.resolved.yaml; do
    cmp -s "$T/sw/runs/0005/$f" "$T/by-hand/$f" || fail "runs/0005/$f differs from taxis run's"
  done
  [ "$(cd "$T/sw/runs/0005" && find . -type f | sort)" = "$(cd "$T/by-hand" && find . -type f | sort)" ] \
    || fail "the run folder does not hold the files of taxis run"
  ;;
resolved)
  # DIR/sweep.resolved.yaml is a sweep file: run from another folder into a
  # new DIR it gives the same runs and writes itself back byte for byte;
  # into its own DIR it finds every run done
  "$TAXIS" sweep "$T/grid.yaml" --out "$T/a" --quiet --set render.enabled=false --set time.steps=25 \
    || fail "sweep exited $?"
  r=$T/a/sweep.resolved.yaml
  grep -q '^  time.steps: "25"$' "$r" || fail "the --set time.steps=25 is not the one in force: $(cat "$r")"
  [ "$(grep -c 'time.steps' "$r")" = 1 ] || fail "time.steps written twice: $(cat "$r")"
  grep -q "^scene: \"$(cd "$T" && pwd -P)/small.yaml\"$" "$r" || fail "the scene is not by its absolute path: $(cat "$r")"
  mkdir -p "$T/elsewhere"
  (cd "$T/elsewhere" && "$TAXIS" sweep "$r" --out "$T/b" --quiet) || fail "sweep of sweep.resolved.yaml exited $?"
  cmp -s "$r" "$T/b/sweep.resolved.yaml" || fail "the resolved sweep does not write itself back: $(diff "$r" "$T/b/sweep.resolved.yaml")"
  diff <(cut -d, -f1-7,9- "$T/a/results.csv") <(cut -d, -f1-7,9- "$T/b/results.csv") > "$T/diff.txt" \
    || fail "the resolved sweep gives another table: $(cat "$T/diff.txt")"
  cmp -s "$T/a/runs/0005/series.csv" "$T/b/runs/0005/series.csv" || fail "run 0005 differs"
  "$TAXIS" sweep "$r" --out "$T/a" 2> "$T/again.txt" || fail "the resolved sweep into its own DIR exited $?"
  grep -q "(8 of them done before)" "$T/again.txt" || fail "runs were run again: $(cat "$T/again.txt")"
  # its counts are checked: an edit that changes the runs is refused
  sed 's/^runs: 8$/runs: 9/' "$r" > "$T/edited.yaml"
  "$TAXIS" sweep "$T/edited.yaml" --out "$T/never" > /dev/null 2> "$T/err.txt"
  [ $? = 2 ] && grep -q "edited.yaml:[0-9]*: runs: 9, but vary and seeds make 8" "$T/err.txt" \
    || fail "an edited run count: $(cat "$T/err.txt")"
  # a key set twice is an error, not the last one silently
  printf 'scene: small.yaml\nset:\n  time.steps: 3\n  time.steps: 4\n' > "$T/twice.yaml"
  "$TAXIS" sweep "$T/twice.yaml" --out "$T/never" > /dev/null 2> "$T/err.txt"
  [ $? = 2 ] && grep -q "twice.yaml:4: time.steps: set twice (first at line 3)" "$T/err.txt" \
    || fail "a key set twice: $(cat "$T/err.txt")"
  [ -e "$T/never" ] && fail "a refused sweep wrote output"
  ;;
resume)
  # runs long enough (about 0.8 s each on a quiet machine) that the kill,
  # once results.csv shows two done, comes before the last has ended
  printf 'scene: small.yaml\nset:\n  time.steps: 800\nvary:\n  agents.diffusivity: [1e-3, 2e-3, 5e-3, 1e-2, 2e-2, 5e-2]\nseeds: 1\n' > "$T/r.yaml"
  "$TAXIS" sweep "$T/r.yaml" --out "$T/r" --jobs 1 --quiet &
  pid=$!
  for i in $(seq 1 300); do [ -e "$T/r/status/0001.yaml" ] && break; sleep 0.1; done
  # the table follows the runs as they finish (rewritten at most once a second)
  for i in $(seq 1 300); do [ "$(grep -c ',ok,' "$T/r/results.csv" 2> /dev/null)" -ge 2 ] && break; sleep 0.1; done
  [ "$(grep -c ',ok,' "$T/r/results.csv" 2> /dev/null)" -ge 2 ] || fail "results.csv does not show the finished runs while the sweep runs"
  kill -KILL $pid
  wait $pid 2> /dev/null
  sleep 0.5
  done_before=$(ls "$T/r/status" | grep -c '\.yaml$')
  [ "$done_before" -ge 2 ] && [ "$done_before" -lt 6 ] || fail "expected 2 to 5 runs done before the kill, got $done_before"
  stat -c '%i %Y' "$T"/r/status/*.yaml > "$T/before.txt"
  "$TAXIS" sweep "$T/r.yaml" --out "$T/r" --jobs 1 2> "$T/err.txt" || fail "resumed sweep exited $?: $(cat "$T/err.txt")"
  # the finished runs were not run again: their status files are untouched
  while read -r ino mt; do grep -q "^$ino " <(stat -c '%i %Y' "$T"/r/status/*.yaml) || fail "a finished run was run again"; done < "$T/before.txt"
  # (the run that was going when the kill came may have left a checkpoint:
  # the summary then adds ", 1 resumed from a checkpoint")
  grep -Eq "\($done_before of them done before(, 1 resumed from a checkpoint)?\)" "$T/err.txt" \
    || fail "summary does not count $done_before done before: $(cat "$T/err.txt")"
  [ "$(grep -c ',ok,' "$T/r/results.csv")" = 6 ] || fail "after resume not every run is ok: $(cat "$T/r/results.csv")"
  # a changed sweep that would reuse the folders for other keys is refused
  sed 's/time.steps: 800/time.steps: 801/' "$T/r.yaml" > "$T/r2.yaml"
  "$TAXIS" sweep "$T/r2.yaml" --out "$T/r" --quiet 2> "$T/err.txt"
  [ $? = 2 ] || fail "a changed sweep into the same DIR: not exit 2"
  grep -q "other keys" "$T/err.txt" || fail "changed sweep: $(cat "$T/err.txt")"
  ;;
interrupt)
  printf 'scene: small.yaml\nset:\n  time.steps: 100000\nvary:\n  agents.diffusivity: [1e-3, 1e-2, 1e-1]\n' > "$T/i.yaml"
  printf 'scene: small.yaml\nset:\n  time.steps: 20\n' > "$T/quick.yaml"
  "$TAXIS" sweep "$T/i.yaml" --out "$T/i" --jobs 2 --quiet &
  pid=$!
  for i in $(seq 1 100); do [ -e "$T/i/runs/0001/scene.resolved.yaml" ] && break; sleep 0.1; done
  sleep 1
  kill -INT $pid
  wait $pid
  rc=$?
  [ "$rc" = 130 ] || fail "SIGINT: exit $rc, expected 130"
  grep -q '^0000,1e-3,1,interrupted,' "$T/i/results.csv" || fail "run 0000 not interrupted: $(cat "$T/i/results.csv")"
  grep -q '^0002,1e-1,1,pending,' "$T/i/results.csv" || fail "run 0002 not pending"
  # the interrupted runs finalised their files (taxis run's SIGINT path)
  [ "$(wc -l < "$T/i/runs/0000/series.csv")" -gt 2 ] || fail "interrupted run left no series"
  ;;
share)
  # Two sweeps side by side on one core: with the core slots their runs
  # take turns, so no run of one overlaps a run of the other. A run's span:
  # from its log's creation (nothing is logged with --quiet) to the last
  # file it wrote.
  printf 'scene: small.yaml\nset:\n  time.steps: 150\nvary:\n  agents.diffusivity: [1e-3, 2e-3, 5e-3]\n' > "$T/s.yaml"
  taskset -c 0 "$TAXIS" sweep "$T/s.yaml" --out "$T/sa" --quiet &
  a=$!
  taskset -c 0 "$TAXIS" sweep "$T/s.yaml" --out "$T/sb" --quiet &
  b=$!
  wait $a || fail "first sweep exited $?"
  wait $b || fail "second sweep exited $?"
  span() {  # span DIR RUN: start end, in seconds
    local st en
    st=$(stat -c %.9Y "$1/status/$2.log")
    en=$(find "$1/runs/$2" -type f -printf '%T@\n' | sort -g | tail -1)
    echo "$st $en"
  }
  for ra in 0000 0001 0002; do
    for rb in 0000 0001 0002; do
      read -r s1 e1 <<< "$(span "$T/sa" $ra)"
      read -r s2 e2 <<< "$(span "$T/sb" $rb)"
      awk -v s1="$s1" -v e1="$e1" -v s2="$s2" -v e2="$e2" 'BEGIN { exit !(e1 <= s2 || e2 <= s1) }' \
        || fail "run $ra of one sweep [$s1, $e1] overlaps run $rb of the other [$s2, $e2] on one core"
    done
  done
  check_ok() { [ "$(grep -c ',ok,' "$1/results.csv")" = 3 ] || fail "$1: not 3 runs ok: $(cat "$1/results.csv")"; }
  check_ok "$T/sa"
  check_ok "$T/sb"
  # the runs are the same whichever sweep ran them
  cmp -s "$T/sa/runs/0001/series.csv" "$T/sb/runs/0001/series.csv" || fail "the two sweeps' run 0001 differ"
  ;;
fail)
  printf 'scene: small.yaml\nset:\n  time.cfl_action: stop\nvary:\n  time.cfl_limit: [1, 1e-6]\nseeds: 2\n' > "$T/f.yaml"
  "$TAXIS" sweep "$T/f.yaml" --out "$T/f" --jobs 2 2> "$T/err.txt"
  rc=$?
  [ "$rc" = 1 ] || fail "a failing point: exit $rc, expected 1"
  [ "$(grep -c ',ok,' "$T/f/results.csv")" = 2 ] || fail "the good point's runs should be ok: $(cat "$T/f/results.csv")"
  [ "$(grep -c ',failed,"step 1: Courant number' "$T/f/results.csv")" = 2 ] || fail "the bad point's runs should fail at step 1: $(cat "$T/f/results.csv")"
  grep -q 'run 0002 failed: step 1' "$T/err.txt" || fail "the failure is not reported: $(cat "$T/err.txt")"
  # a failed run is an outcome: running the sweep again does not repeat it
  "$TAXIS" sweep "$T/f.yaml" --out "$T/f" --quiet
  [ $? = 1 ] || fail "resumed failing sweep should still exit 1"
  ;;
errors)
  # bad_sweep LINE KEY TEXT: a sweep file wrong at LINE for KEY, exit 2, nothing written
  bad_sweep() {
    local line=$1 key=$2 f="$T/bad$RANDOM.yaml"
    printf '%s\n' "$3" > "$f"
    "$TAXIS" sweep "$f" --out "$T/never" > /dev/null 2> "$T/err.txt"
    local rc=$?
    [ "$rc" = 2 ] || fail "sweep ($key) exited $rc, expected 2"
    grep -q -- "^taxis sweep: $f:$line: $key: " "$T/err.txt" || fail "sweep ($key): $(cat "$T/err.txt")"
    [ -e "$T/never" ] && fail "a bad sweep ($key) wrote output"
  }
  bad_sweep 3 agents.diffusivity $'scene: small.yaml\nvary:\n  agents.diffusivity: [1e-3, -1]'
  bad_sweep 6 agents.count $'scene: small.yaml\nvary:\n  agents.diffusivity: [1e-3]\n  agents.count:\n    - 10\n    - many'
  bad_sweep 3 agents.colour $'scene: small.yaml\nset:\n  agents.colour: red'
  bad_sweep 3 agents.nosuch $'scene: small.yaml\nvary:\n  agents.nosuch: [1, 2]'
  bad_sweep 3 time.cfl_action $'scene: small.yaml\nset:\n  time.cfl_action: sometimes'
  bad_sweep 1 scene $'scene: missing.yaml'
  bad_sweep 2 seeds $'scene: small.yaml\nseeds: [1, two]'
  bad_sweep 2 seeds $'scene: small.yaml\nseeds: 0'
  bad_sweep 2 oops $'scene: small.yaml\noops: 3'
  bad_sweep 3 agents.diffusivity $'scene: small.yaml\nvary:\n  agents.diffusivity: 1e-3'
  bad_sweep 3 time.seed $'scene: small.yaml\nvary:\n  time.seed: [1, 2]\nseeds: 2'
  bad_sweep 4 yaml $'scene: small.yaml\nvary: [1,\n'
  # the text checks a scene passes: one document, UTF-8, no NUL, a bounded depth
  bad_sweep 2 yaml $'scene: small.yaml\n---\nscene: other.yaml'
  bad_sweep 1 yaml $'scene: small\xff.yaml'
  printf 'scene: small.yaml\nset:\n  time.steps\0: 3\n' > "$T/nul.yaml"
  "$TAXIS" sweep "$T/nul.yaml" --out "$T/never" > /dev/null 2> "$T/err.txt"
  grep -q ":3: yaml: a NUL byte" "$T/err.txt" || fail "a NUL byte: $(cat "$T/err.txt")"
  # a hostile nesting is refused as fast as a legal file is read (libyaml's
  # loader alone took minutes on this one)
  { printf 'scene: small.yaml\nvary:\n  a: '; head -c 300000 /dev/zero | tr '\0' '['; } > "$T/deep.yaml"
  timeout 20 "$TAXIS" sweep "$T/deep.yaml" --out "$T/never" > /dev/null 2> "$T/err.txt"
  rc=$?
  [ $rc = 2 ] && grep -q ":3: yaml: nested deeper than" "$T/err.txt" \
    || fail "a 300000-deep nesting: exit $rc: $(head -c 300 "$T/err.txt")"
  # a cross-key error of one point names the line of the value that causes it
  bad_sweep 6 agents.init_file $'scene: small.yaml\nvary:\n  agents.diffusivity: [1e-3]\n  agents.init:\n    - uniform\n    - file'
  "$TAXIS" sweep "$T/nofile.yaml" > /dev/null 2> "$T/err.txt"; [ $? = 2 ] || fail "a missing sweep file: not exit 2"
  "$TAXIS" sweep > /dev/null 2>&1; [ $? = 2 ] || fail "no sweep file: not exit 2"
  "$TAXIS" sweep "$T/grid.yaml" --jobs 0 > /dev/null 2>&1; [ $? = 2 ] || fail "--jobs 0: not exit 2"
  "$TAXIS" sweep "$T/grid.yaml" --out "$T/x" --task 8 > /dev/null 2>&1; [ $? = 2 ] || fail "--task past the runs: not exit 2"
  ;;
mpi)
  command -v mpirun > /dev/null || { fail "mpirun not found"; exit 1; }
  "$TAXIS" sweep "$T/grid.yaml" --out "$T/j1" --jobs 1 --quiet || fail "--jobs 1 exited $?"
  mpirun --allow-run-as-root --oversubscribe -np 2 "$TAXIS" sweep "$T/grid.yaml" --out "$T/mpi" --quiet \
    > "$T/mpi.txt" 2>&1 || fail "mpirun -np 2 exited $?: $(cat "$T/mpi.txt")"
  check_table "$T/mpi"
  # the same table, but for the wall times
  diff <(cut -d, -f1-7,9- "$T/j1/results.csv") <(cut -d, -f1-7,9- "$T/mpi/results.csv") > "$T/diff.txt" \
    || fail "mpirun -np 2 and --jobs 1 give different tables: $(cat "$T/diff.txt")"
  # rank 0 hands out the runs as they are asked for: a rank that starts very
  # late (a loaded machine) may find none left, so say how they went
  for r in 0 1; do
    grep -lq "^rank: $r\$" "$T"/mpi/status/*.yaml \
      || fail "rank $r ran no run (runs by rank: $(grep -h '^rank:' "$T"/mpi/status/*.yaml | sort | uniq -c | tr -s ' \n' ' '))"
  done
  for f in series.csv particles/000030.csv; do
    cmp -s "$T/j1/runs/0003/$f" "$T/mpi/runs/0003/$f" || fail "run 0003 $f differs under MPI"
  done
  ;;
slurm)
  # MaxArraySize 5: the 8 runs go in two job arrays (runs 0-4, then 5-7),
  # as a sweep past Slurm's default 1001 would
  SLURM_LOCAL_MAX_ARRAY=5 bash "$HERE/slurm_local.sh" start "$T/slurm" > "$T/slurm.txt" 2>&1 || { cat "$T/slurm.txt" >&2; fail "single-node Slurm did not start"; bash "$HERE/slurm_local.sh" stop "$T/slurm"; exit 1; }
  export SLURM_CONF="$T/slurm/slurm.conf"
  "$TAXIS" sweep "$T/grid.yaml" --out "$T/sl" --slurm > "$T/job.sh" || fail "--slurm exited $?"
  grep -q '^#SBATCH --array=0-4$' "$T/job.sh" || fail "the script's first array is not 0-4 (MaxArraySize 5): $(cat "$T/job.sh")"
  grep -q '^  for from in 5; do$' "$T/job.sh" || fail "the script does not submit runs 5-7 as a second array: $(cat "$T/job.sh")"
  sbatch --parsable "$T/job.sh" > "$T/jobid.txt" 2> "$T/sbatch.txt" || fail "sbatch: $(cat "$T/sbatch.txt")"
  # the collect job writes results.csv once every task has ended
  for i in $(seq 1 900); do
    [ -s "$T/sl/results.csv" ] && [ -z "$(squeue -h 2> /dev/null)" ] && break
    sleep 0.2
  done
  ls "$T/sl/slurm" | grep -q '^collect-' || fail "no collect job ran: $(ls "$T/sl/slurm")"
  [ -s "$T/sl/results.csv" ] || { fail "no results.csv from the collect job"; cat "$T"/sl/slurm/* >&2; }
  check_table "$T/sl"
  first=$(cat "$T/jobid.txt")
  [ "$(ls "$T/sl/slurm" | grep -c "^${first}_[0-4].out\$")" = 5 ] || fail "not 5 tasks in the first array: $(ls "$T/sl/slurm")"
  [ "$(ls "$T/sl/slurm" | grep -v "^${first}_" | grep -c '^[0-9]*_[0-2].out$')" = 3 ] || fail "not 3 tasks in the second array: $(ls "$T/sl/slurm")"
  [ "$(ls "$T"/sl/status/*.yaml | wc -l)" = 8 ] || fail "not every run has a status: $(ls "$T/sl/status")"
  "$TAXIS" sweep "$T/grid.yaml" --out "$T/j1" --jobs 1 --quiet || fail "--jobs 1 exited $?"
  diff <(cut -d, -f1-7,9- "$T/j1/results.csv") <(cut -d, -f1-7,9- "$T/sl/results.csv") > "$T/diff.txt" \
    || fail "the Slurm arrays and --jobs 1 give different tables: $(cat "$T/diff.txt")"
  bash "$HERE/slurm_local.sh" stop "$T/slurm"
  ;;
continue)
  # A run interrupted mid-way goes on from its checkpoint when the sweep is
  # run again, and ends as the run of a sweep that never stopped: stopped
  # by SIGINT (the runs checkpoint as they exit), by SIGKILL of the sweep
  # (its runs get SIGTERM and checkpoint), and with the checkpoint then
  # corrupted (refused by taxis run --resume: the run starts afresh).
  printf 'scene: small.yaml\nset:\n  time.steps: 160\n  output.checkpoint_every: 20\n  output.dump_every: 40\nvary:\n  agents.diffusivity: [1e-3, 1e-2, 3e-2]\n' > "$T/c.yaml"
  # on one core (taskset: the sweep gives each run the cores it may use),
  # so that the runs go one after the other, each on one thread
  one=(taskset -c 0 "$TAXIS" sweep "$T/c.yaml" --jobs 1)
  "${one[@]}" --out "$T/clean" --quiet || fail "the uninterrupted sweep exited $?"
  # same_runs DIR: every run folder and the table as the uninterrupted sweep's
  same_runs() {
    local d=$1 f
    for f in $(cd "$T/clean/runs" && find . -type f | sort); do
      cmp -s "$T/clean/runs/$f" "$d/runs/$f" || fail "$d: runs/$f differs from the uninterrupted sweep's"
    done
    [ "$(cd "$T/clean/runs" && find . -type f | sort)" = "$(cd "$d/runs" && find . -type f | sort)" ] \
      || fail "$d: the run folders do not hold the uninterrupted sweep's files"
    diff <(cut -d, -f1-6,8- "$T/clean/results.csv") <(cut -d, -f1-6,8- "$d/results.csv") > "$T/diff.txt" \
      || fail "$d: the table differs from the uninterrupted sweep's: $(cat "$T/diff.txt")"
  }
  # running TEXT: some process's command line holds TEXT (the runs the
  # killed sweep's death stopped may still be writing their checkpoint)
  running() {
    local f a
    for f in /proc/[0-9]*/cmdline; do
      { mapfile -d '' -t a < "$f"; } 2> /dev/null || continue
      [[ "${a[*]}" == *"$1"* ]] && return 0
    done
    return 1
  }
  # stop SIGNAL DIR: a sweep stopped while run 0001 is past step 80
  stop() {
    "${one[@]}" --out "$2" --quiet &
    local pid=$! i
    for i in $(seq 1 6000); do [ -e "$2/runs/0001/particles/000080.csv" ] && break; sleep 0.05; done
    [ -e "$2/runs/0001/particles/000080.csv" ] || fail "$1: run 0001 never reached step 80"
    kill -"$1" $pid
    wait $pid 2> /dev/null
    for i in $(seq 1 600); do running "$2/runs/" || break; sleep 0.05; done
    [ -e "$2/status/0000.yaml" ] && [ ! -e "$2/status/0002.yaml" ] || fail "$1: not stopped in run 0001"
    [ -e "$2/runs/0001/checkpoint" ] || fail "$1: run 0001 left no checkpoint"
    [ "$(tail -1 "$2/runs/0001/series.csv" | cut -d, -f1)" -lt 160 ] || fail "$1: run 0001 ran to its end before the stop"
  }
  # resumed DIR: the sweep run again resumes run 0001 from a step past 0
  resumed() {
    "${one[@]}" --out "$1" 2> "$T/err.txt" || fail "$1: the sweep run again exited $?: $(cat "$T/err.txt")"
    grep -q "1 resumed from a checkpoint" "$T/err.txt" || fail "$1: the summary does not count a resumed run: $(cat "$T/err.txt")"
    local k
    k=$(sed -n 's/^taxis sweep: run 0001 resumed from its checkpoint at step \([0-9]*\)$/\1/p' "$1/status/0001.log")
    [ -n "$k" ] && [ "$k" -gt 0 ] || fail "$1: run 0001 did not resume from a step past 0: $(cat "$1/status/0001.log")"
    grep -q "resumed from its checkpoint" "$1/status/0002.log" && fail "$1: run 0002, never started, resumed"
  }
  stop INT "$T/int"
  grep -q '^0001,[^,]*,[^,]*,interrupted,' "$T/int/results.csv" || fail "SIGINT: run 0001 not interrupted in the table: $(cat "$T/int/results.csv")"
  resumed "$T/int"
  same_runs "$T/int"
  stop KILL "$T/kill"
  resumed "$T/kill"
  same_runs "$T/kill"
  stop INT "$T/bad"
  printf 'XXXX' | dd of="$T/bad/runs/0001/checkpoint" bs=1 seek=400 conv=notrunc 2> /dev/null
  "${one[@]}" --out "$T/bad" --quiet 2> "$T/err.txt" || fail "corrupt checkpoint: the sweep exited $?: $(cat "$T/err.txt")"
  grep -q "started afresh" "$T/bad/status/0001.log" || fail "corrupt checkpoint: run 0001 did not start afresh: $(cat "$T/bad/status/0001.log")"
  grep -q "corrupt checkpoint" "$T/bad/status/0001.log" || fail "corrupt checkpoint: the log does not say why: $(cat "$T/bad/status/0001.log")"
  same_runs "$T/bad"
  ;;
slurmscript)
  # 2500 runs with Slurm's default MaxArraySize (what --slurm assumes
  # where Slurm's scontrol is not installed: PATH holds no program here):
  # arrays of runs 0-1000, 1001-2001, 2002-2499, the collect job after all
  printf 'scene: small.yaml\nseeds: 2500\n' > "$T/big.yaml"
  mkdir "$T/nothing"
  PATH="$T/nothing" "$TAXIS" sweep "$T/big.yaml" --out "$T/big" --slurm > "$T/job.sh" || fail "--slurm exited $?"
  bash -n "$T/job.sh" || fail "the script is not valid bash"
  grep -q '^#SBATCH --array=0-1000$' "$T/job.sh" || fail "the first array is not 0-1000: $(grep array "$T/job.sh")"
  grep -q '^  for from in 1001 2002; do$' "$T/job.sh" || fail "the other arrays do not start at runs 1001 and 2002: $(cat "$T/job.sh")"
  grep -q '^    last=$((from + 1000))$' "$T/job.sh" && grep -q '^    \[ "$last" -lt 2500 \] || last=2499$' "$T/job.sh" \
    || fail "the arrays' last runs are not bounded by 1000 more and by run 2499: $(cat "$T/job.sh")"
  grep -q 'sbatch --parsable --array=0-$((last - from)) "$0" "$from"' "$T/job.sh" || fail "a further array is not this script from its first run"
  grep -q 'deps=$deps:${job%%;\*}' "$T/job.sh" && grep -q -- '--dependency=afterany:"$deps"' "$T/job.sh" \
    || fail "the collect job does not wait for every array: $(cat "$T/job.sh")"
  grep -q -- "--task \"\$((first + SLURM_ARRAY_TASK_ID))\"\$" "$T/job.sh" || fail "a task does not run its array's first run plus its index"
  [ "$(grep -c -- '--collect$' "$T/job.sh")" = 1 ] || fail "not one collect command"
  # --metric goes on to the collect job, which draws sweep.png
  PATH="$T/nothing" "$TAXIS" sweep "$T/big.yaml" --out "$T/big2" --slurm --metric max_density > "$T/job2.sh" \
    || fail "--slurm --metric exited $?"
  grep -q -- "--metric 'max_density' --collect\$" "$T/job2.sh" || fail "the collect job lost --metric: $(grep -- --collect "$T/job2.sh")"
  ;;
*)
  fail "unknown case $CASE"
  ;;
esac

test_end "sweep $CASE"
