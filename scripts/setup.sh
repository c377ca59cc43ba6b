#!/usr/bin/env bash
# Installs what TriboFIX needs on Debian 12 (as root), configures and builds it in ./build.
# Idempotent: installed packages are skipped, a second run rebuilds incrementally.
#   scripts/setup.sh            # Release build in build/
#   BUILD_DIR=out scripts/setup.sh
#   BUILD_DIR=out CMAKE_ARGS="-DTRIBOFIX_SANITIZE=ON" scripts/setup.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$root/build}
jobs=${JOBS:-2}

packages=(build-essential cmake pkg-config libopenmpi-dev openmpi-bin libhdf5-openmpi-dev hdf5-tools
          libsundials-dev libmetis-dev libgtest-dev gfortran python3-h5py python3-matplotlib python3-numpy)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then sudo=sudo; else
      echo "setup: these Debian packages are missing and this is not root: ${missing[*]}" >&2
      echo "setup: run as root, or: apt-get install ${missing[*]}" >&2
      exit 1
    fi
  else
    sudo=
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# CMAKE_ARGS: extra configure options (scripts/test.sh --sanitize passes its own); given, they are
# applied to an existing build folder too.
if [ ! -f "$build_dir/CMakeCache.txt" ] || [ -n "${CMAKE_ARGS:-}" ]; then
  # shellcheck disable=SC2086 # CMAKE_ARGS is a list of words
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-}
fi
cmake --build "$build_dir" -j"$jobs"
