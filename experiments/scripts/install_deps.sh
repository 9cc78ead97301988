#!/usr/bin/env bash
# Installs, with apt-get, exactly the Debian 12 packages coverwalk needs to
# build, test and benchmark. Safe to run twice. Run as root (or with sudo).
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # the design card's dependencies
  libceres-dev coinor-libipopt-dev libsuitesparse-dev libeigen3-dev
  libembree-dev libfcl-dev libassimp-dev libgtest-dev
  # helpers (see third_party_notes/)
  coinor-libclp-dev coinor-libcbc-dev coinor-libcgl-dev coinor-libosi-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libnanoflann-dev libboost-graph-dev libbenchmark-dev
  python3-matplotlib  # figures: experiments/scripts/plot_results.py
  # fuzzing (preset fuzz, tests/fuzz/): clang and its libFuzzer/sanitizer
  # runtimes
  clang libclang-rt-14-dev
  # the Python module (python/): pybind11 bindings, numpy arrays, pytest
  pybind11-dev python3-dev python3-numpy python3-pytest
  # sweeps on a real single-node Slurm (tests/slurm/)
  slurm-wlm munge
  # the 3D viewer: three.js inlined into viewer.html; Chromium and PIL for
  # its browser tests (tests/viewer/)
  libjs-three chromium python3-pil
)

if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
    echo "error: run as root (apt-get needs it), e.g. sudo bash $0" >&2
    exit 1
  fi
else
  SUDO=
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install_deps: done"
