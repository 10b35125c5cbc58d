#!/usr/bin/env bash
# Fresh Debian 12 to a tested tree: installs what is missing, checks the formatting,
# builds Release, runs every test (labels: unit, stat, e2e; pass e.g. `-L unit` to run
# a subset), then the sanitizer and fuzz gate (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/check-format.sh
./scripts/build.sh
(cd "${MLT_BUILD_DIR:-build}" && ctest --output-on-failure -j"$(nproc)" "$@")
# The whole suite also runs the sanitizer and fuzz gate (a subset, e.g. -L unit, does not).
if [ $# -eq 0 ] && [ "${MLT_SKIP_SANITIZERS:-0}" != 1 ]; then
  ./scripts/sanitize.sh
fi
