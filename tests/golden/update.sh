#!/bin/sh
# Regenerate the golden references tests/golden/ref/<scene>/ from the
# current build: `tests/golden/update.sh BUILD_DIR` (or
# `cmake --build BUILD_DIR --target golden-update`). One thread, llvmpipe's
# default settings. Look at the new frames before committing them.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:?usage: update.sh BUILD_DIR}
taxis="$build/taxis"
[ -x "$taxis" ] || { echo "update.sh: no $taxis (build first)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for scene in links density threads disc structures paths; do
  "$taxis" run "$here/$scene.yaml" --out "$tmp/$scene" --threads 1 --quiet
  rm -rf "$here/ref/$scene"
  mkdir -p "$here/ref/$scene"
  cp "$tmp/$scene"/frames/[0-9]*.png "$here/ref/$scene/"
  [ -f "$tmp/$scene/figure.png" ] && cp "$tmp/$scene/figure.png" "$here/ref/$scene/"
  echo "update.sh: $scene: $(ls "$here/ref/$scene" | wc -l) files in tests/golden/ref/$scene"
done
