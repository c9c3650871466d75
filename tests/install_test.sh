#!/usr/bin/env bash
# install_test.sh CASE SRC BUILD [TAXIS]: taxis as a package.
#   layout      cmake --install BUILD into BUILD/install-test/prefix; every
#               file of the layout is there, libtaxis.so has its SONAME and
#               version links, the archive holds the objects, the .pc and
#               the CMake package name the library; include/taxis holds the
#               public headers only, each compiling alone, and libtaxis.so
#               exports exactly the functions they declare
#   standalone  a copy of SRC configured as a distribution builds it (prefix
#               /usr), built, packaged (cpack -G DEB, the .deb kept for the
#               deb case) and installed into a temp prefix; the source copy
#               and its build deleted and the prefix moved; the installed
#               taxis runs the default scene and draws the same frame as the
#               build tree's TAXIS
#   deb         that .deb: dpkg-deb -c lists the layout under /usr with the
#               libraries, taxis.pc and the CMake package in the multiarch
#               folder /usr/lib/<multiarch>, the public headers only; Depends
#               names the libraries taxis links; unpacked, its taxis.pc
#               builds examples/embed.c against its library, which runs; and
#               cpack refuses BUILD when it was configured for another prefix
#   prefix      cmake --install BUILD into a prefix whose path has a space:
#               it ships share/taxis/scenes/default.yaml and the examples;
#               the installed docs' relative links all resolve; the
#               installed taxis runs the installed default scene, and
#               examples/embed.c built with the installed taxis.pc runs,
#               both without LD_LIBRARY_PATH (RPATH)
set -u
case_=${1:?case}; src=$(cd "${2:?src}" && pwd); build=$(cd "${3:?build}" && pwd); taxis=${4:-}
fail=0
check() { if eval "$1"; then echo "ok: $2"; else echo "FAIL: $2"; fail=1; fi; }
work=$build/install-test
mkdir -p "$work"
# The public API, exactly: every other header is the library's own (src/).
public_headers="checkpoint.h detect.h render.h scene.h sim.h status.h taxis.h"
public_headers=$(echo $public_headers)

expect_layout() { # PREFIX LIBDIR: the installed files
  local p=$1 l=$2
  for f in bin/taxis "$l"/libtaxis.so.1.0.0 "$l"/libtaxis.a "$l"/pkgconfig/taxis.pc \
           "$l"/cmake/taxis/taxisConfig.cmake "$l"/cmake/taxis/taxisConfigVersion.cmake \
           "$l"/cmake/taxis/taxisTargets.cmake include/taxis/sim.h include/taxis/scene.h \
           include/taxis/detect.h share/man/man1/taxis.1 share/bash-completion/completions/taxis \
           share/doc/taxis/LICENSE share/doc/taxis/docs/MODEL.md "$l"/taxis/taxis-media.so; do
    check "[ -f '$p/$f' ]" "installed $f"
  done
  check "[ \"\$(readlink '$p/$l/libtaxis.so')\" = libtaxis.so.1 ]" "libtaxis.so -> libtaxis.so.1"
  check "[ \"\$(readlink '$p/$l/libtaxis.so.1')\" = libtaxis.so.1.0.0 ]" "libtaxis.so.1 -> libtaxis.so.1.0.0"
}

