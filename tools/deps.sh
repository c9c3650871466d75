#!/usr/bin/env bash
# deps.sh: install the Debian 12 packages taxis needs to build, run and test,
# only those that are missing. Run as root (or with sudo available).
set -euo pipefail
pkgs=(build-essential cmake pkg-config
      libyaml-dev
      libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
      libpng-dev libfreetype-dev fonts-dejavu-core
      libavcodec-dev libavformat-dev libswscale-dev libavutil-dev ffmpeg
      libopenmpi-dev openmpi-bin
      slurmctld slurmd slurm-client munge
      zlib1g-dev python3-vtk9
      clang libclang-rt-14-dev libomp-dev clang-format-14
      man-db dpkg-dev file git)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#pkgs[@]} packages present"
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
