// Durability of the task manager: the canonical mission as separate processes,
// the task manager killed with SIGKILL in the middle of the recovery plan and
// started again on the same journal. The mission must still complete, and no
// step may run twice: every (step, robot) gets one assignment id, and each
// robot's driver sees exactly the primitive calls of an uninterrupted run.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "comuros/dds/driver_topic_readers.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/process/process_group.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct Observed {
  std::mutex mutex;
  std::map<std::string, std::set<std::string>> assignment_ids;  // "step/robot" -> ids seen
  std::map<std::string, std::vector<std::string>> driver_calls;  // robot -> primitives, in order
  std::set<std::string> goal_ids;
  std::vector<std::string> assignments;  // "robot: text", in order
  std::optional<Plan> plan;
  std::set<std::string> ready;
  std::vector<std::string> chat;  // "source: text", in order
  bool recovered_said = false;

  std::string dump() {
    std::lock_guard<std::mutex> lock(mutex);
    std::string out = "assignments:\n";
    for (const auto& a : assignments) out += "  " + a + "\n";
    for (const auto& [robot, calls] : driver_calls) {
      out += robot + ":";
      for (const auto& c : calls) out += " " + c;
      out += "\n";
    }
    if (plan) {
      for (const auto& g : plan->goals()) out += "goal " + g.id() + " state " + std::to_string(g.state()) + "\n";
      for (const auto& s : plan->steps()) out += "step " + s.id() + " " + s.task() + " state " + std::to_string(s.state()) + "\n";
    }
    out += "chat:\n";
    for (const auto& line : chat) out += "  " + line + "\n";
    return out;
  }
};

bool goal_of(Observed& seen, const std::string& origin, TaskState at_least_started) {
  std::lock_guard<std::mutex> lock(seen.mutex);
  if (!seen.plan) return false;
  for (const PlanGoal& g : seen.plan->goals()) {
    if (g.origin() != origin) continue;
    if (at_least_started == TASK_IN_PROGRESS) return g.state() == TASK_IN_PROGRESS || g.state() == TASK_COMPLETED;
    return g.state() == at_least_started;
  }
  return false;
}

