#!/usr/bin/env bash
# cli_test.sh TAXIS CASE: end-to-end checks of the taxis command (README):
# exit statuses, error messages with file:line: key, output files, determinism
# across thread counts, interruption, numerical-safety stops.
set -u
TAXIS=$1
CASE=$2
HERE=$(cd "$(dirname "$0")" && pwd)
. "$HERE/lib.sh"
test_begin cli
# Under ASan the address space cannot be capped (its shadow needs it): one
# allocation over 2 GB fails instead (NULL, taxis's out-of-memory path), so
# a bound that asks for too much cannot take the machine's memory.
if [ -n "${TAXIS_SANITIZED:-}" ]; then
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}max_allocation_size_mb=2048:allocator_may_return_null=1"
fi

# A small scene: 300 agents, 20 steps, detection, tiny frames.
small_scene "$T/small.yaml" 20
cat >> "$T/small.yaml" <<'YAML'
render:
  width: 96
  height: 96
  every: 5
output:
  dump_every: 10
figure:
  plots: false
YAML

# expect_error STATUS PATTERN -- ARGS: run taxis, check exit status and stderr
expect_error() {
  local want=$1 pat=$2
  shift 3
  "$TAXIS" "$@" > "$T/out.txt" 2> "$T/err.txt"
  local rc=$?
  if [ "$rc" != "$want" ]; then fail "taxis $* exited $rc, expected $want: $(cat "$T/err.txt")"; return; fi
  grep -Eq -- "$pat" "$T/err.txt" || fail "taxis $*: stderr does not match '$pat': $(cat "$T/err.txt")"
}

# bad_scene LINE KEY YAML-TEXT: a scene whose value at LINE is wrong for KEY
bad_scene() {
  local line=$1 key=$2 text=$3 f="$T/bad$RANDOM.yaml"
  printf '%s\n' "$text" > "$f"
  expect_error 2 "^taxis: $f:$line: $key: " -- run "$f" --out "$T/never"
  [ -e "$T/never" ] && fail "a bad scene ($key) wrote output"
}

case "$CASE" in
errors)
  bad_scene 2 agents.count $'agents:\n  count: 0'
  bad_scene 3 agents.mass $'agents:\n  count: 10\n  mass: -1'
  bad_scene 2 agents.count $'agents:\n  count: many'
  bad_scene 2 agents.colour $'agents:\n  colour: red'
  bad_scene 3 signal.diffusivity $'signal:\n  scheme: netlogo\n  diffusivity: 1.5'
  bad_scene 2 time.dt $'time:\n  dt: 0'
  bad_scene 3 signal.evaporation $'signal:\n  diffusivity: 0.2\n  evaporation: -0.1'
  bad_scene 4 agents.disks $'agents:\n  init: disks\n  disks:\n    - [0.45, 0.0, 0.1]'
  bad_scene 3 agents.init_file $'agents:\n  init: file\n  init_file: /nonexistent/positions.csv'
  bad_scene 2 domain.boundary $'domain:\n  boundary: sphere'
  # --set is validated the same way, and names itself as the location
  expect_error 2 "^taxis: --set: agents.count: " -- run "$T/small.yaml" --set agents.count=-3 --out "$T/never"
  expect_error 2 "^taxis: --set: .*unknown" -- run "$T/small.yaml" --set agents.nosuch=1 --out "$T/never"
  expect_error 2 "no scene file" -- run
  expect_error 2 "unknown command" -- frobnicate
  expect_error 2 "cannot open" -- info "$T/missing.yaml"
  # an init file whose values are bad names the file and line
  printf 'x,y\n0.1,0.2\n0.3,abc\n' > "$T/pos.csv"
  expect_error 2 "pos.csv:3: y: not a finite number" -- run "$T/small.yaml" --set agents.init=file --set "agents.init_file=$T/pos.csv" --out "$T/never2"
  ;;
