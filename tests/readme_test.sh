#!/usr/bin/env bash
# readme_test.sh SRC_DIR BUILD_DIR [MARKDOWN]: every `./build/taxis` command
# that a code block of the README (or MARKDOWN, relative to SRC_DIR) shows
# runs as written, in order, in a scratch copy of the repository's scenes
# with BUILD_DIR as its ./build. In a chain (`... && ./build/taxis run ...`)
# the part from ./build/taxis on is the command. A command must exit 0,
# unless its line ends in a comment `# exits N: TEXT`: then it must exit N
# and say TEXT on stderr (a line meant to show an error).
set -u
src=$(cd "${1:?usage: readme_test.sh SRC_DIR BUILD_DIR [MARKDOWN]}" && pwd)
build=$(cd "${2:?usage: readme_test.sh SRC_DIR BUILD_DIR [MARKDOWN]}" && pwd)
md=${3:-README.md}
[ -f "$src/$md" ] || { echo "FAIL: no $src/$md"; exit 1; }

t=$(mktemp -d "${TMPDIR:-/tmp}/taxis-readme.XXXXXX")
trap 'rm -rf "$t"' EXIT
cp -r "$src/scenes" "$t/scenes"
ln -s "$build" "$t/build"

# The code lines: those of ``` blocks and of blocks indented by four spaces
# (after a blank line or another such line); prose and inline code never
# start a line with ./build/taxis, so a line that holds it is a command.
mapfile -t cmds < <(awk '
  /^```/ { fence = !fence; next }
  { code = fence || ($0 ~ /^    / && (prev == "" || prevcode)) }
  code && /\.\/build\/taxis / { s = $0; sub(/^.*\.\/build\/taxis /, "./build/taxis ", s); print s }
  { prevcode = code; prev = $0 }' "$src/$md")
[ ${#cmds[@]} -gt 0 ] || { echo "FAIL: $md shows no ./build/taxis command"; exit 1; }

fail=0
n=0
for c in "${cmds[@]}"; do
  n=$((n + 1))
  want=0
  text=""
  if [[ $c =~ \#\ exits\ ([0-9]+):\ (.*)$ ]]; then
    want=${BASH_REMATCH[1]}
    text=${BASH_REMATCH[2]}
  fi
  (cd "$t" && bash -c "$c" > "$t/out.txt" 2> "$t/err.txt" < /dev/null)
  rc=$?
  if [ "$rc" -ne "$want" ]; then
    echo "FAIL: $md: \`$c\` exited $rc, not $want:"; tail -5 "$t/err.txt"; fail=1
  elif [ -n "$text" ] && ! grep -qF -- "$text" "$t/err.txt"; then
    echo "FAIL: $md: \`$c\` did not say \"$text\":"; cat "$t/err.txt"; fail=1
  else
    echo "ok: $c"
  fi
done
[ $fail -eq 0 ] && echo "readme: the $n ./build/taxis commands of $md run as written"
exit $fail
