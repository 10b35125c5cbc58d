#!/usr/bin/env bash
# Configures (once) and builds the Release tree in build/. Incremental after the first run.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MLT_BUILD_DIR:-build}
if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DMLT_WERROR="${MLT_WERROR:-OFF}" >/dev/null
fi
cmake --build "$build_dir" -- -j"$(nproc)" "$@"