run)
  "$TAXIS" run "$T/small.yaml" --out "$T/run" --quiet || fail "small run failed"
  for f in scene.resolved.yaml series.csv structures.csv events.csv movie.mp4 frames/000000.png \
           frames/000020.png particles/000010.csv particles/000020.csv links/000020.csv; do
    [ -s "$T/run/$f" ] || fail "missing or empty: $f"
  done
  [ "$(ls "$T/run/frames" | wc -l)" = 5 ] || fail "expected 5 frames, got $(ls "$T/run/frames")"
  [ "$(wc -l < "$T/run/series.csv")" = 21 ] || fail "series.csv should have a header and 20 rows"
  head -1 "$T/run/series.csv" | grep -q '^step,time,structures,active,mass,max_density,signal_total' || fail "series header"
  head -1 "$T/run/particles/000020.csv" | grep -qx 'id,x,y,u,h,vx,vy,ax,ay,state,structure' || fail "particle header"
  [ -z "$(find "$T/run" -name '*.part' -o -name '*.tmp')" ] || fail "temporary files left behind"
  # x = x_before + dt (vx + ax): the dump of step 20 against the one of 10 is
  # not enough, so rerun 11 steps and compare step 10 -> 11 for agent 0
  "$TAXIS" run "$T/small.yaml" --out "$T/run11" --quiet --set time.steps=11 --set output.dump_every=1 \
      --set render.enabled=false || fail "11-step run failed"
  awk -F, 'NR==FNR { if (FNR == 2) { x0 = $2 } next } FNR == 2 { d = x0 + 0.001 * ($6 + $8) - $2; if (d < 0) d = -d; exit (d > 1e-12) }' \
      "$T/run11/particles/000010.csv" "$T/run11/particles/000011.csv" || fail "x != x_before + dt (vx + ax)"
  # the resolved scene reproduces the run bit for bit
  "$TAXIS" run "$T/run/scene.resolved.yaml" --out "$T/rerun" --quiet || fail "rerun of scene.resolved failed"
  cmp -s "$T/run/particles/000020.csv" "$T/rerun/particles/000020.csv" || fail "rerun differs"
  cmp -s "$T/run/frames/000020.png" "$T/rerun/frames/000020.png" || fail "rerun frame differs"
  # a movie without frames: the movie is the run's first file, in a folder not yet made
  "$TAXIS" run "$T/small.yaml" --out "$T/new/nopng" --quiet --set render.png=false || fail "render.png=false run failed"
  [ -e "$T/new/nopng/frames" ] && fail "render.png=false wrote frames"
  cmp -s "$T/run/movie.mp4" "$T/new/nopng/movie.mp4" || fail "the movie without frames differs from the one with them"
  # info prints derived numbers
  "$TAXIS" info "$T/small.yaml" > "$T/info.txt" || fail "info failed"
  grep -q "patch size" "$T/info.txt" && grep -q "threshold theta" "$T/info.txt" || fail "info lacks derived numbers"
  ;;
