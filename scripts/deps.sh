#!/usr/bin/env bash
# Shared by run.sh and test.sh: install the Debian packages atmoglobe needs, only those missing,
# then configure and build. Sourced, not executed.
set -euo pipefail

ATMO_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ATMO_BUILD=${ATMO_BUILD:-$ATMO_ROOT/build}

# Build and runtime dependencies (Debian 12 names). Data packages are optional at run time,
# but the default scene and the tests use them, so both scripts install them.
ATMO_PACKAGES=(
  cmake g++ make pkg-config
  libglfw3-dev libglm-dev libnetcdf-dev libhdf5-dev netcdf-bin libstb-dev catch2 libimgui-dev python3-glad
  libegl-dev libegl-mesa0 libgl1-mesa-dri libgl-dev
  libgdal-dev libtinygltf-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev libtbb-dev zlib1g-dev fonts-dejavu-core
  xvfb x11-apps xdotool imagemagick gnuplot-nox ffmpeg
  ferret-datasets xplanet-images gmt-gshhg-low gmt-gshhg-high gmt-gshhg-full libncarg-data
  assimp-testmodels
  slurmctld slurmd slurm-client munge
)

# The fuzz build's compiler and libFuzzer (scripts/fuzz.sh), installed only by the scripts
# that need them: atmo_install_missing "${ATMO_FUZZ_PACKAGES[@]}".
ATMO_FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)

# Installs what is missing of ATMO_PACKAGES, and of the packages named (if any).
atmo_install_missing() {
  local missing=() p
  for p in "${ATMO_PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "atmoglobe: installing missing Debian packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Without a display, a private Xvfb on a display number nobody uses (so parallel runs and a
# user's X server are left alone), stopped when the calling script exits.
atmo_display() {
  [ -n "${DISPLAY:-}" ] && return 0
  local n display=""
  for n in $(seq 90 190); do
    [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] || { display=":$n"; break; }
  done
  Xvfb "$display" -screen 0 1280x720x24 -nolisten tcp >/dev/null 2>&1 &
  ATMO_XVFB_PID=$!
  trap 'kill "$ATMO_XVFB_PID" 2>/dev/null || true' EXIT
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X${display#:}" ] && break; sleep 0.1; done
  export DISPLAY=$display
}

atmo_build() {
  # Configure once; later calls only rebuild what changed. Arguments: the targets to build
  # (run.sh: the executable alone, not the tests); none: everything.
  if [ ! -f "$ATMO_BUILD/CMakeCache.txt" ]; then
    cmake -S "$ATMO_ROOT" -B "$ATMO_BUILD" -DCMAKE_BUILD_TYPE=Release
  fi
  local targets=()
  for t in "$@"; do targets+=(--target "$t"); done
  cmake --build "$ATMO_BUILD" --parallel "$(nproc)" "${targets[@]}"
}
