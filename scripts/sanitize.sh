#!/usr/bin/env bash
# The sanitizer and fuzz gate: builds the library, the apps, the unit and e2e tests and
# the input fuzzer with AddressSanitizer and UndefinedBehaviorSanitizer (-O1) in
# build-asan/ (MLT_ASAN_BUILD_DIR), runs the unit tests and the e2e tests (every shipped
# scene with every integrator at a tiny size among them) under them, then
# MLT_FUZZ_CASES (default 400) cases of test/fuzz's input fuzzer against the sanitized
# mlt-render, and MLT_FUZZ_VDB_CASES (default 200) more that each damage a .vdb file;
# any report, crash, hang or unclean message fails the run. The statistical e2e renders
# (furnaces, slabs, agreement) are left to the Release run: the same code at 20x the
# cost; so is the parser's scale test, whose TIMEOUT is set for Release. Called by
# scripts/test.sh (when it runs the whole suite); MLT_SKIP_SANITIZERS=1 skips it there.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MLT_ASAN_BUILD_DIR:-build-asan}
flags="-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
if [ ! -f "$build_dir/build.ninja" ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DMLT_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    >/dev/null
fi
start=$SECONDS
cmake --build "$build_dir" -- -j"$(nproc)" mlt-render mlt-imgtool mlt-vdbgen mlt-vdbinfo \
  mlt_unit_tests mlt_e2e_tests mlt-fuzz-inputs
echo "sanitize.sh: build took $((SECONDS - start)) s"
start=$SECONDS
export ASAN_OPTIONS=abort_on_error=0:halt_on_error=1:detect_leaks=1:exitcode=99
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$build_dir" &&
  ctest --output-on-failure -j"$(nproc)" -L 'unit|e2e' -E 'Agreement|Furnace|Slab|unit\.scale' "$@")
echo "sanitize.sh: tests took $((SECONDS - start)) s"
start=$SECONDS
"$build_dir/test/mlt-fuzz-inputs" --render "$PWD/$build_dir/apps/mlt-render" \
  --cases "${MLT_FUZZ_CASES:-400}" --vdb "${MLT_FUZZ_VDB_CASES:-200}" \
  --seed "${MLT_FUZZ_SEED:-1}" --timeout 120 --corpus "$build_dir/fuzz-findings"
echo "sanitize.sh: fuzzing took $((SECONDS - start)) s"
