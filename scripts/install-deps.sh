#!/usr/bin/env bash
# Installs every Debian 12 package es needs. Idempotent; stops at the first failure.
#   scripts/install-deps.sh               build, test and plot dependencies, and chromium: the
#                                         default test run opens a sweep's report.html in it,
#                                         headless (ctest -L browser)
#   scripts/install-deps.sh --cluster     also GNU parallel, Slurm and munge (for cluster sweeps)
#   scripts/install-deps.sh --no-browser  without chromium (the browser test then skips, saying why)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libceres-dev libopencv-dev
  opencv-doc  # its sample photographs (Apache-2.0 AND BSD-3-Clause) texture the es-sim scenes
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev
  python3 python3-matplotlib python3-numpy python3-pil
  # Sequences as .zip (libzip; ISA-L's igzip inflates their deflated events.txt) and ROS 1 bags (the bag storage library; its headers reach pluginlib,
  # class_loader and their ROS 2 helpers). Tests write bags with the ROS tooling itself.
  libzip-dev libisal-dev librosbag-storage-dev libboost-filesystem-dev
  pluginlib-dev libclass-loader-dev librcpputils-dev librcutils-dev libament-index-cpp-dev
  python3-rosbag python3-roslz4 python3-genpy python3-genmsg python3-std-msgs python3-sensor-msgs python3-geometry-msgs
)
browser=(chromium)
for flag in "$@"; do
  case "${flag}" in
    --cluster) packages+=(parallel slurm-wlm munge) ;;
    --browser) ;;  # the default; kept so that older instructions still work
    --no-browser) browser=() ;;
    *) echo "install-deps: unknown flag ${flag} (--cluster, --no-browser)" >&2; exit 2 ;;
  esac
done
packages+=("${browser[@]}")

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root or install sudo" >&2; exit 1; }
  sudo="sudo"
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: done"