case $case_ in
layout)
  p=$work/prefix
  rm -rf "$p"
  cmake --install "$build" --prefix "$p" > "$work/install.log" || { echo "FAIL: cmake --install"; exit 1; }
  expect_layout "$p" lib
  check "readelf -d '$p/lib/libtaxis.so.1.0.0' | grep -q 'SONAME.*\[libtaxis.so.1\]'" "SONAME libtaxis.so.1"
  for sym in taxis_sim_create taxis_sim_step taxis_scene_create taxis_scene_set taxis_detect_structure_count; do
    check "nm -D --defined-only '$p/lib/libtaxis.so.1.0.0' | grep -qw $sym" "libtaxis.so exports $sym"
    check "nm --defined-only '$p/lib/libtaxis.a' 2>/dev/null | grep -qw $sym" "libtaxis.a defines $sym"
  done
  # the library exports the functions the installed headers declare, and
  # nothing else (the library's own functions stay local to it)
  nm -D --defined-only "$p/lib/libtaxis.so.1.0.0" | awk '$2 ~ /^[TtDdBbRrWVi]$/ {print $3}' \
    | sed 's/@.*//' | LC_ALL=C sort -u > "$work/exported.txt"
  cat "$p"/include/taxis/*.h | grep -oE '\btaxis_[a-z0-9_]+ *[(]' | tr -d ' (' | LC_ALL=C sort -u \
    > "$work/declared.txt"
  extra=$(LC_ALL=C comm -23 "$work/exported.txt" "$work/declared.txt" | tr '\n' ' ')
  lack=$(LC_ALL=C comm -13 "$work/exported.txt" "$work/declared.txt" | tr '\n' ' ')
  check "[ -s '$work/declared.txt' ] && [ -z '$extra' ]" "libtaxis.so exports nothing the headers do not declare ($extra)"
  check "[ -z '$lack' ]" "libtaxis.so exports every function the headers declare ($lack)"
  check "PKG_CONFIG_PATH='$p/lib/pkgconfig' pkg-config --libs taxis | grep -q -- '-L$p/lib/pkgconfig/../../lib -Wl,-rpath,$p/lib/pkgconfig/../../lib -ltaxis'" "pkg-config --libs taxis"
  check "PKG_CONFIG_PATH='$p/lib/pkgconfig' pkg-config --modversion taxis | grep -qx 0.1.0" "pkg-config --modversion taxis"
  check "grep -q 'taxis::taxis' '$p/lib/cmake/taxis/taxisTargets.cmake'" "CMake package defines taxis::taxis"
  check "! grep -rq '$src' '$p/lib/pkgconfig' '$p/lib/cmake'" "no source path in the package files"
  got=$(cd "$p/include/taxis" && echo $(LC_ALL=C ls))
  check "[ '$got' = '$public_headers' ]" "include/taxis holds the public headers only ($got)"
  check "! grep -Eq 'struct taxis_sim[[:space:]]*[{]' '$p/include/taxis/sim.h'" "struct taxis_sim is opaque in the installed sim.h"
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
  cmake -S "$t/src" -B "$t/build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
    -DCMAKE_INSTALL_PREFIX=/usr > "$t/configure.log" 2>&1 \
    || { echo "FAIL: configure (see $t/configure.log)"; exit 1; }
  cmake --build "$t/build" -j2 > "$t/build.log" 2>&1 || { echo "FAIL: build (see $t/build.log)"; exit 1; }
  # the .deb of this build, which the deb case checks
  rm -rf "$work/deb"; mkdir -p "$work/deb"
  (cd "$t/build" && cpack -G DEB > "$work/deb/cpack.log" 2>&1) \
    || { echo "FAIL: cpack (see $work/deb/cpack.log)"; cat "$work/deb/cpack.log"; exit 1; }
  cp "$t/build"/taxis_*.deb "$work/deb/"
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
  deb=$(ls "$work"/deb/taxis_*.deb 2>/dev/null | head -1)
  check "[ -n '$deb' ]" "the distribution build of install_standalone made a .deb ($deb)"
  [ -n "$deb" ] || exit 1
  ma=$(dpkg-architecture -qDEB_HOST_MULTIARCH)
  L=./usr/lib/$ma
  dpkg-deb -c "$deb" > "$work/deb-contents.txt"
  for f in ./usr/bin/taxis $L/libtaxis.so.1.0.0 $L/libtaxis.so.1 $L/libtaxis.so $L/libtaxis.a \
           $L/pkgconfig/taxis.pc $L/cmake/taxis/taxisConfig.cmake $L/cmake/taxis/taxisTargets.cmake \
           ./usr/include/taxis/sim.h ./usr/share/man/man1/taxis.1 \
           ./usr/share/bash-completion/completions/taxis ./usr/share/doc/taxis/LICENSE; do
    check "grep -q ' $f\( \|\$\)' '$work/deb-contents.txt'" "the .deb holds $f"
  done
  check "! grep -Eq ' [.]/usr/lib/(libtaxis|pkgconfig|cmake)' '$work/deb-contents.txt'" \
    "nothing of taxis directly in /usr/lib (the multiarch folder is $L)"
  got=$(sed -n 's|.* \./usr/include/taxis/\([^ ]*\.h\)$|\1|p' "$work/deb-contents.txt" | LC_ALL=C sort)
  check "[ '$(echo $got)' = '$public_headers' ]" "the .deb's headers are the public ones ($(echo $got))"
  dep=$(dpkg-deb -f "$deb" Depends)
  echo "Depends: $dep"
  for d in libavcodec libyaml libosmesa libpng libgomp fonts-dejavu-core; do
    check "echo '$dep' | grep -q $d" "Depends names $d"
  done
  # the package's files fit together: unpacked, its taxis.pc points at its
  # multiarch folder and builds the example against its library
  root=$work/deb/root
  rm -rf "$root"; dpkg-deb -x "$deb" "$root"
  export PKG_CONFIG_PATH=$root/usr/lib/$ma/pkgconfig
  libdir=$(pkg-config --variable=libdir taxis)
  check "[ \"\$(cd '$libdir' 2>/dev/null && pwd -P)\" = \"\$(cd '$root/usr/lib/$ma' && pwd -P)\" ]" \
    "the packaged taxis.pc's libdir is /usr/lib/$ma ($libdir)"
  line="cc $src/examples/embed.c $(pkg-config --cflags --libs taxis) -o $work/deb/embed"
  echo "link line: $line"
  if $line; then
    LD_LIBRARY_PATH=$root/usr/lib/$ma "$work/deb/embed" "$src/tests/golden/links.yaml" > "$work/deb/embed.txt"
    check "[ $? -eq 0 ] && grep -Eq '^60 steps, [1-9][0-9]* structures' '$work/deb/embed.txt'" \
      "the example built with the packaged taxis.pc runs on the packaged library"
    check "LD_LIBRARY_PATH='$root/usr/lib/$ma' ldd '$work/deb/embed' | grep -q '$root/usr/lib/$ma/libtaxis.so.1'" \
      "it loads libtaxis.so.1 from the package's /usr/lib/$ma"
  else
    check false "the example builds with the packaged taxis.pc"
  fi
  # a build configured for another prefix is not packaged
  bprefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
  if [ "$bprefix" != /usr ]; then
    rm -f "$build"/taxis_*.deb
    (cd "$build" && cpack -G DEB > "$work/cpack-refused.log" 2>&1); rc=$?
    # (cmake wraps the message: its lines joined)
    check "[ $rc -ne 0 ] && tr -s ' \\n' ' ' < '$work/cpack-refused.log' | grep -q 'configure a build with -DCMAKE_INSTALL_PREFIX=/usr'" \
      "cpack refuses the build tree configured for $bprefix"
    check "! ls '$build'/taxis_*.deb > /dev/null 2>&1" "and makes no .deb there"
  fi
  ;;
prefix)
  p="$work/a prefix/with space"
  rm -rf "$work/a prefix"
  cmake --install "$build" --prefix "$p" > "$work/install-prefix.log" || { echo "FAIL: cmake --install"; exit 1; }
  for f in share/taxis/scenes/default.yaml share/taxis/scenes/paper/fig3-def.yaml \
           share/taxis/examples/embed.c share/taxis/examples/CMakeLists.txt; do
    check "[ -f \"\$p/$f\" ]" "installed $f"
  done
  d="$p/share/doc/taxis"
  n=0
  for md in "$d"/README.md "$d"/CONVENTIONS.md "$d"/docs/*.md "$d"/scenes/paper/README.md "$d"/bench/HISTORY.md; do
    check "[ -f \"$md\" ]" "installed doc ${md#$d/}"
    for l in $(grep -o '\](\([^)#]*\)' "$md" | sed 's/^](//' | grep -v '^[a-z]*:' || true); do
      n=$((n + 1))
      [ -e "$(dirname "$md")/$l" ] || { echo "FAIL: installed ${md#$d/} links to $l, which is not installed"; fail=1; }
    done
  done
  check "[ $n -gt 20 ]" "the installed docs' $n relative links checked"
  (cd "$work" && rm -rf prun && env -u LD_LIBRARY_PATH "$p/bin/taxis" run "$p/share/taxis/scenes/default.yaml" \
     --set time.steps=6 --set figure.steps=0,6 --set video.enabled=false --out prun --quiet)
  check "[ \$? -eq 0 ] && [ -s '$work/prun/figure.png' ]" "the installed taxis runs the installed default scene without LD_LIBRARY_PATH"
  rm -f "$work/embed-prefix"
  # a sanitized libtaxis needs its runtime in the program too
  xflags=""; [ -n "${TAXIS_SANITIZED:-}" ] && xflags="-fsanitize=address,undefined"
  # (eval: pkg-config escapes the space of the prefix with a backslash)
  eval cc -std=c11 $xflags '"$p/share/taxis/examples/embed.c"' \
    "$(PKG_CONFIG_PATH="$p/lib/pkgconfig" pkg-config --cflags --libs taxis)" -o '"$work/embed-prefix"'
  check "[ -x '$work/embed-prefix' ]" "examples/embed.c builds with the installed taxis.pc"
  check "readelf -d '$work/embed-prefix' | grep -qF 'with space/lib'" "the program's RUNPATH names the prefix's lib"
  out=$(env -u LD_LIBRARY_PATH "$work/embed-prefix" "$p/share/taxis/scenes/default.yaml" 2>&1)
  check "[ \$? -eq 0 ] && echo \"\$out\" | grep -q structures" "the program runs without LD_LIBRARY_PATH ($out)"
  ;;
*) echo "unknown case $case_"; exit 2 ;;
esac
exit $fail
