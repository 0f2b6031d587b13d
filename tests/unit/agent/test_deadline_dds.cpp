// The program's wall-clock deadline also holds inside a long primitive: the
// DDS driver port cancels the goal at the driver (DriverCancel) and the run
// ends with the time limit, not FAILED by the primitive nor COMPLETED.
#include <gtest/gtest.h>

#include <map>
#include <mutex>

#include "comuros/agent/dds_agent.h"
#include "comuros/testing/isolation.h"
#include "fake_ports.h"

namespace comuros::agent {
namespace {

using namespace std::chrono_literals;

TEST(DeadlineOverDds, ALongPrimitivePastTheDeadlineIsCancelledAtTheDriver) {
  const auto isolation = comuros::testing::make_isolation();
  dds::Participant driver_side(comuros::testing::participant_options(isolation, "driver"));
  std::mutex mutex;
  std::map<std::string, dds::Replier<DriverGoal, DriverResult>::Reply> running;
  std::vector<DriverCancel> cancels;
  const topics::DriverTopics link = topics::driver_topics("waffle");
  dds::Replier<DriverGoal, DriverResult> driver(driver_side, link.goal, link.result,
                                                [&](const DriverGoal& goal, auto reply) {
                                                  std::lock_guard<std::mutex> lock(mutex);
                                                  running.emplace(goal.goal_id(), reply);  // never ends by itself
                                                });
  dds::Reader<DriverCancel> cancel_reader(driver_side, link.cancel, [&](const DriverCancel& cancel) {
    std::lock_guard<std::mutex> lock(mutex);
    cancels.push_back(cancel);
    if (auto found = running.find(cancel.goal_id()); found != running.end()) {
      DriverResult result;
      result.robot(cancel.robot());
      result.goal_id(cancel.goal_id());
      result.code(DRIVER_CANCELLED);
      result.message("cancelled: " + cancel.reason());
      found->second(result);
      running.erase(found);
    }
  });

  dds::Participant agent_side(comuros::testing::participant_options(isolation, "agent"));
  DdsDriverPort port(agent_side, "waffle", link, DdsAgentOptions{});
  SandboxLimits limits;
  limits.wall_timeout = 1500ms;  // room for discovery before the call starts
  ProgramRunner runner("waffle", testing::arm_primitives(), port, limits);
  std::atomic<bool> cancel{false};
  const auto started = std::chrono::steady_clock::now();
  RunOutcome outcome = runner.run("go_to({40, 0})\npick('bottle')", cancel);
  EXPECT_LT(std::chrono::steady_clock::now() - started, 20s);  // does not hang until the driver timeout
  EXPECT_EQ(outcome.state, TASK_FAILED);
  EXPECT_EQ(outcome.run.status, RunStatus::kDeadline) << outcome.detail;
  EXPECT_NE(outcome.detail.find("during go_to({40, 0})"), std::string::npos) << outcome.detail;
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(cancels.size(), 1u);
  EXPECT_EQ(cancels[0].reason(), "program time limit exceeded");
  EXPECT_TRUE(running.empty());
}

}  // namespace
}  // namespace comuros::agent
