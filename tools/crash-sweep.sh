#!/usr/bin/env bash
# Crash sweep: runs one crash test (tests/integration/test_crash.cpp) RUNS times,
# each with a fresh random kill moment (or the moments of seeds SEED, SEED+1, ...),
# and prints each run's figures and a summary.
#
#   tools/crash-sweep.sh PROCESS [RUNS] [SEED]
#   PROCESS: task-manager | gateway | classifier | driver | agent | world
#   e.g. tools/crash-sweep.sh driver 10 42
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
bin="${COMUROS_BUILD_DIR:-$here/build}/bin/test_crash"
process="${1:?usage: tools/crash-sweep.sh task-manager|gateway|classifier|driver|agent|world [RUNS] [SEED]}"
runs="${2:-10}"
seed="${3:-}"
case "$process" in
  task-manager) filter='Crash.TaskManager*' ;;
  gateway) filter='Crash.Gateway*' ;;
  classifier) filter='Crash.EventClassifier*' ;;
  driver) filter='Crash.Driver*' ;;
  agent) filter='Crash.RobotAgent*' ;;
  world) filter='Crash.WorldSim*' ;;
  *) echo "unknown process '$process' (task-manager, gateway, classifier, driver, agent, world)" >&2; exit 2 ;;
esac
[[ -x "$bin" ]] || { echo "$bin not found: build the target test_crash first" >&2; exit 2; }
passed=0
for ((i = 0; i < runs; i++)); do
  if [[ -n "$seed" ]]; then export COMUROS_CRASH_SEED=$((seed + i)); fi
  if out="$("$bin" --gtest_filter="$filter" 2>&1)"; then passed=$((passed + 1)); result=pass; else result=FAIL; fi
  line="$(grep -m1 '\[crash\] figures:' <<<"$out" || echo "[crash] figures: (none: the test stopped before the kill)")"
  echo "run $((i + 1))/$runs $result ${line#\[crash\] figures: }"
  if [[ $result == FAIL ]]; then
    grep -E '\[crash\] (seed|logs kept)' <<<"$out" | sed 's/^/    /'
    grep -A4 'Failure$' <<<"$out" | grep -v '^[0-9]* ' | head -20 | sed 's/^/    /'
  fi
done
echo "$process: $passed of $runs runs passed"
[[ $passed -eq $runs ]]
