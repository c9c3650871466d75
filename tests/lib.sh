# lib.sh: what the end-to-end test scripts (cli_test.sh, sweep_test.sh,
# resume_test.sh) share. Sourced after `set -u`:
#   test_begin NAME      T, a fresh folder under $TMPDIR (taxis-NAME.XXXXXX),
#                        and fails=0
#   fail MESSAGE...      one failure, said on stderr; the script goes on, so
#                        that one run reports everything that is wrong
#   small_scene FILE STEPS
#                        the tests' small scene: 300 agents of equal mass,
#                        detection learning after step 5, STEPS steps with
#                        the CFL guard clamping; the script appends the
#                        sections of its own (render, video, output, figure)
#   test_end WHAT        all passed: T removed, "WHAT: ok", exit 0; else T
#                        kept for a look, exit 1

test_begin() {
  T=$(mktemp -d "${TMPDIR:-/tmp}/taxis-$1.XXXXXX")
  fails=0
}

fail() {
  echo "FAIL: $*" >&2
  fails=$((fails + 1))
}

small_scene() {
  cat > "$1" << YAML
agents:
  count: 300
  mass: 0.0033333333333333335
  h_min: 0.08
detection:
  enabled: true
  learn_after: 5
time:
  steps: $2
  cfl_action: clamp
YAML
}

test_end() {
  if [ "$fails" = 0 ]; then
    rm -rf "$T"
    echo "$1: ok"
    exit 0
  fi
  echo "$1: $fails failures (kept $T)" >&2
  exit 1
}
