#!/usr/bin/env bash
# install_test.sh CASE SRC BUILD [TAXIS]: taxis as a package.
#   layout      cmake --install BUILD into BUILD/install-test/prefix; every
#               file of the layout is there, libtaxis.so has its SONAME and
#               version links, the archive holds the objects, the .pc and
#               the CMake package name the library
#   standalone  a copy of SRC configured, built and installed into a temp
#               prefix; the source copy and its build deleted and the prefix
#               moved; the installed taxis runs the default scene and draws
#               the same frame as the build tree's TAXIS
#   deb         cpack -G DEB in BUILD; dpkg-deb -c lists the layout under
#               /usr, and Depends names the libraries taxis links
set -u
case_=${1:?case}; src=$(cd "${2:?src}" && pwd); build=$(cd "${3:?build}" && pwd); taxis=${4:-}
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
work=$build/install-test
mkdir -p "$work"

expect_layout() { # PREFIX LIBDIR: the installed files
  local p=$1 l=$2
  for f in bin/taxis "$l"/libtaxis.so.0.1.0 "$l"/libtaxis.a "$l"/pkgconfig/taxis.pc \
           "$l"/cmake/taxis/taxisConfig.cmake "$l"/cmake/taxis/taxisConfigVersion.cmake \
           "$l"/cmake/taxis/taxisTargets.cmake include/taxis/sim.h include/taxis/scene.h \
           include/taxis/detect.h share/man/man1/taxis.1 share/bash-completion/completions/taxis \
           share/doc/taxis/LICENSE share/doc/taxis/docs/MODEL.md; do
    check "[ -f '$p/$f' ]" "installed $f"
  done
  check "[ \"\$(readlink '$p/$l/libtaxis.so')\" = libtaxis.so.0 ]" "libtaxis.so -> libtaxis.so.0"
  check "[ \"\$(readlink '$p/$l/libtaxis.so.0')\" = libtaxis.so.0.1.0 ]" "libtaxis.so.0 -> libtaxis.so.0.1.0"
}

case $case_ in
layout)
  p=$work/prefix
  rm -rf "$p"
  cmake --install "$build" --prefix "$p" > "$work/install.log" || { echo "FAIL: cmake --install"; exit 1; }
  expect_layout "$p" lib
  check "readelf -d '$p/lib/libtaxis.so.0.1.0' | grep -q 'SONAME.*\[libtaxis.so.0\]'" "SONAME libtaxis.so.0"
  for sym in taxis_sim_create taxis_sim_step taxis_scene_load taxis_detect_structure_count; do
    check "nm -D --defined-only '$p/lib/libtaxis.so.0.1.0' | grep -qw $sym" "libtaxis.so exports $sym"
    check "nm --defined-only '$p/lib/libtaxis.a' 2>/dev/null | grep -qw $sym" "libtaxis.a defines $sym"
  done
  check "PKG_CONFIG_PATH='$p/lib/pkgconfig' pkg-config --libs taxis | grep -q -- '-L$p/lib/pkgconfig/../../lib -ltaxis'" "pkg-config --libs taxis"
  check "PKG_CONFIG_PATH='$p/lib/pkgconfig' pkg-config --modversion taxis | grep -qx 0.1.0" "pkg-config --modversion taxis"
  check "grep -q 'taxis::taxis' '$p/lib/cmake/taxis/taxisTargets.cmake'" "CMake package defines taxis::taxis"
  check "! grep -rq '$src' '$p/lib/pkgconfig' '$p/lib/cmake'" "no source path in the package files"
  # every installed header compiles on its own, C11, warnings as errors
  for h in "$p"/include/taxis/*.h; do
    check "echo '#include <taxis/$(basename "$h")>' | cc -std=c11 -Wall -Wextra -Wpedantic -Werror -fsyntax-only -I'$p/include' -x c -" \
      "include/taxis/$(basename "$h") stands alone"
  done
  ;;
standalone)
  t=$work/standalone
  rm -rf "$t"; mkdir -p "$t/src"
  # the source without any build or run folder
  (cd "$src" && tar --exclude='./build*' --exclude=./out --exclude=./.git -cf - .) | (cd "$t/src" && tar -xf -)
  cmake -S "$t/src" -B "$t/build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF > "$t/configure.log" 2>&1 \
    || { echo "FAIL: configure (see $t/configure.log)"; exit 1; }
  cmake --build "$t/build" -j2 > "$t/build.log" 2>&1 || { echo "FAIL: build (see $t/build.log)"; exit 1; }
  cmake --install "$t/build" --prefix "$t/prefix" > "$t/install.log" 2>&1 || { echo "FAIL: install"; exit 1; }
  cp "$src/scenes/default.yaml" "$t/scene.yaml"
  rm -rf "$t/src" "$t/build"
  mv "$t/prefix" "$t/moved"
  check "[ ! -e '$t/src' ] && [ ! -e '$t/build' ]" "source copy and build deleted"
  set3="--set time.steps=6 --set figure.steps=0,6 --set video.enabled=false"
  (cd "$t" && ./moved/bin/taxis run scene.yaml --out run --quiet $set3)
  check "[ $? -eq 0 ]" "the moved install runs the default scene"
  check "[ -s '$t/run/frames/000006.png' ] && [ -s '$t/run/figure.png' ]" "it draws frames and the figure"
  if [ -n "$taxis" ]; then
    "$taxis" run "$t/scene.yaml" --out "$t/ref" --quiet $set3 >/dev/null 2>&1
    # (within diff's default tolerance: the build tree's taxis may be a
    # sanitizer build at another optimisation level)
    check "'$taxis' diff '$t/run/frames/000006.png' '$t/ref/frames/000006.png' >/dev/null" \
      "its frame 6 matches the build tree's"
  fi
  check "! grep -q '$t/src' '$t/moved/bin/taxis'" "no path of the deleted source in bin/taxis"
  ;;
deb)
  (cd "$build" && cpack -G DEB > "$work/cpack.log" 2>&1) || { echo "FAIL: cpack (see $work/cpack.log)"; cat "$work/cpack.log"; exit 1; }
  deb=$(ls -t "$build"/taxis_*.deb 2>/dev/null | head -1)
  check "[ -n '$deb' ]" "cpack made a .deb ($deb)"
  dpkg-deb -c "$deb" > "$work/deb-contents.txt"
  for f in ./usr/bin/taxis ./usr/lib/libtaxis.so.0.1.0 ./usr/lib/libtaxis.so.0 ./usr/lib/libtaxis.a \
           ./usr/include/taxis/sim.h ./usr/lib/pkgconfig/taxis.pc ./usr/lib/cmake/taxis/taxisConfig.cmake \
           ./usr/share/man/man1/taxis.1 ./usr/share/bash-completion/completions/taxis; do
    check "grep -q ' $f\( \|\$\)' '$work/deb-contents.txt'" "the .deb holds $f"
  done
  dep=$(dpkg-deb -f "$deb" Depends)
  echo "Depends: $dep"
  for d in libavcodec libyaml libosmesa libpng libgomp fonts-dejavu-core; do
    check "echo '$dep' | grep -q $d" "Depends names $d"
  done
  ;;
*) echo "unknown case $case_"; exit 2 ;;
esac
exit $fail
