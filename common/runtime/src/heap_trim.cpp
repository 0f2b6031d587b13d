#include "comuros/heap_trim.h"

#include <malloc.h>

#include "comuros/env.h"

namespace comuros {

std::chrono::seconds heap_trim_period() {
  static const std::chrono::seconds period(env::integer("COMUROS_HEAP_TRIM_S", 60, 0, 86400));
  return period;
}

void trim_heap() { malloc_trim(0); }

}  // namespace comuros
