#!/usr/bin/env bash
# Fresh Debian 12 to a rendered demo: installs what is missing, builds Release,
# renders scenes/demo.json to out/demo.exr and out/demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p out
build/apps/mlt-render scenes/demo.json -o out/demo.exr --png out/demo.png "$@"
