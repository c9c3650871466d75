#!/usr/bin/env bash
# peer_route.sh SCENE [TAXIS]: the in-process movie against the peer route on
# one scene. A: `taxis run` writing the movie only (PNG off). B: `taxis run`
# writing PNGs only (video off), then the ffmpeg CLI on those PNGs (libx264,
# the scene's x264 preset, yuv420p). Prints both times and B / A. Needs
# ffmpeg (Debian package ffmpeg) for B; work files go to a temporary folder.
set -euo pipefail
scene=${1:?usage: peer_route.sh SCENE [TAXIS]}
taxis=${2:-build/taxis}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
now() { date +%s.%N; }
preset=$("$taxis" info "$scene" | awk '$1 == "preset:" { gsub(/"/, "", $2); print $2; exit }')
preset=${preset:-ultrafast}
t0=$(now)
"$taxis" run "$scene" --out "$work/a" --set render.png=false --quiet
t1=$(now)
"$taxis" run "$scene" --out "$work/b" --set video.enabled=false --quiet
t2=$(now)
ffmpeg -loglevel error -y -framerate 30 -i "$work/b/frames/%06d.png" \
    -c:v libx264 -preset "$preset" -pix_fmt yuv420p "$work/b/peer.mp4"
t3=$(now)
frames=$(ls "$work/b/frames" | wc -l)
awk -v t0="$t0" -v t1="$t1" -v t2="$t2" -v t3="$t3" -v n="$frames" 'BEGIN {
    a = t1 - t0; b = t2 - t1; f = t3 - t2
    printf "%d frames: movie in process %.2f s; PNGs %.2f s + ffmpeg CLI %.2f s = %.2f s; peer / taxis = %.2f\n",
           n, a, b, f, b + f, (b + f) / a }'
