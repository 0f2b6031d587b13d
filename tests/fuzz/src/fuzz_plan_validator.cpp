// Fuzzes the plan validator as the task manager runs it on a model's JSON
// reply: read_plan (names, ids, DAG) and, when that accepts, verify_plan
// (capability, morphology, simulation against the symbolic model) in the
// canonical scenario's start situation. Input: "COMMAND\nREPLY".
#include <cstddef>
#include <cstdint>
#include <string>

#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/plan_reader.h"
#include "comuros/task_manager/plan_verifier.h"
#include "comuros/task_manager/planning_input.h"
#include "comuros/task_manager/prompt.h"
#include "fuzz_support.h"

namespace {

using namespace comuros;
using namespace comuros::task_manager;

struct Setup {
  PlanCheckInput check;
  nlohmann::json context;
};

const Setup& setup() {
  static const Setup built = [] {
    const scenario::Scenario& world = fuzz::hardware_experiment();
    Setup s;
    for (const auto& robot : world.robots) s.check.robots.insert(robot.name);
    s.check.existing_goals = {"g1"};
    s.check.existing_steps = {"s1"};
    Belief belief(world, true);
    s.context = planning_context(make_planning_input(world, belief, Mission(), nullptr, "", nlohmann::json::array()));
    return s;
  }();
  return built;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::CommandAndReply input =
      fuzz::split_command(std::string(reinterpret_cast<const char*>(data), size));
  const ReadPlan read = read_plan(input.reply, setup().check);
  if (read.problems.empty()) (void)verify_plan(read.plan, setup().context, input.command);
  (void)asks_to_repeat(input.command);
  return 0;
}
