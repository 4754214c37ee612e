#!/usr/bin/env bash
# Installs cbfnav's build and run dependencies from Debian 12's packages.
# Idempotent: apt-get runs only when a package is missing. Run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  coinor-libipopt-dev libnlopt-cxx-dev libeigen3-dev
  libopencv-dev libopencv-contrib-dev libceres-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev   # the sanitizer build and libFuzzer (scripts/sanitize.sh)
  python3 python3-matplotlib python3-numpy
  slurm-wlm munge               # the one-node Slurm of tests/slurm (scripts/slurm, issue 15)
  libapriltag-dev               # AprilTag 3 in bench/detector_comparison_benchmark
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: missing packages and not root; run as root or install: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
