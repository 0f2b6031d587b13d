#!/usr/bin/env bash
# Sets up (Debian packages), builds with warnings as errors, runs the whole
# test suite, then the unit tests again under AddressSanitizer + UBSan, then
# the libFuzzer targets (regression inputs replayed, 30 s of fuzzing each).
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/setup.sh
jobs="$(nproc)"

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOMUROS_WERROR=ON -DCOMUROS_BUILD_TESTS=ON > /dev/null
cmake --build build -j"$jobs"
# A test labelled `flaky` is known to fail sometimes and is open work (none
# at present); `ctest -L flaky` runs such tests.
(cd build && ctest --output-on-failure -j"$jobs" --timeout 300 -LE flaky)

# Sanitizer configuration: every unit test (the multi-process integration
# tests run once above; under ASan they only take longer).
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCOMUROS_WERROR=ON -DCOMUROS_SANITIZE=ON \
  -DCOMUROS_BUILD_TESTS=ON > /dev/null
cmake --build build-asan -j"$jobs"
# Fast DDS 2.9 deletes readers through a base pointer of another size
# (new-delete-type-mismatch inside libfastrtps); that check is off, all others on.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
(cd build-asan && ctest --output-on-failure -j"$jobs" --timeout 300 -LE "integration|flaky")

# Fuzzing: clang build in build-fuzz/ of the four fuzz targets only; each
# replays tests/fuzz/<target>/regressions/ and fuzzes 30 s, all in parallel.
unset ASAN_OPTIONS LSAN_OPTIONS UBSAN_OPTIONS
tools/run-fuzz.sh --seconds 30
echo "run-tests: all tests passed"
