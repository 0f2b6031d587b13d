// syscall(SYS_gettid) answered from a per-thread cache in every process that
// links comuros_dds (src/thread_id_cache.cpp says why: Debian's Fast DDS 2.9.1
// asks the kernel for the thread id in every assertion of its reliable readers).
#pragma once

namespace comuros::dds {

// True when libc's own `syscall` was found for every other system call.
// Participant calls it, which also links the cache into every DDS process.
bool thread_ids_cached();

}  // namespace comuros::dds
