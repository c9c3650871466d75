#!/usr/bin/env bash
# tools/fuzz.sh: the long fuzz campaigns and what their corpora cover
# (docs/ROBUSTNESS.md, "Fuzzing"). Targets: scene csv png sweep checkpoint.
#
#   tools/fuzz.sh campaign TARGET RUNS [BUILD]
#       RUNS executions of TARGET from the checked-in seeds and dictionary,
#       into BUILD/campaign/TARGET/ (BUILD: build-fuzz, configured with
#       CC=clang -DTAXIS_FUZZ=ON and built first if it is not; a campaign
#       already there goes on from its corpus: remove it to start afresh). Prints one
#       line: executions, seconds, findings, edges at the start and at the
#       end, corpus size. Exit 1 on any finding (crash, leak, timeout, OOM).
#
#   tools/fuzz.sh coverage TARGET [CORPUS]
#       Lines and branches of TARGET's reader that CORPUS reaches
#       (default build-fuzz/campaign/TARGET/corpus, plus the seeds), from a
#       build with clang's source coverage in build-fuzz-cov.
#
# A campaign's time-out is 30 s a unit, not CI's 10: a campaign runs long,
# beside other work, and a unit starved of the CPU is not a hang.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
usage() {
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
[ $# -ge 2 ] || usage
MODE=$1
TARGET=$2
case $TARGET in scene | csv | png | sweep | checkpoint) ;; *) echo "fuzz.sh: unknown target $TARGET" >&2 && usage ;; esac

# the reader each harness drives: the files coverage reports
sources() {
  case $1 in
    scene) ls "$ROOT"/src/scene/scene*.c "$ROOT"/src/scene/yaml_util.c ;;
    csv) echo "$ROOT/src/scene/positions.c" ;; # taxis_read_positions and its field splitters
    png) echo "$ROOT/src/media/image.c" ;;
    sweep) echo "$ROOT/src/sweep/sweepfile.c $ROOT/src/scene/yaml_util.c" ;;
    checkpoint) echo "$ROOT/src/io/checkpoint.c" ;;
  esac
}

# configure and build BUILD with clang's libFuzzer (extra cmake arguments after)
build() {
  local b=$1
  shift
  mkdir -p "$b"
  [ -f "$b/CMakeCache.txt" ] \
    || CC=clang cmake -S "$ROOT" -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTAXIS_FUZZ=ON "$@" > "$b/configure.log"
  cmake --build "$b" -j"$(nproc)" --target "fuzz_$TARGET" > "$b/build.log"
}

case $MODE in
  campaign)
    [ $# -ge 3 ] || usage
    RUNS=$3
    case $RUNS in '' | *[!0-9]*) echo "fuzz.sh: RUNS must be a count, got '$RUNS'" >&2 && exit 2 ;; esac
    B=$(realpath -m "${4:-build-fuzz}")
    build "$B"
    D=$B/campaign/$TARGET
    mkdir -p "$D/corpus" "$D/artifacts"
    t0=$(date +%s)
    rc=0
    "$B/fuzz_$TARGET" -runs="$RUNS" -timeout=30 -rss_limit_mb=2560 -print_final_stats=1 \
      -artifact_prefix="$D/artifacts/" -dict="$ROOT/tests/fuzz/$TARGET.dict" \
      "$D/corpus" "$ROOT/tests/fuzz/corpus/$TARGET" > "$D/log.txt" 2>&1 || rc=$?
    secs=$(($(date +%s) - t0))
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$D/log.txt")
    start=$(sed -n 's/.*INITED cov: \([0-9]*\).*/\1/p' "$D/log.txt" | head -1)
    end=$(grep -o ' cov: [0-9]*' "$D/log.txt" | tail -1 | tr -dc 0-9)
    findings=$(find "$D/artifacts" -type f | wc -l)
    echo "fuzz_$TARGET: ${execs:-0} executions in $secs s, $findings findings," \
      "edges ${start:-?} -> ${end:-?}, corpus $(find "$D/corpus" -type f | wc -l) files (log $D/log.txt)"
    [ "$rc" = 0 ] && [ "$findings" = 0 ] || {
      echo "fuzz_$TARGET: exit $rc; artifacts in $D/artifacts" >&2
      exit 1
    }
    ;;
  coverage)
    CORPUS=$(realpath -m "${3:-build-fuzz/campaign/$TARGET/corpus}")
    [ -d "$CORPUS" ] || {
      echo "fuzz.sh: no corpus $CORPUS (run a campaign first, or name one)" >&2
      exit 2
    }
    B=$(realpath -m build-fuzz-cov)
    build "$B" -DTAXIS_FUZZ_COVERAGE=ON
    P=$B/coverage/$TARGET
    rm -rf "$P"
    mkdir -p "$P"
    # -runs=0: every file of the corpora once, no mutation
    LLVM_PROFILE_FILE="$P/%p.profraw" "$B/fuzz_$TARGET" -runs=0 "$CORPUS" "$ROOT/tests/fuzz/corpus/$TARGET" \
      > "$P/log.txt" 2>&1
    llvm-profdata merge -sparse "$P"/*.profraw -o "$P/merged.profdata"
    # shellcheck disable=SC2046
    llvm-cov report "$B/fuzz_$TARGET" -instr-profile="$P/merged.profdata" $(sources "$TARGET")
    # where the reader is only part of its file: its functions alone
    case $TARGET in
      csv) fns='read_positions|positions_header|csv_cell|next_field' ;;
      png) fns='png_read|check_header|decode|set_limits|set_rgb8' ;;
      *) fns= ;;
    esac
    if [ -n "$fns" ]; then
      # shellcheck disable=SC2046
      llvm-cov report -show-functions "$B/fuzz_$TARGET" -instr-profile="$P/merged.profdata" \
        $(sources "$TARGET") | grep -E "^Name|$fns"
    fi
    ;;
  *) usage ;;
esac
