// Number and point formatting and result values shared by the simulated driver's primitives.
#pragma once

#include <cstdio>
#include <string>

#include "comuros/dds/args.h"

namespace comuros::driver_sim {

using dds::number_arg;
using dds::point_arg;
using dds::string_arg;

inline std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

inline std::string point_text(double x, double y) { return "(" + fmt(x) + ", " + fmt(y) + ")"; }

}  // namespace comuros::driver_sim
