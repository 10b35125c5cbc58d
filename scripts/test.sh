#!/usr/bin/env bash
# Fresh Debian 12 to a tested tree: installs what is missing, checks the formatting,
# builds Release, runs every test (labels: unit, stat, e2e; pass e.g. `-L unit` to run
# a subset), then the sanitizer and fuzz gate (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
# Each step's time goes to the log (CI's budget is 30 minutes for the whole run).
step() {
  local start=$SECONDS
  "$@"
  echo "test.sh: $* took $((SECONDS - start)) s"
}
step ./scripts/install-deps.sh
step ./scripts/check-format.sh
step ./scripts/build.sh
run_tests() { (cd "${MLT_BUILD_DIR:-build}" && ctest --output-on-failure -j"$(nproc)" "$@"); }
step run_tests "$@"
# The whole suite also runs the sanitizer and fuzz gate (a subset, e.g. -L unit, does not).
if [ $# -eq 0 ] && [ "${MLT_SKIP_SANITIZERS:-0}" != 1 ]; then
  step ./scripts/sanitize.sh
fi
