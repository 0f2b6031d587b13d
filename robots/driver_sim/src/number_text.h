// Number and point formatting and result values shared by the simulated driver's primitives.
#pragma once

#include <cstdio>
#include <string>

#include "comuros/driver_sim/args.h"

namespace comuros::driver_sim {

inline std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

inline std::string point_text(double x, double y) { return "(" + fmt(x) + ", " + fmt(y) + ")"; }

}  // namespace comuros::driver_sim
