#!/bin/bash
# Per-thread idle wake-ups of running processes, with what each thread is.
# usage: tools/perf/thread-wakeups.sh SECONDS PID...
# For every thread: context switches per second (voluntary + involuntary) and
# CPU ticks (1/100 s) over SECONDS, its wait channel, and (with --bt, gdb
# attached once after the count) the innermost frames that name its loop.
# docs/performance.md, "Idle wake-ups, session 7", was made with it.
set -euo pipefail
bt=0
if [[ "${1:-}" == "--bt" ]]; then bt=1; shift; fi
if [[ $# -lt 2 ]]; then echo "usage: $0 [--bt] SECONDS PID..." >&2; exit 2; fi
seconds=$1; shift
snap() {
  for p in "$@"; do
    for t in /proc/"$p"/task/*; do
      tid=${t##*/}
      cs=$(awk '/^voluntary_ctxt/{v=$2}/^nonvoluntary/{n=$2}END{print v+n}' "$t/status" 2>/dev/null || echo 0)
      ticks=$(awk '{print $14+$15}' "$t/stat" 2>/dev/null || echo 0)
      echo "$p $tid $cs $ticks"
    done
  done
}
before=$(mktemp); after=$(mktemp); trap 'rm -f "$before" "$after"' EXIT
snap "$@" | sort > "$before"; sleep "$seconds"; snap "$@" | sort > "$after"
printf "%-7s %-7s %9s %5s  %-24s %s\n" pid tid wakeups/s ticks wchan loop
join -j1 <(awk '{print $1":"$2, $3, $4}' "$before" | sort) <(awk '{print $1":"$2, $3, $4}' "$after" | sort) |
  while read -r key cs1 tk1 cs2 tk2; do
    pid=${key%%:*}; tid=${key##*:}
    rate=$(awk -v a="$cs1" -v b="$cs2" -v s="$seconds" 'BEGIN{printf "%.1f", (b-a)/s}')
    wchan=$(cat /proc/"$pid"/task/"$tid"/wchan 2>/dev/null || echo "?")
    echo "$pid $tid $rate $((tk2 - tk1)) $wchan"
  done > "$before.rows"
declare -A loop
if [[ $bt -eq 1 ]]; then
  for p in "$@"; do
    # "Thread N (Thread 0x... (LWP TID) ...)" then frames; keep the first
    # frame outside libc/pthread (the loop that waits) per thread.
    while read -r tid name; do loop["$p:$tid"]=$name; done < <(
      gdb -p "$p" -batch -ex "thread apply all bt 12" 2>/dev/null | awk '
        /^Thread [0-9]+ .*LWP [0-9]+/ { if (tid) print tid, (best ? best : "?"); match($0, /LWP [0-9]+/); tid = substr($0, RSTART + 4, RLENGTH - 4); best = ""; next }
        /^#[0-9]+ / && tid && !best {
          line = $0; sub(/^#[0-9]+ +(0x[0-9a-f]+ in )?/, "", line); fn = line; sub(/ \(.*/, "", fn)
          if (fn !~ /^(__|pthread_|syscall|futex|std::condition_variable|std::__condition|recv|epoll|poll|nanosleep|clock_nanosleep|std::this_thread|std::timed_mutex|std::mutex|eprosima::fastdds::dds::detail::|std::_|__GI)/) best = fn
        }
        END { if (tid) print tid, (best ? best : "?") }')
  done
fi
sort -k1,1n -k3,3nr "$before.rows" | while read -r pid tid rate ticks wchan; do
  printf "%-7s %-7s %9s %5s  %-24s %s\n" "$pid" "$tid" "$rate" "$ticks" "$wchan" "${loop[$pid:$tid]:-}"
done
awk '{w[$1]+=$3; t[$1]+=$4} END{for (p in w) printf "process %s: %.1f wakeups/s, %d ticks in '"$seconds"' s\n", p, w[p], t[p]}' "$before.rows" | sort
rm -f "$before.rows"
