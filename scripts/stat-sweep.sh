#!/usr/bin/env bash
# Calibration of the statistical tests (test/support/stat_rule.h).
#
#   scripts/stat-sweep.sh [-n RUNS] [--from K] [-R REGEX] [-j JOBS]   rerun the
#       statistical tests with RUNS fresh seed sets (MLT_TEST_SEED=K..K+RUNS-1, K = 1 by
#       default) and report, per test, the failures observed against the stated rate
#       (2e-6 per test); --report adds up every seed set run so far.
#   scripts/stat-sweep.sh --fault NAME [-R REGEX]           run them once with a
#       deliberate error switched in (MLT_TEST_FAULT; names in libmlt/core/fault.h) and
#       list the tests that catch it.
#   scripts/stat-sweep.sh --report                          summarise the seed sets
#       already run (e.g. of a sweep that was stopped).
#
# The statistical tests are the `stat` label and the e2e furnace, slab and agreement
# tests.
# Needs a built tree (scripts/build.sh); results go to $MLT_BUILD_DIR/stat-sweep/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${MLT_BUILD_DIR:-build}
runs=50
from=1
regex=""
fault=""
report=0
jobs=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    -n) runs=$2; shift 2 ;;
    --from) from=$2; shift 2 ;;
    -R) regex=$2; shift 2 ;;
    -j) jobs=$2; shift 2 ;;
    --fault) fault=$2; shift 2 ;;
    --report) report=1; shift ;;
    *) echo "stat-sweep.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
out="$build/stat-sweep"
mkdir -p "$out"

# One pass over the statistical tests; junit XML per label into $1.
run_pass() {
  local tag=$1
  export MLT_STAT_PVALUES="$PWD/$out/$tag-pvalues.txt"
  rm -f "$MLT_STAT_PVALUES"
  local args=(--test-dir "$build" -j"$jobs" --timeout 1800)
  ctest "${args[@]}" -L stat ${regex:+-R "$regex"} --output-junit "$PWD/$out/$tag-stat.xml" \
    >"$out/$tag-stat.log" 2>&1 || true
  ctest "${args[@]}" -L e2e -R "${regex:-Furnace|Agreement|Slab}" \
    --output-junit "$PWD/$out/$tag-e2e.xml" >"$out/$tag-e2e.log" 2>&1 || true
}

if [ "$report" = 1 ]; then
  tags=()
  for f in "$out"/seed-*-stat.xml; do
    [ -e "$f" ] || continue
    tag=$(basename "$f" -stat.xml)
    [ -e "$out/$tag-e2e.xml" ] && tags+=("$tag")
  done
elif [ -n "$fault" ]; then
  rm -f "$out"/fault-"$fault"-*
  MLT_TEST_FAULT=$fault run_pass "fault-$fault"
  tags=("fault-$fault")
else
  [ "$from" = 1 ] && rm -f "$out"/seed-*
  tags=()
  for k in $(seq "$from" $((from + runs - 1))); do
    MLT_TEST_SEED=$k run_pass "seed-$k"
    tags+=("seed-$k")
    echo "seed set $k done" >&2
  done
fi

/usr/bin/python3 - "$out" "$fault" "${tags[@]}" <<'EOF'
import sys, glob, xml.etree.ElementTree as ET
out, fault, tags = sys.argv[1], sys.argv[2], sys.argv[3:]
rate = 2e-6  # kCaseFalseAlarm, test/support/stat_rule.h
runs, fails = {}, {}
for tag in tags:
    for f in glob.glob(f"{out}/{tag}-*.xml"):
        for tc in ET.parse(f).getroot().iter("testcase"):
            name = tc.get("name")
            if tc.get("status") == "notrun" or tc.find("skipped") is not None:
                continue
            runs[name] = runs.get(name, 0) + 1
            if tc.find("failure") is not None or tc.get("status") == "fail":
                fails[name] = fails.get(name, 0) + 1
total_runs = sum(runs.values())
total_fail = sum(fails.values())
if fault:
    print(f"fault {fault}: {len(fails)} of {len(runs)} statistical tests fail")
    for n in sorted(fails): print(f"  FAILS  {n}")
else:
    print(f"{len(runs)} statistical tests x {len(tags)} seed sets = {total_runs} runs; "
          f"stated rate {rate:g} per test run, so {total_runs * rate:.2g} failures expected; "
          f"observed {total_fail}")
    print(f"suite rate stated: {len(runs) * rate:.2g} per CI run (target < 1e-3)")
    for n in sorted(fails):
        print(f"  {n}: {fails[n]} of {runs[n]} runs failed")
    # Under correct code every comparison's p-value is uniform: the share below each
    # level must match it (a binomial z beside each).
    ps = []
    for tag in tags:
        for f in glob.glob(f"{out}/{tag}-pvalues.txt"):
            ps += [float(line.split()[-1]) for line in open(f) if line.strip()]
    if ps:
        print(f"{len(ps)} comparisons' p-values (t tests and chi-square):")
        for level in (0.1, 0.01, 0.001, 1e-4):
            k = sum(p < level for p in ps)
            e = len(ps) * level
            z = (k - e) / max(1e-12, (e * (1 - level)) ** 0.5)
            print(f"  p < {level:<6g}: {k:6d} observed, {e:9.1f} expected (z {z:+.1f})")
EOF