threads)
  "$TAXIS" run "$T/small.yaml" --out "$T/t1" --threads 1 --quiet --set render.enabled=false || fail "1 thread"
  "$TAXIS" run "$T/small.yaml" --out "$T/t2" --threads 2 --quiet --set render.enabled=false || fail "2 threads"
  # a larger case so the threaded paths really run (they switch on at 2048 agents)
  for t in 1 2; do
    "$TAXIS" run "$T/small.yaml" --out "$T/big$t" --threads $t --quiet --set render.enabled=false \
        --set agents.count=5000 --set agents.mass=0.0002 --set agents.h_min=0 --set time.steps=8 \
        --set output.dump_every=8 || fail "5000 agents, $t threads"
  done
  for f in particles/000010.csv particles/000020.csv links/000020.csv series.csv structures.csv; do
    cmp -s "$T/t1/$f" "$T/t2/$f" || fail "$f differs between 1 and 2 threads"
  done
  # the step's thread count switched every step (src/model/team.h): the bits
  # of one thread throughout
  TAXIS_ADAPT=alternate "$TAXIS" run "$T/small.yaml" --out "$T/bigalt" --threads 2 --quiet \
      --set render.enabled=false --set agents.count=5000 --set agents.mass=0.0002 --set agents.h_min=0 \
      --set time.steps=8 --set output.dump_every=8 || fail "5000 agents, switching threads"
  for f in particles/000008.csv links/000008.csv series.csv; do
    cmp -s "$T/big1/$f" "$T/big2/$f" || fail "5000 agents: $f differs between 1 and 2 threads"
    cmp -s "$T/big1/$f" "$T/bigalt/$f" || fail "5000 agents: $f differs when the thread count switches"
  done
  # the zone maximum and similar pairs (docs/MODEL.md 6) the same for any thread count
  for t in 1 2; do
    "$TAXIS" run "$T/small.yaml" --out "$T/zone$t" --threads $t --quiet --set render.enabled=false \
        --set agents.count=5000 --set agents.mass=0.0002 --set agents.h_min=0.06 --set time.steps=8 \
        --set output.dump_every=8 --set detection.similarity=zone --set detection.pairs=similar ||
      fail "zone reading, $t threads"
  done
  for f in particles/000008.csv links/000008.csv series.csv; do
    cmp -s "$T/zone1/$f" "$T/zone2/$f" || fail "zone reading: $f differs between 1 and 2 threads"
  done
  # the plain loops give the bits of the AVX2 and AVX-512 ones (those the
  # CPU has: big2 ran the fastest); tests/isa_check.sh compares frames too
  for v in plain avx2; do
    env "TAXIS_ISA=$v" "$TAXIS" run "$T/small.yaml" --out "$T/$v" --threads 2 --quiet \
        --set render.enabled=false --set agents.count=5000 --set agents.mass=0.0002 \
        --set agents.h_min=0 --set time.steps=8 --set output.dump_every=8 || fail "TAXIS_ISA=$v"
    for f in particles/000008.csv links/000008.csv series.csv; do
      cmp -s "$T/big2/$f" "$T/$v/$f" || fail "5000 agents: $f differs with TAXIS_ISA=$v"
    done
  done
  ;;
modules)
  # the GL, video and MPI stacks are modules opened on first use
  # (src/run/modules.h): the command itself links none of them, `info`,
  # `--help` and a run without frames open no module, a run with frames
  # opens taxis-media.so and draws
  heavy='libOSMesa|libavcodec|libavformat|libmpi|libfreetype|libLLVM'
  ! ldd "$TAXIS" | grep -Eq "$heavy" || fail "taxis links $(ldd "$TAXIS" | grep -Eo "$heavy" | tr '\n' ' ')"
  opened() { LD_DEBUG=files "$@" 2>&1 > /dev/null | grep -Eo 'file=[^ ]*(taxis-media|taxis-mpi|OSMesa|avcodec)[^ ]*' | sort -u; }
  o=$(opened "$TAXIS" info "$T/small.yaml"); [ -z "$o" ] || fail "taxis info opened $o"
  o=$(opened "$TAXIS" --help); [ -z "$o" ] || fail "taxis --help opened $o"
  o=$(opened "$TAXIS" run "$T/small.yaml" --out "$T/nofr" --quiet --set render.enabled=false)
  [ -z "$o" ] || fail "a run without frames opened $o"
  [ -s "$T/nofr/series.csv" ] || fail "the run without frames wrote no series"
  o=$(opened "$TAXIS" run "$T/small.yaml" --out "$T/fr" --quiet --set time.steps=5 --set figure.steps=0)
  echo "$o" | grep -q 'taxis-media.so' || fail "a run with frames did not open taxis-media.so: $o"
  [ -s "$T/fr/frames/000005.png" ] && [ -s "$T/fr/movie.mp4" ] || fail "the run with frames drew nothing"
  "$TAXIS" --version | grep -Eq '^  GL +OSMesa' || fail "--version lacks the GL line (from taxis-media.so)"
  ;;
