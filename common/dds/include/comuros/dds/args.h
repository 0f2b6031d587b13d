// Building the typed arguments (Arg) of driver goals and results, for every driver.
#pragma once

#include <string>

#include "comuros/dds/types.h"

namespace comuros::dds {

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

}  // namespace comuros::dds
