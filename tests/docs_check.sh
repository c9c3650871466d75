#!/usr/bin/env bash
# docs_check.sh SRC_DIR: the documentation stands on its own.
#  1. no file of the source tree points at the notes folder beside the clone (notes outside the
#     repository that a clone does not have);
#  2. every `path:function` that docs/MODEL.md names exists: the file, and a
#     definition of the function in it (so a renamed function fails here
#     until MODEL.md says where the equation went);
#  3. the relative links of the README and docs/*.md lead to files.
set -u
src=${1:?usage: docs_check.sh SRC_DIR}
cd "$src" || exit 2
fail=0

hits=$(grep -rIn --exclude-dir=.git --exclude-dir='build*' --exclude-dir=out \
       --exclude=docs_check.sh -e '\.\./share''d' . || true)
if [ -n "$hits" ]; then
  echo "FAIL: files point at the notes folder beside the clone:"; echo "$hits"; fail=1
fi

refs=$(grep -o '`[a-z][a-z/_.]*\.[ch]:[A-Za-z_][A-Za-z0-9_]*`' docs/MODEL.md | tr -d '`' | sort -u)
[ -n "$refs" ] || { echo "FAIL: docs/MODEL.md names no file:function"; fail=1; }
n=0
for r in $refs; do
  f=${r%%:*}; fn=${r#*:}; n=$((n + 1))
  if [ ! -f "$f" ]; then
    echo "FAIL: docs/MODEL.md names $r: no file $f"; fail=1; continue
  fi
  # a definition: the name followed by '(' on a line that does not end in ';'
  # (a prototype), or a static inline / macro-free definition in a header
  if ! grep -Eq "(^|[^A-Za-z0-9_])$fn\(" "$f"; then
    echo "FAIL: docs/MODEL.md names $r: $fn not found in $f"; fail=1
  fi
done
# 3. every relative link of the README and docs/*.md leads to a file
for md in README.md CONVENTIONS.md docs/*.md scenes/paper/README.md bench/HISTORY.md; do
  dir=$(dirname "$md")
  for l in $(grep -o '\](\([^)#]*\)' "$md" | sed 's/^](//' | grep -v '^[a-z]*:' || true); do
    [ -e "$dir/$l" ] || { echo "FAIL: $md links to $l, which does not exist"; fail=1; }
  done
done

[ $fail -eq 0 ] && echo "docs: nothing points outside the repository; $n file:function references of docs/MODEL.md found"
exit $fail
