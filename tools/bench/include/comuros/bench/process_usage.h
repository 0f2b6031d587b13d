// Memory and CPU of running processes, from /proc (Linux).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>

namespace comuros::bench {

// Resident set size (VmRSS) in kB; nullopt if the process is gone.
std::optional<std::uint64_t> rss_kb(pid_t pid);
// User + system CPU time consumed so far, in seconds; nullopt if the process is gone.
std::optional<double> cpu_seconds(pid_t pid);

}  // namespace comuros::bench
