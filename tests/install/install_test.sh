#!/usr/bin/env bash
# Installs the build into a temporary prefix, builds the consumer project against it with
# find_package(cbfnav), runs it, and flies the installed app from an unrelated folder with a
# default config found by name (issue 11). Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" -j2 >/dev/null
"$work/consumer/consumer" "$source/tests/data/aruco_tutorial_singlemarkers.jpg" \
  "$source/tests/data/aruco_tutorial_camera_params.yml" \
  "$source/tests/data/aruco_tutorial_sheet_layout.yaml"
cd "$work"
"$work/prefix/bin/cbfnav" fly --config setting1.yaml --sensing ideal --no-plots --quiet \
  --out "$work/fly"
grep -q '"outcome": "landed"' "$work/fly/summary.json"
echo "install_test: the installed cbfnav flew setting1.yaml from $work"
