// Giving freed heap pages back to the system. glibc keeps the pages of freed
// memory inside the heap (and in each thread's arena) mapped; a long-running
// service that allocates in bursts (planning contexts, JSON, DDS samples) then
// looks like it grows although its live data does not (docs/reliability.md,
// "Soak"). Service::wait_for_stop trims every heap_trim_period().
#pragma once

#include <chrono>

namespace comuros {

// COMUROS_HEAP_TRIM_S (seconds, default 60; 0 = never).
std::chrono::seconds heap_trim_period();

// malloc_trim(0): every arena's free pages are returned.
void trim_heap();

}  // namespace comuros
