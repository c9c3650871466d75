#!/usr/bin/env bash
# peer_ffmpeg.sh DIR: the peer route on frames bench_render left in DIR
# (000001.png ...): encode them with the ffmpeg CLI (libx264, the same
# preset ultrafast as taxis by default, yuv420p) and print seconds and frames/s. The PNG
# writing itself is timed by bench_render ("png"); add both for the route.
set -euo pipefail
dir=${1:-/tmp/bench_render}
preset=${2:-ultrafast}
n=$(ls "$dir" | grep -cE '^[0-9]{6}\.png$')
[ "$n" -gt 0 ] || { echo "peer_ffmpeg.sh: no NNNNNN.png in $dir" >&2; exit 1; }
start=$(date +%s.%N)
ffmpeg -hide_banner -loglevel error -y -framerate 30 -start_number 1 -i "$dir/%06d.png" \
  -c:v libx264 -preset "$preset" -pix_fmt yuv420p "$dir/peer.mp4"
end=$(date +%s.%N)
awk -v n="$n" -v a="$start" -v b="$end" -v p="$preset" \
  'BEGIN { s = b - a; printf "ffmpeg CLI (libx264 %s, yuv420p) on %d PNGs: %.2f s, %.1f ms a frame, %.1f frames/s\n", p, n, s, 1e3 * s / n, n / s }'
