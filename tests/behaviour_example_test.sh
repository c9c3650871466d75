#!/usr/bin/env bash
# behaviour_example_test.sh SRC EXE: examples/behaviour.c, built in the build tree
# against taxis::taxis, runs tests/golden/links.yaml (60 steps, detection on) with
# its rule (free agents flee the oldest structure) at strength 0 and 2. Both exit 0
# and print their summary; the free agents stand farther from the oldest
# structure with the rule than without it.
set -u
src=$(cd "${1:?src}" && pwd); exe=${2:?exe}
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
line_re='^60 steps, strength [0-9.]+, [1-9][0-9]* structures; oldest [0-9]+ [(]born at step [0-9]+, [0-9]+ members[)]$'
mean() { sed -n 's/^[0-9]* free agents, mean distance from it \([0-9.]*\)$/\1/p' <<< "$1"; }
off=$("$exe" "$src/tests/golden/links.yaml" 0); rc0=$?
on=$("$exe" "$src/tests/golden/links.yaml" 2); rc1=$?
printf '%s\n%s\n' "$off" "$on"
check "[ $rc0 -eq 0 ] && [ $rc1 -eq 0 ]" "behaviour exits 0"
check "grep -Eq '$line_re' <<< \"\$off\" && grep -Eq '$line_re' <<< \"\$on\"" "it prints the structures and the oldest"
a=$(mean "$off"); b=$(mean "$on")
check "[ -n '$a' ] && [ -n '$b' ] && awk 'BEGIN { exit !($b > $a) }'" "free agents stand farther from the oldest structure with the rule ($b > $a)"
"$exe" > /dev/null 2>&1; check "[ $? -eq 2 ]" "no scene: usage, exit 2"
exit $fail
