// Number and point formatting and result values shared by the simulated driver's primitives.
#pragma once

#include <cstdio>
#include <string>

#include "comuros/dds/types.h"

namespace comuros::driver_sim {

inline std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

inline std::string point_text(double x, double y) { return "(" + fmt(x) + ", " + fmt(y) + ")"; }

// Result values of primitives.
inline Arg point_arg(const std::string& name, double x, double y) {
  Arg a;
  a.name(name);
  a.kind(ARG_POINT);
  a.x(x);
  a.y(y);
  return a;
}
inline Arg number_arg(const std::string& name, double v) {
  Arg a;
  a.name(name);
  a.kind(ARG_NUMBER);
  a.number(v);
  return a;
}
inline Arg string_arg(const std::string& name, const std::string& v) {
  Arg a;
  a.name(name);
  a.kind(ARG_STRING);
  a.text(v);
  return a;
}

}  // namespace comuros::driver_sim
