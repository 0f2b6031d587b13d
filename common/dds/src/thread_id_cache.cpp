// A cached answer to syscall(SYS_gettid), for Debian's Fast DDS 2.9.1.
//
// Why: Debian builds Fast DDS with assertions on, and WriterProxy asserts in
// every method that its reader's mutex is held by the calling thread, asking
// the kernel for the thread id each time (`syscall(__NR_gettid)`). A reader
// processes a GAP or HEARTBEAT one sequence number at a time, so a process
// made millions of these calls while a team discovered itself: 8.4 million
// of the 9.1 million system calls of a 50-robot start (93 %), a large part of
// the CPU of every agent and driver (docs/performance.md, "gettid").
//
// This definition of `syscall` in the executable takes precedence over
// libc's for every shared library (symbol interposition): SYS_gettid is
// answered from a per-thread cache; every other number goes to libc's
// `syscall` unchanged. A thread's id never changes, except in the child of a
// fork, whose only thread gets the cache cleared (pthread_atfork).
#include <dlfcn.h>
#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstdarg>

#include "comuros/dds/thread_id_cache.h"

namespace {

thread_local long cached_thread_id = 0;

using SyscallFunction = long (*)(long, ...);

// Found on first use, without a function-local static: its guard may itself
// wait with syscall(SYS_futex), which would come back here.
std::atomic<SyscallFunction> next_syscall{nullptr};

SyscallFunction libc_syscall() {
  SyscallFunction next = next_syscall.load(std::memory_order_acquire);
  if (next == nullptr) {
    next = reinterpret_cast<SyscallFunction>(dlsym(RTLD_NEXT, "syscall"));
    next_syscall.store(next, std::memory_order_release);
  }
  return next;
}

// The child of a fork is a new thread with the forking thread's cache.
const int fork_handler_registered = pthread_atfork(nullptr, nullptr, [] { cached_thread_id = 0; });

}  // namespace

extern "C" long syscall(long number, ...) {
  if (number == SYS_gettid) {
    if (cached_thread_id == 0) cached_thread_id = libc_syscall()(SYS_gettid);
    return cached_thread_id;
  }
  // A system call takes at most six arguments, passed as machine words; the
  // ones a call does not use are never read by the kernel.
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& value : a) value = va_arg(args, long);
  va_end(args);
  return libc_syscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}

namespace comuros::dds {

bool thread_ids_cached() { return fork_handler_registered == 0 && libc_syscall() != nullptr; }

}  // namespace comuros::dds