interrupt)
  # SIGINT mid-run: exit 130, frames so far, data files and a playable movie
  # (a background job of this script starts with SIGINT ignored until taxis
  # installs its handler, so the signal is sent once the run has drawn frames,
  # not after a guessed delay that a loaded machine can outlast)
  "$TAXIS" run "$T/small.yaml" --out "$T/int" --quiet --set time.steps=100000 --set render.every=1 &
  pid=$!
  for i in $(seq 1 600); do [ -e "$T/int/frames/000002.png" ] && break; sleep 0.1; done
  kill -INT $pid
  wait $pid
  rc=$?
  [ "$rc" = 130 ] || fail "SIGINT: exit $rc, expected 130"
  [ -s "$T/int/series.csv" ] || fail "SIGINT: series.csv not finalised"
  nframes=$(ls "$T/int/frames" | grep -c '\.png$')
  [ "$nframes" -ge 2 ] || fail "SIGINT: only $nframes frames"
  if command -v ffprobe > /dev/null; then
    n=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$T/int/movie.mp4")
    [ "${n:-0}" -ge 1 ] && [ "$n" -ge $((nframes - 1)) ] || fail "SIGINT: movie decodes $n frames of $nframes"
  fi
  [ -z "$(find "$T/int" -name '*.part' -o -name '*.tmp')" ] || fail "SIGINT: temporary files left behind"
  # a step that takes seconds (every agent in every zone): SIGTERM is
  # honoured within a second all the same, with the data files closed
  "$TAXIS" run "$T/small.yaml" --out "$T/long" --quiet --set agents.count=2500 --set agents.mass=0.0004 \
      --set agents.h_min=1.41 --set time.steps=50 --set render.enabled=false &
  pid=$!
  for i in $(seq 1 600); do [ -e "$T/long/series.csv.part" ] && break; sleep 0.1; done
  sleep 1
  kill -TERM $pid
  t0=$(date +%s%N)
  wait $pid
  rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
  [ "$rc" = 130 ] || fail "SIGTERM in a long step: exit $rc, expected 130"
  limit=1500; [ -n "${TAXIS_SANITIZED:-}" ] && limit=4000   # ASan's exit is slower
  [ $ms -le $limit ] || fail "SIGTERM in a long step: exited after $ms ms"
  [ -s "$T/long/series.csv" ] || fail "SIGTERM in a long step: series.csv not finalised"
  [ -z "$(find "$T/long" -name '*.part' -o -name '*.tmp')" ] || fail "SIGTERM in a long step: temporary files left"
  ;;
