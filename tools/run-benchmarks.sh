#!/usr/bin/env bash
# Runs the performance benchmarks (docs/performance.md) on a Release build:
# builds build-release/ (Release, tests on: the gateway benchmark needs the
# fake provider), runs prompt, gateway, latency and scale (10, 50, 100
# robots), writes the JSON into out/ and prints the tables.
#
#   tools/run-benchmarks.sh                 # everything
#   ROBOTS="10" tools/run-benchmarks.sh     # scale with 10 robots only
#   BENCHES="prompt gateway" tools/run-benchmarks.sh
#
# Environment: ROBOTS (scale team sizes), BENCHES (subset), JOBS (build
# parallelism), OUT (output folder), COMUROS_DOMAIN (DDS domain; each run
# uses a fresh partition). Warnings are not errors here: GCC 12 at -O3
# reports a false -Wrestrict in std::string (GCC bug 105329); the
# warnings-as-errors build is the RelWithDebInfo one of tools/run-tests.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

ROBOTS="${ROBOTS:-10 50 100}"
BENCHES="${BENCHES:-prompt gateway latency scale}"
OUT="${OUT:-out}"
JOBS="${JOBS:-$(nproc)}"

cmake -S . -B build-release -G Ninja -DCMAKE_BUILD_TYPE=Release -DCOMUROS_WERROR=OFF -DCOMUROS_BUILD_TESTS=ON >/dev/null
cmake --build build-release -j"$JOBS" --target comuros comuros-task-manager comuros-llm-gateway \
  comuros-event-classifier comuros-robot-agent comuros-driver-sim comuros-world-sim comuros-fake-llm

mkdir -p "$OUT"
bin=build-release/bin
status=0
for bench in $BENCHES; do
  echo
  echo "== comuros bench $bench (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
  if [ "$bench" = scale ]; then
    for n in $ROBOTS; do
      "$bin/comuros" bench scale --robots "$n" --json "$OUT/bench-scale-$n.json" || status=1
    done
  else
    "$bin/comuros" bench "$bench" --json "$OUT/bench-$bench.json" || status=1
  fi
done
echo
echo "JSON in $OUT/ (docs/performance.md explains every field)"
exit "$status"
