#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, build-fuzz/, only the libraries they
# need) and runs them: each target first replays every regression input in
# tests/fuzz/<target>/regressions/ (crashes fixed earlier must stay fixed),
# then fuzzes for SECONDS from its seeds (tests/fuzz/<target>/seeds/) plus a
# scratch corpus. Targets run in parallel; exit code 0 only if none found a
# crash, leak, timeout or out-of-memory. A finding is written to
# build-fuzz/findings/<target>/ (copy it into regressions/ once fixed).
#
#   tools/run-fuzz.sh [--seconds S] [--jobs N] [--build-only] [TARGET...]
#   targets: plan_validator text_plan scenario program_check (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir="$PWD"
all_targets=(plan_validator text_plan scenario program_check)
seconds=30
jobs=4
build_only=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --build-only) build_only=1; shift ;;
    --list) printf '%s\n' "${all_targets[@]}"; exit 0 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) echo "run-fuzz: unknown option $1 (--seconds S, --jobs N, --build-only, --list)" >&2; exit 2 ;;
    *)
      if [[ " ${all_targets[*]} " != *" $1 "* ]]; then
        echo "run-fuzz: unknown fuzz target '$1' (known: ${all_targets[*]})" >&2; exit 2
      fi
      targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then echo "run-fuzz: --seconds must be a whole number > 0 (got '$seconds')" >&2; exit 2; fi
if ! [[ "$jobs" =~ ^[1-9][0-9]*$ ]]; then echo "run-fuzz: --jobs must be a whole number > 0 (got '$jobs')" >&2; exit 2; fi
build="${COMUROS_FUZZ_BUILD_DIR:-$source_dir/build-fuzz}"

if ! command -v clang++ >/dev/null; then
  echo "run-fuzz: clang++ is missing (run deploy/setup.sh: it installs clang and libclang-rt-dev)" >&2; exit 1
fi
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOMUROS_WERROR=ON \
    -DCOMUROS_FUZZ=ON -DCOMUROS_BUILD_TESTS=OFF "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" > /dev/null
fi
build_targets=()
for t in "${targets[@]}"; do build_targets+=("comuros-fuzz-$t"); done
cmake --build "$build" -j"$(nproc)" --target "${build_targets[@]}"
[ "$build_only" -eq 1 ] && exit 0

# Leaks are findings too; -rss_limit_mb bounds memory, -timeout a single input.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
common=(-timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1)

run_one() {
  local t="$1" dir="$source_dir/tests/fuzz/$1" out="$build/fuzz-runs/$1"
  local binary="$build/bin/comuros-fuzz-$t"
  mkdir -p "$out/corpus" "$build/findings/$t"
  # 1. Regression inputs: each must run clean.
  local regressions=("$dir"/regressions/*)
  if [ -e "${regressions[0]}" ]; then
    if ! "$binary" "${common[@]}" "${regressions[@]}" > "$out/regressions.log" 2>&1; then
      echo "run-fuzz: $t: a regression input fails again (log: $out/regressions.log)"; return 1
    fi
  fi
  # 2. Fuzzing: new inputs go to the scratch corpus, findings to findings/<t>/.
  if ! "$binary" "${common[@]}" -max_total_time="$seconds" -artifact_prefix="$build/findings/$t/" \
      "$out/corpus" "$dir/seeds" > "$out/fuzz.log" 2>&1; then
    echo "run-fuzz: $t: FOUND A PROBLEM (log: $out/fuzz.log, input in $build/findings/$t/)"
    grep -m3 -E "ERROR|SUMMARY|Test unit written" "$out/fuzz.log" || true
    return 1
  fi
  echo "run-fuzz: $t: ${seconds}s clean, $(grep -m1 -oE 'stat::number_of_executed_units: *[0-9]+' "$out/fuzz.log" | grep -oE '[0-9]+$') inputs, $(find "$dir"/regressions -type f 2>/dev/null | wc -l) regression inputs replayed"
}

# In batches of --jobs (4 targets x 30 s on 2 cores take ~30 s of wall time).
failed=0
batch=()
for t in "${targets[@]}"; do
  run_one "$t" &
  batch+=($!)
  if [ "${#batch[@]}" -ge "$jobs" ]; then
    for pid in "${batch[@]}"; do wait "$pid" || failed=1; done
    batch=()
  fi
done
for pid in "${batch[@]}"; do wait "$pid" || failed=1; done
[ "$failed" -eq 0 ] && echo "run-fuzz: all ${#targets[@]} targets clean" || echo "run-fuzz: findings (see above)" >&2
exit "$failed"
