#!/usr/bin/env bash
# Fresh Debian 12 to a tested tree: installs what is missing, builds Release, runs
# every test (labels: unit, stat, e2e; pass e.g. `-L unit` to run a subset).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/check-format.sh
./scripts/build.sh
cd "${MLT_BUILD_DIR:-build}"
ctest --output-on-failure -j"$(nproc)" "$@"