interrupt_big)
  # A big scene whose every step takes seconds (2e5 agents, detection with
  # learning, 40 neighbours, frames of millions of links): SIGINT in the
  # middle of a step is honoured within a second -- the step's loops poll
  # the flag -- with exit 130, the frames so far, a movie that plays and no
  # temporary file. (Under ASan a smaller scene: its steps are as long.)
  command -v ffprobe > /dev/null || { fail "ffprobe not found (tools/deps.sh --test installs ffmpeg)"; exit 1; }
  n=200000; limit=1000
  [ -n "${TAXIS_SANITIZED:-}" ] && n=40000 && limit=2000
  "$TAXIS" run "$T/small.yaml" --out "$T/big" --quiet --set agents.count=$n \
      --set "agents.mass=$(awk -v n=$n 'BEGIN { print 1 / n }')" --set agents.neighbours=40 \
      --set agents.h_min=0 --set detection.learn_after=0 --set time.steps=1000 \
      --set render.width=128 --set render.height=128 --set render.every=1 --set output.dump_every=0 &
  pid=$!
  # progress visible: step 0's frame is written, step 1 under way
  for i in $(seq 1 1200); do [ -e "$T/big/frames/000000.png" ] && break; sleep 0.1; done
  [ -e "$T/big/frames/000000.png" ] || fail "no frame of step 0 after two minutes"
  sleep 1
  kill -INT $pid
  t0=$(date +%s%N)
  wait $pid
  rc=$?
  ms=$((($(date +%s%N) - t0) / 1000000))
  [ -n "${TAXIS_TEST_VERBOSE:-}" ] && echo "SIGINT mid-step: exit $rc after $ms ms, $(($(wc -l < "$T/big/series.csv") - 1)) steps done"
  [ "$rc" = 130 ] || fail "SIGINT in a long step: exit $rc, expected 130"
  [ $ms -le $limit ] || fail "SIGINT in a long step: exited after $ms ms (limit $limit)"
  head -1 "$T/big/series.csv" | grep -q '^step,' || fail "SIGINT in a long step: series.csv not finalised"
  nframes=$(ls "$T/big/frames" | grep -c '\.png$')
  got=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$T/big/movie.mp4")
  [ "${got:-0}" -ge 1 ] && [ "$got" = "$nframes" ] || fail "SIGINT in a long step: the movie decodes ${got:-no} frames of $nframes"
  left=$(find "$T/big" -name '*.part' -o -name '*.tmp')
  [ -z "$left" ] || fail "SIGINT in a long step: left $left"
  ;;
memory)
  # taxis diff with too little memory for two large (but valid, under the
  # cap) PNGs: exit 1 and a message naming memory, no verdict; never exit
  # 2 (the files are fine), a crash, or a FAIL. Once with room for neither
  # image, once with room for both but not for the comparison's planes,
  # each for two files and for two folders. The address space is capped
  # (ulimit -v) a little above what taxis needs to start; under ASan,
  # which needs the address space for its shadow, one allocation is
  # capped instead.
  command -v python3 > /dev/null || { fail "python3 not found"; exit 1; }
  cat > "$T/png.py" <<'PY'
import struct, sys, zlib
def png(path, w, h, shade):
    def chunk(t, d):
        return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
    z = zlib.compressobj(1)
    row = b'\0' + bytes([shade]) * (3 * w)
    data = b''.join(z.compress(row) for _ in range(h)) + z.flush()
    with open(path, 'wb') as f:
        f.write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0))
                + chunk(b'IDAT', data) + chunk(b'IEND', b''))
w, h = int(sys.argv[1]), int(sys.argv[2])
for k, path in enumerate(sys.argv[3:]):
    png(path, w, h, 40 + k)   # one level apart: a pass, once compared
PY
  mkdir -p "$T/fa" "$T/fb"
  # 8192 x 8192: 192 MiB of RGB each, 512 MiB for each luma plane
  python3 "$T/png.py" 8192 8192 "$T/fa/000000.png" "$T/fb/000000.png" || fail "png.py failed"
  python3 "$T/png.py" 16 16 "$T/s.png" "$T/t.png"
  if [ -z "${TAXIS_SANITIZED:-}" ]; then
    base=0
    for mb in $(seq 150 50 2000); do
      ( ulimit -v $((mb * 1024)); exec "$TAXIS" diff "$T/s.png" "$T/t.png" ) > /dev/null 2>&1 && { base=$mb; break; }
    done
    [ $base -gt 0 ] || fail "taxis diff of two 16x16 PNGs did not pass under 2 GB of address space"
  fi
  for room in neither both; do
    for what in files folders; do
      if [ $what = files ]; then args=("$T/fa/000000.png" "$T/fb/000000.png"); else args=("$T/fa" "$T/fb"); fi
      if [ -n "${TAXIS_SANITIZED:-}" ]; then
        cap=100; [ $room = both ] && cap=300
        ASAN_OPTIONS="$ASAN_OPTIONS:max_allocation_size_mb=$cap" "$TAXIS" diff "${args[@]}" > "$T/m.out" 2> "$T/m.err"
      else
        add=100; [ $room = both ] && add=600
        ( ulimit -v $(((base + add) * 1024)); exec "$TAXIS" diff "${args[@]}" ) > "$T/m.out" 2> "$T/m.err"
      fi
      rc=$?
      [ $rc = 1 ] || fail "diff of $what, memory for $room: exit $rc, expected 1: $(cat "$T/m.err")"
      grep -q "out of memory" "$T/m.err" || fail "diff of $what, memory for $room: the message names no memory: $(cat "$T/m.err")"
      grep -q "^result" "$T/m.out" && fail "diff of $what, memory for $room: a verdict without the comparison: $(cat "$T/m.out")"
    done
  done
  ;;
