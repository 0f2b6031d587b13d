// deploy/compose.yaml, read the way `comuros launch` reads it: every process
// of the hardware_experiment system is there, with the right executable and
// arguments, configured from the environment and holding no secret.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "comuros/launch/compose.h"
#include "comuros/launch/program.h"
#include "comuros/scenario/scenario.h"

namespace comuros::launch {
namespace {

const std::filesystem::path kFile = std::filesystem::path(COMUROS_SOURCE_DIR) / "deploy" / "compose.yaml";

ComposeProject load(std::map<std::string, std::string> variables = {}) {
  auto project = load_compose(kFile, Variables::fixed(std::move(variables)));
  EXPECT_TRUE(project) << project.error().message;
  return project ? *project : ComposeProject{};
}

bool has_argument_pair(const ServiceSpec& spec, const std::string& option, const std::string& value) {
  for (size_t i = 1; i + 1 < spec.command.size(); ++i) {
    if (spec.command[i] == option && spec.command[i + 1] == value) return true;
  }
  return false;
}

TEST(DeployCompose, OneAgentAndOneDriverPerRobotOfTheScenario) {
  const ComposeProject project = load();
  auto scenario = scenario::load("hardware_experiment");
  ASSERT_TRUE(scenario) << scenario.error().message;
  ASSERT_FALSE(scenario->robots.empty());
  for (const scenario::RobotSpec& robot : scenario->robots) {
    const ServiceSpec* driver = project.find("driver-" + robot.name);
    const ServiceSpec* agent = project.find("agent-" + robot.name);
    ASSERT_NE(driver, nullptr) << robot.name;
    ASSERT_NE(agent, nullptr) << robot.name;
    EXPECT_EQ(driver->command.front(), "comuros-driver-sim");
    EXPECT_EQ(agent->command.front(), "comuros-robot-agent");
    EXPECT_TRUE(has_argument_pair(*driver, "--robot", robot.name));
    EXPECT_TRUE(has_argument_pair(*agent, "--robot", robot.name));
    EXPECT_TRUE(std::any_of(agent->depends_on.begin(), agent->depends_on.end(),
                            [&](const Dependency& d) { return d.service == "driver-" + robot.name; }));
  }
  const size_t robot_services = std::count_if(project.services.begin(), project.services.end(), [](const ServiceSpec& s) {
    return s.name.rfind("agent-", 0) == 0 || s.name.rfind("driver-", 0) == 0;
  });
  EXPECT_EQ(robot_services, 2 * scenario->robots.size()) << "no robot that the scenario does not have";
}

TEST(DeployCompose, EveryCommandIsAnExecutableOfThisBuild) {
  const ComposeProject project = load();
  std::set<std::string> programs;
  for (const ServiceSpec& spec : project.services) {
    programs.insert(spec.command.front());
    auto resolved = resolve_program(spec.command.front(), COMUROS_BIN_DIR);
    ASSERT_TRUE(resolved) << spec.name << ": " << resolved.error().message;
    EXPECT_EQ(resolved->parent_path(), std::filesystem::path(COMUROS_BIN_DIR)) << spec.name;
  }
  for (const char* central : {"comuros-world-sim", "comuros-llm-gateway", "comuros-event-classifier",
                              "comuros-task-manager", "comuros-chat"}) {
    EXPECT_EQ(programs.count(central), 1u) << central;
  }
}

TEST(DeployCompose, DdsSettingsComeFromTheEnvironmentWithDefaults) {
  const ComposeProject defaults = load();
  const ComposeProject lab = load({{"COMUROS_DOMAIN", "7"}, {"COMUROS_PARTITION", "lab"}, {"COMUROS_SCENARIO", "other"},
                                   {"COMUROS_STATE_DIR", "/state"}});
  for (const ServiceSpec& spec : defaults.services) {
    EXPECT_EQ(spec.environment.at("COMUROS_DOMAIN"), "0") << spec.name;
    EXPECT_EQ(spec.environment.at("COMUROS_PARTITION"), "") << spec.name;
    EXPECT_NE(spec.restart.mode, RestartMode::kNo) << spec.name << " must come back after a crash";
  }
  for (const ServiceSpec& spec : lab.services) {
    EXPECT_EQ(spec.environment.at("COMUROS_DOMAIN"), "7") << spec.name;
    EXPECT_EQ(spec.environment.at("COMUROS_PARTITION"), "lab") << spec.name;
  }
  EXPECT_TRUE(has_argument_pair(*lab.find("world-sim"), "--scenario", "other"));
  EXPECT_TRUE(has_argument_pair(*lab.find("task-manager"), "--journal", "/state/task-manager-lab.journal"));
  EXPECT_TRUE(has_argument_pair(*lab.find("world-sim"), "--snapshot", "/state/world-lab.snapshot"))
      << "a restarted world continues from its snapshot";
  EXPECT_TRUE(has_argument_pair(*lab.find("task-manager"), "--watchdog", "60"));
  EXPECT_TRUE(defaults.warnings.empty()) << "every variable has a default: " << defaults.warnings.front();
}

TEST(DeployCompose, ApiKeysOnlyFromTheCallersEnvironment) {
  const ComposeProject without = load();
  for (const char* key : {"OPENAI_API_KEY", "XAI_API_KEY", "DEEPSEEK_API_KEY"}) {
    for (const ServiceSpec& spec : without.services) EXPECT_EQ(spec.environment.count(key), 0u) << spec.name << " " << key;
  }
  const ComposeProject with = load({{"XAI_API_KEY", "xai-secret"}});
  EXPECT_EQ(with.find("llm-gateway")->environment.at("XAI_API_KEY"), "xai-secret");
  EXPECT_EQ(with.find("task-manager")->environment.count("XAI_API_KEY"), 0u) << "only the gateway gets keys";
}

TEST(DeployCompose, ThePublicChatNeedsItsProfileAndReadsTheTokenFromTheSecretsDir) {
  const ComposeProject project = load({{"COMUROS_SECRETS_DIR", "/my/secrets"}});
  const ServiceSpec* chat = project.find("chat-public");
  ASSERT_NE(chat, nullptr);
  EXPECT_EQ(chat->profiles, (std::vector<std::string>{"public"}));
  EXPECT_TRUE(has_argument_pair(*chat, "--token-file", "/my/secrets/chat_token"));
  EXPECT_TRUE(project.find("chat")->profiles.empty());
}

}  // namespace
}  // namespace comuros::launch
