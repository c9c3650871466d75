#!/usr/bin/env bash
# format_check.sh CLANG_FORMAT SRC: every C source and header of the tree is
# laid out as SRC/.clang-format says (a file it would change fails, with the
# command that fixes it).
set -u
cf=$1
cd "$2" || exit 1
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.c' '*.h')
else
  mapfile -t files < <(find src include tests bench examples -name '*.[ch]' | sort)
fi
[ ${#files[@]} -gt 0 ] || { echo "FAIL: no C files found"; exit 1; }
bad=()
for f in "${files[@]}"; do
  "$cf" --dry-run -Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "FAIL: ${#bad[@]} of ${#files[@]} files are not laid out as .clang-format says:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "fix: $cf -i ${bad[*]}" >&2
  exit 1
fi
echo "ok: ${#files[@]} files formatted"