safety)
  # the CFL guard stops an unstable run naming the step and the agent
  expect_error 1 "step [0-9]+: Courant number .* at agent [0-9]+ exceeds time.cfl_limit" -- \
      run "$T/small.yaml" --out "$T/cfl" --set agents.h_min=0 --set agents.sensitivity=50 --set time.dt=0.05 \
      --set time.cfl_action=stop --set render.enabled=false
  [ -s "$T/cfl/series.csv" ] || fail "a failed run must still finalise series.csv"
  # warn goes on and says so once
  "$TAXIS" run "$T/small.yaml" --out "$T/warn" --set agents.h_min=0 --set agents.sensitivity=50 --set time.dt=0.05 \
      --set time.cfl_action=warn --set render.enabled=false --set time.steps=3 2> "$T/warn.txt"
  grep -q "warning: step" "$T/warn.txt" || fail "cfl_action=warn printed no warning"
  # a zone of h_min holding most agents (a step of 3e8 pairs) is said
  # before the first step; the run is stopped there
  timeout -s INT 2 "$TAXIS" run "$T/small.yaml" --out "$T/wide" --set agents.count=20000 --set agents.mass=5e-5 \
      --set agents.h_min=0.5 --set detection.enabled=false --set render.enabled=false --set time.steps=1 \
      2> "$T/wide.txt"
  grep -q "warning: agents.h_min = 0.5 puts about 15708 agents in each zone (agents.neighbours = 20)" "$T/wide.txt" ||
    fail "a zone of most agents was not said: $(cat "$T/wide.txt")"
  grep -q "warning: agents.h_min" "$T/warn.txt" && fail "a zone of 300 agents was said to be wide"
  # all agents on one point: the zone radius is 0, the run stops with the step
  printf 'x,y\n' > "$T/one.csv"
  for i in $(seq 1 30); do echo "0.1,0.1" >> "$T/one.csv"; done
  expect_error 1 "step 1: agent [0-9]+: zone radius h = 0" -- \
      run "$T/small.yaml" --out "$T/one" --set agents.init=file --set "agents.init_file=$T/one.csv" \
      --set agents.h_min=0 --set render.enabled=false
  ;;
