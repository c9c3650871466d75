#!/usr/bin/env bash
# embed_test.sh CASE SRC BUILD [EMBED] [CFLAGS]: examples/embed.c built three ways
# and run on a small scene (tests/golden/links.yaml): it must exit 0, report structures (> 0
# after 60 steps with detection) and the densest agent, read through taxis/sim.h's accessors.
#   tree       EMBED, built in the build tree against taxis::taxis
#   pkgconfig  cc embed.c $(pkg-config --cflags --libs taxis) against the
#              prefix that install_layout installed
#   cmake      examples/CMakeLists.txt: find_package(taxis), taxis::taxis
# CFLAGS: what a program linking this build's library needs besides
# (-fsanitize=... when taxis is built with TAXIS_SANITIZE).
set -u
case_=${1:?case}; src=$(cd "${2:?src}" && pwd); build=$(cd "${3:?build}" && pwd); exe=${4:-}
xflags=${5:-}
p=$build/install-test/prefix
work=$build/embed-test/$case_
rm -rf "$work"; mkdir -p "$work"
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
run_embed() { # EXE: runs it, checks its line
  "$1" "$src/tests/golden/links.yaml" > "$work/out.txt" 2> "$work/err.txt"; local rc=$?
  cat "$work/out.txt" "$work/err.txt"
  check "[ $rc -eq 0 ]" "$case_: embed exits 0"
  check "grep -Eq '^60 steps, [1-9][0-9]* structures' '$work/out.txt'" "$case_: it reports structures after 60 steps"
  check "grep -Eq '^densest agent [0-9]+, u = [0-9.e+-]+, now at [(]-?0[.][0-9]{4}, -?0[.][0-9]{4}[)]$' '$work/out.txt'" \
    "$case_: it reads the densest agent through the accessors"
}
case $case_ in
tree)
  run_embed "$exe"
  check "readelf -d '$exe' | grep -q 'NEEDED.*libtaxis.so.1'" "tree: embed links libtaxis.so.1"
  ;;
pkgconfig)
  export PKG_CONFIG_PATH=$p/lib/pkgconfig
  flags="$(pkg-config --cflags taxis) $(pkg-config --libs taxis)"
  # (no -Wl,-rpath of its own: taxis.pc's Libs carry it)
  line="cc $xflags $src/examples/embed.c $flags -o $work/embed"
  echo "link line: $line"
  $line || { echo "FAIL: pkgconfig: the example does not build"; exit 1; }
  check "readelf -d '$work/embed' | grep -q 'NEEDED.*libtaxis.so.1'" "pkgconfig: embed links the installed libtaxis.so.1"
  check "[ \"\$(realpath \"\$(ldd '$work/embed' | awk '/libtaxis.so.1 =>/ {print \$3}')\")\" = \"\$(realpath '$p/lib/libtaxis.so.1')\" ]" \
    "pkgconfig: it loads the installed library, found by the RUNPATH taxis.pc gave it"
  run_embed "$work/embed"
  # the static archive, with the libraries it needs (Requires.private and
  # Libs.private of taxis.pc) linked as shared ones
  deps=$(pkg-config --print-requires-private taxis | tr '\n' ' ')
  sline="cc $xflags $src/examples/embed.c $(pkg-config --cflags taxis) $p/lib/libtaxis.a $(pkg-config --libs $deps) -fopenmp -lm -o $work/embed-static"
  echo "static link line: $sline"
  $sline || { echo "FAIL: pkgconfig: the example does not link statically"; exit 1; }
  check "! readelf -d '$work/embed-static' | grep -q libtaxis" "pkgconfig: the static build needs no libtaxis.so"
  run_embed "$work/embed-static"
  ;;
cmake)
  cmake -S "$src/examples" -B "$work/build" -DCMAKE_PREFIX_PATH="$p" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_C_FLAGS="$xflags" -DCMAKE_EXE_LINKER_FLAGS="$xflags" \
    > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; echo "FAIL: cmake: find_package(taxis)"; exit 1; }
  cmake --build "$work/build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; echo "FAIL: cmake: build"; exit 1; }
  check "ldd '$work/build/embed' | grep -q '$p/lib/libtaxis.so.1'" "cmake: embed loads the installed library"
  run_embed "$work/build/embed"
  ;;
*) echo "unknown case"; exit 2 ;;
esac
exit $fail
