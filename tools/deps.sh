#!/usr/bin/env bash
# deps.sh [--test]: install the Debian 12 packages that taxis needs, only
# those that are missing. Run as root (or with sudo available).
#
#   tools/deps.sh          what building and running taxis need
#   tools/deps.sh --test   that, and what the test suite needs besides
#
# A workstation that only runs the model gets no scheduler, MPI or second
# compiler; the test suite drives those (a local Slurm, mpirun, clang's
# libFuzzer and clang-format), so --test adds them.
set -euo pipefail

usage() { echo "usage: tools/deps.sh [--test]" >&2; exit 2; }
test_too=0
case "${1-}" in
  "") ;;
  --test) test_too=1 ;;
  -h|--help) echo "usage: tools/deps.sh [--test]"; exit 0 ;;
  *) usage ;;
esac
[ $# -le 1 ] || usage

# Building and running: compiler, CMake, libyaml, OSMesa/EGL, libpng,
# FreeType and a font, libavcodec, zlib, cairo (figures as PDF and SVG);
# the Python package's NumPy, and venv, pip and setuptools to install it.
pkgs=(build-essential cmake pkg-config git
      libyaml-dev zlib1g-dev
      libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
      libpng-dev libfreetype-dev fonts-dejavu-core libcairo2-dev
      libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
      python3-numpy python3-venv python3-pip python3-setuptools)

# The test suite: ffprobe reads the movies back, OpenMPI and a local Slurm
# run the sweeps, VTK's Python reads the VTK files, poppler's pdftotext reads
# the PDF figures, clang builds the fuzz harnesses, clang-format checks the
# layout, man-db and dpkg-dev check the man page and the .deb, file the
# binaries, strace holds a sweep's child in its signal window; pytest,
# matplotlib (and Pillow), nbconvert and the IPython kernel run the Python
# package's tests and its notebook.
test_pkgs=(ffmpeg
           libopenmpi-dev openmpi-bin
           slurmctld slurmd slurm-client munge
           python3 python3-vtk9 poppler-utils
           clang libclang-rt-14-dev libomp-dev clang-format-14
           man-db dpkg-dev file strace
           python3-pytest python3-matplotlib jupyter-nbconvert python3-ipykernel)
[ "$test_too" -eq 0 ] || pkgs+=("${test_pkgs[@]}")

missing=()
for p in "${pkgs[@]}"; do
  # installed, or installed with a trigger of another install still pending
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -Eq "install ok (installed|triggers-)" ||
    missing+=("$p")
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
