#!/usr/bin/env bash
# Installs cbfnav's build and run dependencies from Debian 12's packages.
# Idempotent: apt-get runs only when a package is missing. Run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  coinor-libipopt-dev libnlopt-cxx-dev libeigen3-dev
  libopencv-dev libopencv-contrib-dev libceres-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libboost-dev                  # header-only Boost.Random: the simulated sensors' normals
  libssl-dev                    # sha256 of a campaign's files (cbfnav montecarlo's shard.json)
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev   # the sanitizer build and libFuzzer (scripts/sanitize.sh)
  lld                           # links faster than BFD ld (CMakeLists.txt: CBFNAV_USE_LLD)
  python3 python3-matplotlib python3-numpy
  # The camera stream of `cbfnav sitl` / `cbfnav offboard` (RTP H.264 on UDP, as PX4's Gazebo
  # camera): x264enc (ugly), rtph264pay/depay and udpsrc/sink (good), avdec_h264 (libav).
  gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-plugins-ugly
  gstreamer1.0-libav gstreamer1.0-tools
  slurm-wlm munge               # the one-node Slurm of tests/slurm (scripts/slurm, issue 15)
  libapriltag-dev               # AprilTag 3 in bench/detector_comparison_benchmark
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm run node-mavlink, the independent MAVLink implementation the codec is tested
# against. Debian's packages, unless a node and an npm are already there (a newer Node.js
# package replaces Debian's npm, and would conflict with it).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  missing+=(nodejs npm)
fi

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

# node-mavlink, pinned by tests/mavlink/node/package.json and package-lock.json, into that folder
# (node_modules is not committed). Reinstalled only when the lock file changed.
node_dir="$(dirname "$0")/../tests/mavlink/node"
stamp="$node_dir/node_modules/.package-lock.json"
if [[ ! -f "$stamp" || "$node_dir/package-lock.json" -nt "$stamp" ]]; then
  echo "setup: installing node-mavlink (npm ci in tests/mavlink/node)"
  (cd "$node_dir" && npm ci --no-audit --no-fund --loglevel=error)
fi