bounds)
  # Every numeric key at its lower and at its upper bound (read from the
  # message that refuses 1e300): the run ends by itself with 0, 1 or 2, or
  # is stopped by SIGTERM after 5 s and exits 130 within 3 s more; never a
  # crash, a hang, or temporary files left. Memory is capped (not under
  # ASan, whose shadow needs the address space) so a bound that asks for
  # too much must fail with an out-of-memory error, not take the machine.
  keys=$("$TAXIS" info "$T/small.yaml" | awk '/^[a-z]+:$/ { sub(":", "", $1); sec = $1 }
        /^  [a-z_]+: -?[0-9][0-9.]*(e[-+]?[0-9]+)?$/ { k = $1; sub(":", "", k); print sec "." k }' | grep -v '^time.seed$')
  [ "$(echo "$keys" | wc -w)" -ge 25 ] || fail "found only $(echo "$keys" | wc -w) numeric keys"
  for key in $keys; do
    "$TAXIS" info "$T/small.yaml" --set "$key=9e18" > /dev/null 2> "$T/b.txt"
    msg=$(cat "$T/b.txt")
    range=$(sed -n 's/.*must be in \([^ ]*\( [^ ]*\)\{0,1\}\), got.*/\1/p' "$T/b.txt" | tr -d '[]()' | sed 's/\.\./, /')
    lo=${range%%, *}
    hi=${range##*, }
    if [ -z "$hi" ]; then fail "$key=9e18: no upper bound in '$msg'"; continue; fi
    for v in "$lo" "$hi"; do
      case "$msg" in *"in ("*) [ "$v" = "$lo" ] && continue ;; esac   # an open lower bound
      # lower bounds of 0 and 1 are ordinary values: only the others are run
      case "$v" in 0|1) [ "$v" = "$lo" ] && continue ;; esac
      d="$T/b_${key}_$v"
      t0=$(date +%s%N)
      draw=false   # frames only where the key can change them (the run is 3x faster without)
      case $key in domain.*|render.*|video.*|figure.*|agents.h_min|signal.patches) draw=true ;; esac
      ( [ -n "${TAXIS_SANITIZED:-}" ] || ulimit -v 6000000
        exec timeout --preserve-status -k 3 5 "$TAXIS" run "$T/small.yaml" --out "$d" --quiet \
          --set time.steps=3 --set render.every=1 --set agents.count=60 --set agents.mass=0.0166 \
          --set output.dump_every=1 --set render.enabled=$draw --set "$key=$v" ) > "$T/b.out" 2> "$T/b.err"
      rc=$?
      [ -n "${TAXIS_TEST_VERBOSE:-}" ] && echo "$key=$v: exit $rc, $((($(date +%s%N) - t0) / 1000000)) ms: $(tail -1 "$T/b.err")"
      case $rc in
        0|1|2|130) ;;
        *) fail "$key=$v: exit $rc: $(tail -3 "$T/b.err")" ;;
      esac
      [ $rc = 1 ] && ! grep -q "taxis: " "$T/b.err" && fail "$key=$v: exit 1 without a message"
      left=$(find "$d" -name '*.part' -o -name '*.tmp' 2>/dev/null)
      [ -z "$left" ] || fail "$key=$v: left $left"
      rm -rf "$d"
    done
  done
  # tiny and thin frames with every layer and the overlays
  for wh in 1x1 3x3 64x8 8x64 1x64 64x1 2x300; do
    "$TAXIS" run "$T/small.yaml" --out "$T/f$wh" --quiet --set time.steps=2 --set render.every=1 \
        --set render.width=${wh%x*} --set render.height=${wh#*x} \
        --set render.layers=signal,density,links,particles,overlays > /dev/null 2> "$T/f.err"
    rc=$?
    [ $rc = 0 ] || [ $rc = 1 ] || fail "frame $wh: exit $rc: $(tail -3 "$T/f.err")"
  done
  # the name is one directory entry: never the working or a parent directory
  expect_error 2 "name: must be a plain file name" -- run "$T/small.yaml" --set name=..
  expect_error 2 "name: must be a plain file name" -- run "$T/small.yaml" --set name=.
  ;;
faults)
  # A full disk (a file size limit: EFBIG, SIGXFSZ ignored) mid-run: exit 1
  # naming the step and the cause; the logs keep their whole rows, nothing
  # is left as .part or .tmp.
  for lim in 60 400; do
    d="$T/full$lim"
    ( trap '' XFSZ; ulimit -f $lim
      exec "$TAXIS" run "$T/small.yaml" --out "$d" --quiet --set time.steps=300 --set render.every=20 \
          --set output.dump_every=100 --set agents.count=2000 --set agents.mass=0.0005 ) 2> "$T/full.err"
    rc=$?
    [ $rc = 1 ] || fail "file size limit ${lim}k: exit $rc, expected 1"
    grep -Eq "step [0-9]+: .*(File too large|No space left on device)" "$T/full.err" \
        || fail "file size limit ${lim}k: message lacks the step or the cause: $(cat "$T/full.err")"
    left=$(find "$d" -name '*.part' -o -name '*.tmp')
    [ -z "$left" ] || fail "file size limit ${lim}k: left $left"
    [ -s "$d/series.csv" ] || fail "file size limit ${lim}k: no series.csv"
    awk -F, '{ if (NF != 11) exit 1 }' "$d/series.csv" || fail "file size limit ${lim}k: a partial row in series.csv"
  done
  # SIGTERM at any moment of start-up: exit 130 with nothing half-written,
  # or (a signal before main, while the loader maps the GL and codec
  # libraries) killed with nothing written at all
  for t in 0.02 0.05 0.1 0.15 0.2 0.3 0.5 0.8 1.2 2; do
    d="$T/early$t"
    "$TAXIS" run "$T/small.yaml" --out "$d" --quiet --set time.steps=100000 > /dev/null 2>&1 &
    pid=$!
    sleep $t
    kill -TERM $pid
    wait $pid
    rc=$?
    case $rc in
      130) ;;
      143) [ -e "$d" ] && fail "SIGTERM after $t s: killed (143) after writing $(ls "$d")" ;;
      *) fail "SIGTERM after $t s: exit $rc, expected 130" ;;
    esac
    left=$(find "$d" -name '*.part' -o -name '*.tmp' 2>/dev/null)
    [ -z "$left" ] || fail "SIGTERM after $t s: left $left"
  done
  # a montage that cannot be written fails the run (was exit 0)
  mkdir -p "$T/fig/figure.png.tmp"
  expect_error 1 "taxis: figure: " -- run "$T/small.yaml" --out "$T/fig" --quiet --set "figure.steps=[0, 10]"
  # taxis diff: tolerances out of range or NaN are refused (3e9 wrapped to a
  # negative threshold), a comparison is a verdict or an error
  "$TAXIS" run "$T/small.yaml" --out "$T/d1" --quiet --set time.steps=5 --set video.enabled=false || fail "run for diff"
  a="$T/d1/frames/000000.png"; b="$T/d1/frames/000005.png"
  for bad in "--pixel-threshold 3e9" "--pixel-threshold -1" "--pixel-threshold 2.5" "--min-psnr nan" \
             "--min-psnr -5" "--min-ssim 2" "--min-ssim nan" "--max-fraction 1.5" "--max-fraction nan"; do
    expect_error 2 "taxis: ${bad%% *}: expected" -- diff "$a" "$b" $bad
  done
  "$TAXIS" diff "$a" "$a" --min-psnr inf --out "$T/same.png" > /dev/null || fail "diff of a frame with itself"
  [ -s "$T/same.png" ] || fail "diff --out wrote nothing"
  # an --out too long for the paths under it is refused, not cut short
  long=$T$(for i in $(seq 1 21); do printf '/%s' "$(printf 'd%.0s' $(seq 1 50))"; done)
  expect_error 2 "--out: longer than" -- run "$T/small.yaml" --out "$long" --quiet
  [ -e "$T/dddddddddddddddddddddddddddddddddddddddddddddddddd" ] && fail "a cut --out was created"
  # out of memory is exit 1 naming memory (not the exit 2 of a bad scene);
  # the address space is capped so the allocation fails (not under ASan)
  if [ -z "${TAXIS_SANITIZED:-}" ]; then
    ( ulimit -v 2000000; exec "$TAXIS" run "$T/small.yaml" --out "$T/oom" --quiet \
        --set agents.count=500000000 --set render.enabled=false ) 2> "$T/oom.err"
    rc=$?
    [ $rc = 1 ] && grep -q "out of memory" "$T/oom.err" || fail "out of memory: exit $rc: $(cat "$T/oom.err")"
  fi
  ;;
*)
  echo "unknown case $CASE" >&2
  exit 2
  ;;
esac

test_end "cli $CASE"
