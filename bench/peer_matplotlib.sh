#!/usr/bin/env bash
# peer_matplotlib.sh SCENE [TAXIS]: `taxis run` writing the movie against
# matplotlib drawing the same frames from the run's dumps and the ffmpeg CLI
# encoding them (libx264, the scene's preset, yuv420p, as the movie).
#   A: `taxis run SCENE` with PNG off: simulation, drawing and encoding.
#   B: bench/peer_matplotlib.py on the particle and link dumps of a run of
#      the same scene (dumped every frame; that run is not timed), then
#      ffmpeg on its PNGs: drawing and encoding only, no simulation.
# Prints both, per frame, and B / A. Needs python3-matplotlib and ffmpeg
# (Debian packages; PYTHON=/usr/bin/python3 where another python3 comes
# first on PATH); work files go to a temporary folder.
set -euo pipefail
scene=${1:?usage: peer_matplotlib.sh SCENE [TAXIS]}
taxis=${2:-build/taxis}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
[ -n "${KEEP:-}" ] && trap - EXIT && echo "work files in $work"
now() { date +%s.%N; }
every=$("$taxis" info "$scene" | awk '$1 == "every:" { print $2; exit }')
every=${every:-1}
preset=$("$taxis" info "$scene" | awk '$1 == "preset:" { gsub(/"/, "", $2); print $2; exit }')
preset=${preset:-ultrafast}
t0=$(now)
"$taxis" run "$scene" --out "$work/a" --set render.png=false --quiet
t1=$(now)
"$taxis" run "$scene" --out "$work/d" --set render.enabled=false --set video.enabled=false \
    --set output.dump_every="$every" --quiet
"${PYTHON:-python3}" "$here/peer_matplotlib.py" "$work/d" "$work/mpl" \
    "$(awk '$1 == "width:" { print $2; exit }' "$work/a/scene.resolved.yaml")" \
    "$(awk '$1 == "height:" { print $2; exit }' "$work/a/scene.resolved.yaml")" | tee "$work/mpl.txt"
t2=$(now)
ffmpeg -loglevel error -y -framerate 30 -i "$work/mpl/%06d.png" \
    -c:v libx264 -preset "$preset" -pix_fmt yuv420p "$work/peer.mp4"
t3=$(now)
frames=$(ls "$work/mpl" | wc -l)
mpl=$(awk '{ print $9 }' "$work/mpl.txt")
awk -v t0="$t0" -v t1="$t1" -v t2="$t2" -v t3="$t3" -v n="$frames" -v m="$mpl" 'BEGIN {
    a = t1 - t0; f = t3 - t2
    printf "%d frames: taxis run (movie) %.2f s, %.1f ms a frame; matplotlib %.2f s + ffmpeg CLI %.2f s = %.2f s, %.1f ms a frame; peer / taxis = %.1f\n",
           n, a, 1e3 * a / n, m, f, m + f, 1e3 * (m + f) / n, (m + f) / a }'
