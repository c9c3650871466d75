#!/usr/bin/env bash
# exports_check.sh LIBTAXIS.so SRC: libtaxis.so's dynamic symbols are its
# public API and nothing else -- at most 70, each named taxis_*, each
# declared with TAXIS_API in SRC/include/taxis/, every TAXIS_API function
# defined -- and no public header lays out the scene or a file.
set -u
lib=$1 src=$2
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
exported=$(nm -D --defined-only "$lib" | awk '{print $3}' | sed 's/@.*//' | LC_ALL=C sort -u)
n=$(echo "$exported" | grep -c .)
check "[ $n -ge 40 ] && [ $n -le 70 ]" "libtaxis.so exports $n symbols (at most 70)"
other=$(echo "$exported" | grep -v '^taxis_' | tr '\n' ' ')
check "[ -z '$other' ]" "every export is named taxis_ ($other)"
declared=$(cat "$src"/include/taxis/*.h | tr '\n' ' ' | grep -oE 'TAXIS_API [^;(]*[(]' \
  | grep -oE 'taxis_[a-z0-9_]+ *[(]$' | tr -d ' (' | LC_ALL=C sort -u)
lack=$(LC_ALL=C comm -13 <(echo "$exported") <(echo "$declared") | tr '\n' ' ')
extra=$(LC_ALL=C comm -23 <(echo "$exported") <(echo "$declared") | tr '\n' ' ')
if ! nm -D --defined-only "$lib" | grep -q ' taxis_renderer_free$'; then
  # a core-only library: no renderer, render.h is not installed
  lack=$(echo $lack | tr ' ' '\n' | grep -v '^taxis_render' | tr '\n' ' ')
fi
check "[ -z '$(echo $lack)' ]" "every TAXIS_API function is exported ($lack)"
check "[ -z '$extra' ]" "nothing is exported without TAXIS_API ($extra)"
check "! grep -Eq 'struct taxis_(scene|file|sim|renderer|detect|snapshot)[[:space:]]*[{]' '$src'/include/taxis/*.h" \
  "no public header lays out the scene, a file, a simulation, a renderer, a detector or a snapshot"
exit $fail
