// Fuzzes the `comuros-text` plan parser (the original implementation's free
// text format) and, when it reads a plan, the verifier after it, as the task
// manager runs them. Input: "COMMAND\nREPLY".
#include <cstddef>
#include <cstdint>
#include <string>

#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/plan_verifier.h"
#include "comuros/task_manager/planning_input.h"
#include "comuros/task_manager/prompt.h"
#include "comuros/task_manager/text_plan_reader.h"
#include "fuzz_support.h"

namespace {

using namespace comuros;
using namespace comuros::task_manager;

struct Setup {
  RobotNames names;
  nlohmann::json context;
};

const Setup& setup() {
  static const Setup built = [] {
    const scenario::Scenario& world = fuzz::hardware_experiment();
    std::vector<RobotNames::Robot> robots;
    for (const auto& robot : world.robots) robots.push_back({robot.name, robot.aliases});
    Belief belief(world, true);
    return Setup{RobotNames(robots),
                 planning_context(make_planning_input(world, belief, Mission(), nullptr, "", nlohmann::json::array()))};
  }();
  return built;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::CommandAndReply input =
      fuzz::split_command(std::string(reinterpret_cast<const char*>(data), size));
  const TextPlanInput text_input{setup().names, input.command, {{"robot_dog", "g1"}}, {"g1"}, {"s1"}};
  const ReadPlan read = read_text_plan(input.reply, text_input);
  if (read.problems.empty()) (void)verify_plan(read.plan, setup().context, input.command);
  return 0;
}
