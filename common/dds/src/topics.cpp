#include "comuros/dds/topics.h"

#include <algorithm>
#include <array>

#include "comuros/errors.h"
#include "comuros/text.h"

namespace comuros::topics {

namespace {

constexpr std::string_view kDriverPrefix = "comuros/driver/";
constexpr std::array<std::string_view, 6> kDriverLeaves{"goal", "feedback", "result", "cancel", "state", "agent"};

}  // namespace

DriverTopics driver_topics(const std::string& robot) {
  if (!text::topic_safe_name(robot)) {
    throw ConfigError("robot name '" + robot +
                      "' cannot name its driver topics (comuros/driver/<robot>/...): use letters, digits, '_' and '-' "
                      "only");
  }
  const std::string base = std::string(kDriverPrefix) + robot + "/";
  return DriverTopics{
      {base + "goal", QosOptions::command(64)},
      {base + "feedback", QosOptions::command(16)},
      {base + "result", QosOptions::command(64)},
      {base + "cancel", QosOptions::command(64)},
      {base + "state", QosOptions::state().with_deadline(kDriverStateDeadline)},
      {base + "agent", kRobotState.qos},
  };
}

std::string driver_topic_robot(const std::string& name) {
  if (name.rfind(kDriverPrefix, 0) != 0) return "";
  const std::string rest = name.substr(kDriverPrefix.size());
  const auto slash = rest.find('/');
  if (slash == std::string::npos) return "";
  const std::string robot = rest.substr(0, slash);
  const std::string leaf = rest.substr(slash + 1);
  if (!text::topic_safe_name(robot)) return "";
  return std::find(kDriverLeaves.begin(), kDriverLeaves.end(), leaf) != kDriverLeaves.end() ? robot : "";
}

}  // namespace comuros::topics