TEST(TaskManagerRestart, KilledMidMissionResumesFromItsJournalWithoutRepeatingSteps) {
  const auto isolation = testing::make_isolation();
  dds::Participant participant(testing::participant_options(isolation, "restart-observer"));
  Observed seen;
  dds::Reader<TaskAssignment> assignments(participant, topics::kTaskAssignment, [&](const TaskAssignment& a) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.assignment_ids[a.task_id() + "/" + a.robot()].insert(a.assignment_id());
    seen.assignments.push_back(a.robot() + ": " + a.text() + " (" + a.assignment_id() + ")");
  });
  dds::DriverTopicReaders<DriverGoal> goals(participant, {"robot_dog", "waffle", "burger"}, &topics::DriverTopics::goal,
                                            [&](const DriverGoal& g) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (seen.goal_ids.insert(g.goal_id()).second) seen.driver_calls[g.robot()].push_back(g.primitive());
  });
  dds::Reader<Plan> plans(participant, topics::kPlan, [&](const Plan& p) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (!seen.plan || p.revision() >= seen.plan->revision()) seen.plan = p;
  });
  dds::Reader<ServiceStatus> services(participant, topics::kServiceStatus, [&](const ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (s.state() == "ready") seen.ready.insert(s.name() + "/" + std::to_string(s.pid()));
  });
  dds::Reader<ChatMessage> chat(participant, topics::kChat, [&](const ChatMessage& m) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.chat.push_back(m.source() + ": " + m.text());
    if (m.text().find("recovered the mission from my journal") != std::string::npos) seen.recovered_said = true;
  });
  dds::Writer<UserCommand> commands(participant, topics::kUserCommand);

  const fs::path work = fs::temp_directory_path() / ("comuros-restart-" + std::to_string(getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path bin(COMUROS_BIN_DIR);
  const std::string scenario = std::string(COMUROS_SOURCE_DIR) + "/scenarios/hardware_experiment/scenario.json";
  const std::map<std::string, std::string> env{{"COMUROS_DOMAIN", std::to_string(isolation.domain_id)},
                                               {"COMUROS_PARTITION", isolation.partition},
                                               {"COMUROS_HOME", COMUROS_SOURCE_DIR}};
  const process::ChildSpec task_manager{"task-manager", bin / "comuros-task-manager",
                                        {"--scenario", scenario, "--journal", (work / "tm.journal").string()}, env};
  process::ProcessGroup group(work / "logs");
  std::vector<process::ChildSpec> specs{
      {"world-sim", bin / "comuros-world-sim", {"--scenario", scenario}, env},
      {"llm-gateway", bin / "comuros-llm-gateway", {}, env},
      {"event-classifier", bin / "comuros-event-classifier", {"--scenario", scenario}, env}};
  for (const char* robot : {"robot_dog", "waffle", "burger"}) {
    specs.push_back({std::string("driver-sim-") + robot, bin / "comuros-driver-sim", {"--scenario", scenario, "--robot", robot}, env});
    specs.push_back({std::string("robot-agent-") + robot, bin / "comuros-robot-agent", {"--scenario", scenario, "--robot", robot}, env});
  }
  for (const auto& spec : specs) ASSERT_TRUE(group.start(spec)) << spec.name;
  auto first = group.start(task_manager);
  ASSERT_TRUE(first) << first.error().message;
  ASSERT_TRUE(testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    return seen.ready.size() >= 10;
  }, 60s)) << "the system did not come up";
  ASSERT_TRUE(commands.wait_for_readers(1, 10s));

  auto say = [&](const std::string& id, const std::string& text) {
    UserCommand command;
    command.id(id);
    command.kind(COMMAND_SAY);
    command.source("user");
    command.text(text);
    ASSERT_TRUE(commands.write(command));
  };
  say("cmd-1", "waffle go to the bottle");
  ASSERT_TRUE(testing::eventually([&] { return goal_of(seen, "cmd-1", TASK_IN_PROGRESS); }, 30s)) << seen.dump();
  say("cmd-2", "robot_dog carry the green object on your back to (4, 0)");
  ASSERT_TRUE(testing::eventually([&] { return goal_of(seen, "cmd-2", TASK_IN_PROGRESS); }, 30s)) << seen.dump();

  // The recovery plan has started when the dog is told to sit: kill the task manager there.
  ASSERT_TRUE(testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const auto& a : seen.assignments)
      if (a.rfind("robot_dog: sit", 0) == 0) return true;
    return false;
  }, 60s)) << "no recovery plan\n" << seen.dump();
  ASSERT_EQ(kill(first->pid, SIGKILL), 0);
  ASSERT_TRUE(testing::eventually([&] {
    for (const auto& [name, status] : group.reap())
      if (name == "task-manager") return true;
    return false;
  }, 10s));
  std::this_thread::sleep_for(500ms);
  process::ChildSpec again = task_manager;
  again.name = "task-manager-restarted";
  auto second = group.start(again);
  ASSERT_TRUE(second) << second.error().message;

  const bool completed = testing::eventually([&] {
    return goal_of(seen, "cmd-1", TASK_COMPLETED) && goal_of(seen, "cmd-2", TASK_COMPLETED);
  }, 90s);
  group.stop();
  ASSERT_TRUE(completed) << "the mission did not complete after the restart\n" << seen.dump();

  std::lock_guard<std::mutex> lock(seen.mutex);
  EXPECT_TRUE(seen.recovered_said) << "the restarted task manager says it recovered the mission";
  for (const auto& [key, ids] : seen.assignment_ids) EXPECT_EQ(ids.size(), 1u) << key << " got several assignment ids";
  const std::vector<std::string> dog{"carry_to", "sit", "stand", "carry_to"};
  const std::vector<std::string> waffle{"go_to", "go_to", "pick", "go_to", "place_on", "go_to"};
  EXPECT_EQ(seen.driver_calls["robot_dog"], dog) << seen.dump();
  EXPECT_EQ(seen.driver_calls["waffle"], waffle) << seen.dump();
  EXPECT_TRUE(seen.driver_calls["burger"].empty()) << seen.dump();
  std::error_code ignored;
  fs::remove_all(work, ignored);
}

}  // namespace
}  // namespace comuros
