// A topic is a name, a type and a QoS profile, declared once (topics.h) and
// used by every writer and reader of it.
#pragma once

#include <string>

#include "comuros/dds/qos.h"

namespace comuros::dds {

template <typename T>
struct TopicDef {
  std::string name;  // per-robot topics (topics::driver_topics) are named at run time
  QosOptions qos;
};

// Maps a generated type to its generated type support; specialised in types.h.
template <typename T>
struct TypeSupportFor;

}  // namespace comuros::dds
