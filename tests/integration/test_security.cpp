// DDS-Security end to end: identities made by deploy/security/make-identities.sh
// into a temporary directory, every service and robot process started with
// COMUROS_SECURITY_DIR (identity from its process name), the canonical mission
// driven by a secured observer (identity cli). Meanwhile a participant without
// security and one with a foreign self-signed CA try to read and write, and
// burger's agent identity tries to speak for waffle.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>

#include "comuros/dds/driver_topic_readers.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/process/process_group.h"
#include "comuros/task_manager/robot_identity.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kScript = std::string(COMUROS_SOURCE_DIR) + "/deploy/security/make-identities.sh";
const std::string kScenario = std::string(COMUROS_SOURCE_DIR) + "/scenarios/hardware_experiment/scenario.json";

int run_script(const std::vector<std::string>& args, std::string* output = nullptr) {
  std::string command = kScript;
  for (const auto& a : args) command += " '" + a + "'";
  command += " 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string text;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
  const int status = pclose(pipe);
  if (output != nullptr) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Everything one participant receives, counted per topic.
struct Tap {
  std::mutex mutex;
  std::map<std::string, int> counts;
  std::optional<Plan> plan;
  std::set<std::string> ready;
  std::set<std::string> classified_ids;
  std::set<std::string> driver_goal_robots;
  std::set<std::string> status_tasks;
  std::vector<std::string> chat;
  void count(const std::string& topic) {
    std::lock_guard<std::mutex> lock(mutex);
    ++counts[topic];
  }
  int of(const std::string& topic) {
    std::lock_guard<std::mutex> lock(mutex);
    return counts[topic];
  }
};

// Readers of the topics the brief names, on one participant.
struct Listener {
  Listener(dds::Participant& p, Tap& tap)
      : chat(p, topics::kChat, [&tap](const ChatMessage& m) {
          tap.count("chat");
          std::lock_guard<std::mutex> lock(tap.mutex);
          tap.chat.push_back(m.source() + ": " + m.text());
        }),
        plans(p, topics::kPlan, [&tap](const Plan& plan) {
          tap.count("plan");
          std::lock_guard<std::mutex> lock(tap.mutex);
          if (!tap.plan || plan.revision() >= tap.plan->revision()) tap.plan = plan;
        }),
        assignments(p, topics::kTaskAssignment,
                    [&tap](const TaskAssignment& a) {
                      // An outsider's own assignment writer matches its own reader: not a leak.
                      if (a.task_id().rfind("plain", 0) != 0 && a.task_id().rfind("foreign", 0) != 0)
                        tap.count("task_assignment");
                    }),
        statuses(p, topics::kTaskStatus, [&tap](const TaskStatus& s) {
          tap.count("task_status");
          std::lock_guard<std::mutex> lock(tap.mutex);
          tap.status_tasks.insert(s.task_id());
        }),
        robots(p, topics::kRobotState, [&tap](const RobotState&) { tap.count("robot_state"); }) {}
  dds::Reader<ChatMessage> chat;
  dds::Reader<Plan> plans;
  dds::Reader<TaskAssignment> assignments;
  dds::Reader<TaskStatus> statuses;
  dds::Reader<RobotState> robots;
};

// The writes an intruder tries: a command, an assignment for burger, a raw event.
struct Intruder {
  // `assigner` writes the assignments: a foreign identity needs one whose own
  // (foreign-signed) permissions allow it, or Fast DDS refuses the writer locally.
  Intruder(dds::Participant& p, dds::Participant& assigner)
      : commands(p, topics::kUserCommand), assignments(assigner, topics::kTaskAssignment), events(p, topics::kRawEvent) {}
  void attack(const std::string& tag) {
    UserCommand command;
    command.id(tag + "-cmd");
    command.kind(COMMAND_SAY);
    command.source("user");
    command.text("burger go to the bottle");
    (void)commands.write(command);  // the write itself succeeds locally; nobody secured may receive it
    TaskAssignment assignment;
    assignment.assignment_id(tag + "-assignment");
    assignment.task_id(tag + "-task");
    assignment.robot("burger");
    assignment.kind(STEP_TASK);
    assignment.text("go to (3, 2)");
    (void)assignments.write(assignment);
    RawEvent event;
    event.id(tag + "-event");
    event.source("burger");
    event.text("the green object fell off the robot dog");
    (void)events.write(event);
  }
  // Secured services never match: only the outsider's own assignment reader does.
  std::string matched() const {
    return std::to_string(commands.matched_readers()) + "/" + std::to_string(assignments.matched_readers()) + "/" +
           std::to_string(events.matched_readers());
  }
  dds::Writer<UserCommand> commands;
  dds::Writer<TaskAssignment> assignments;
  dds::Writer<RawEvent> events;
};

bool goal_done(Tap& tap, const std::string& origin) {
  std::lock_guard<std::mutex> lock(tap.mutex);
  if (!tap.plan) return false;
  for (const PlanGoal& g : tap.plan->goals())
    if (g.origin() == origin) return g.state() == TASK_COMPLETED;
  return false;
}
bool any_goal_from(Tap& tap, const std::string& origin) {
  std::lock_guard<std::mutex> lock(tap.mutex);
  if (!tap.plan) return false;
  for (const PlanGoal& g : tap.plan->goals())
    if (g.origin() == origin) return true;
  return false;
}

class Security : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::temp_directory_path() / ("comuros-security-" + std::to_string(getpid()));
    fs::remove_all(work_);
    std::string out;
    ASSERT_EQ(run_script({(work_ / "ids").string(), "--scenario", kScenario}, &out), 0) << out;
    // A second run of the same script elsewhere makes a different CA: a
    // well-formed identity this system never trusted.
    ASSERT_EQ(run_script({(work_ / "foreign").string(), "--scenario", kScenario}, &out), 0) << out;
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(work_);
  }
  dds::ParticipantOptions secured(const testing::Isolation& isolation, const std::string& identity,
                                  const fs::path& dir) {
    auto options = testing::participant_options(isolation, identity + "-observer");
    options.security_dir = dir.string();
    options.identity = identity;
    return options;
  }
  fs::path work_;
};

TEST_F(Security, ScriptIsIdempotentAndRejectsBadInput) {
  const std::string cert = read_file(work_ / "ids" / "agent.waffle" / "cert.pem");
  std::string out;
  ASSERT_EQ(run_script({(work_ / "ids").string(), "--scenario", kScenario}, &out), 0) << out;
  EXPECT_EQ(read_file(work_ / "ids" / "agent.waffle" / "cert.pem"), cert) << "a second run must keep existing identities";
  EXPECT_NE(run_script({(work_ / "x").string(), "--scenario", "/nonexistent.json"}, &out), 0);
  EXPECT_NE(out.find("/nonexistent.json"), std::string::npos) << out;
  EXPECT_NE(run_script({}, &out), 0);
  EXPECT_NE(out.find("missing OUT_DIR"), std::string::npos) << out;
  for (const char* id : {"task-manager", "llm-gateway", "event-classifier", "world-sim", "chat", "cli", "agent.robot_dog",
                         "driver.robot_dog", "agent.waffle", "driver.waffle", "agent.burger", "driver.burger"}) {
    for (const char* file : {"cert.pem", "key.pem", "permissions.p7s", "governance.p7s"})
      EXPECT_TRUE(fs::is_regular_file(work_ / "ids" / id / file)) << id << "/" << file;
  }
  // The driver topics are per robot: an agent and a driver are granted their own robot's only.
  for (const char* id : {"agent.waffle", "driver.waffle"}) {
    const std::string permissions = read_file(work_ / "ids" / id / "permissions.xml");
    EXPECT_NE(permissions.find("<topic>comuros/driver/waffle/goal</topic>"), std::string::npos) << id;
    EXPECT_NE(permissions.find("<topic>comuros/driver/waffle/agent</topic>"), std::string::npos) << id;
    EXPECT_EQ(permissions.find("comuros/driver/burger/"), std::string::npos) << id << " may use burger's driver";
  }
}

TEST_F(Security, MissingIdentityIsAClearConfigError) {
  const auto isolation = testing::make_isolation();
  auto options = secured(isolation, "no-such-identity", work_ / "ids");
  try {
    dds::Participant participant(options);
    FAIL() << "a participant without its identity files must not start";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-identity"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("make-identities.sh"), std::string::npos) << e.what();
  }
}

TEST_F(Security, WriterGuidCarriesTheAuthenticatedSubject) {
  // The task manager's robot check relies on PKI-DH deriving the GUID prefix
  // from the certificate subject: verify against a real secured participant.
  const auto isolation = testing::make_isolation();
  dds::Participant waffle(secured(isolation, "agent.waffle", work_ / "ids"));
  task_manager::GuidPrefixBytes prefix{};
  const auto& value = waffle.native().guid().guidPrefix.value;
  std::copy(std::begin(value), std::end(value), prefix.begin());
  const auto identities = task_manager::RobotIdentities::load(work_ / "ids", {"waffle", "burger"});
  EXPECT_TRUE(identities.may_speak_for(prefix, "waffle"));
  EXPECT_FALSE(identities.may_speak_for(prefix, "burger"));
  EXPECT_FALSE(identities.may_speak_for(prefix, "robot_dog")) << "not a robot of the scenario";
  EXPECT_TRUE(task_manager::RobotIdentities().may_speak_for(prefix, "burger")) << "security off: no check";
}

TEST_F(Security, MissionRunsSecuredAndOutsidersCanNeitherReadNorWrite) {
  const auto isolation = testing::make_isolation();
  const fs::path ids = work_ / "ids";
  dds::Participant observer(secured(isolation, "cli", ids));
  Tap seen;
  Listener listen(observer, seen);
  dds::Reader<ServiceStatus> services(observer, topics::kServiceStatus, [&](const ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (s.state() == "ready") seen.ready.insert(s.name());
  });
  dds::Reader<ClassifiedEvent> classified(observer, topics::kClassifiedEvent, [&](const ClassifiedEvent& e) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.classified_ids.insert(e.id());
  });
  dds::DriverTopicReaders<DriverGoal> goals(observer, {"robot_dog", "waffle", "burger"}, &topics::DriverTopics::goal,
                                            [&](const DriverGoal& g) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.driver_goal_robots.insert(g.robot() + ":" + g.goal_id());
  });
  dds::Writer<UserCommand> commands(observer, topics::kUserCommand);

  const fs::path bin(COMUROS_BIN_DIR);
  const std::map<std::string, std::string> env{{"COMUROS_DOMAIN", std::to_string(isolation.domain_id)},
                                               {"COMUROS_PARTITION", isolation.partition},
                                               {"COMUROS_HOME", COMUROS_SOURCE_DIR},
                                               {"COMUROS_SECURITY_DIR", ids.string()}};
  process::ProcessGroup group(work_ / "logs");
  std::vector<process::ChildSpec> specs{
      {"world-sim", bin / "comuros-world-sim", {"--scenario", kScenario}, env},
      {"llm-gateway", bin / "comuros-llm-gateway", {}, env},
      {"event-classifier", bin / "comuros-event-classifier", {"--scenario", kScenario}, env},
      {"task-manager", bin / "comuros-task-manager", {"--scenario", kScenario, "--journal", (work_ / "tm.journal").string()}, env}};
  for (const char* robot : {"robot_dog", "waffle", "burger"}) {
    specs.push_back({std::string("driver-sim-") + robot, bin / "comuros-driver-sim", {"--scenario", kScenario, "--robot", robot}, env});
    specs.push_back({std::string("robot-agent-") + robot, bin / "comuros-robot-agent", {"--scenario", kScenario, "--robot", robot}, env});
  }
  for (const auto& spec : specs) ASSERT_TRUE(group.start(spec)) << spec.name;
  const auto dump = [&] {
    std::string out = "logs in " + (work_ / "logs").string() + "\nchat:\n";
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const auto& line : seen.chat) out += "  " + line + "\n";
    out += "ready:";
    for (const auto& r : seen.ready) out += " " + r;
    return out + "\n";
  };
  ASSERT_TRUE(testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    return seen.ready.size() >= 10;
  }, 90s)) << "the secured system did not come up\n" << dump();
  ASSERT_TRUE(commands.wait_for_readers(1, 10s));

  // Outsiders: no security at all, and a valid-looking identity from another CA;
  // and burger's own agent identity, speaking for waffle. Made once the system
  // is up, so that what they must not see is sent after they exist.
  dds::Participant plain(testing::participant_options(isolation, "plain-intruder"));
  Tap plain_seen;
  Listener plain_listen(plain, plain_seen);
  Intruder plain_writes(plain, plain);
  dds::Participant foreign(secured(isolation, "cli", work_ / "foreign"));
  Tap foreign_seen;
  Listener foreign_listen(foreign, foreign_seen);
  dds::Participant foreign_tm(secured(isolation, "task-manager", work_ / "foreign"));
  Intruder foreign_writes(foreign, foreign_tm);
  dds::Participant impostor(secured(isolation, "agent.burger", ids));
  dds::Writer<RobotState> fake_state(impostor, topics::kRobotState);
  ASSERT_TRUE(fake_state.wait_for_readers(1, 20s)) << "the task manager's robot_state reader never matched the impostor";

  // Before the mission, and again while it runs: outsiders write.
  plain_writes.attack("plain");
  foreign_writes.attack("foreign");
  auto say = [&](const std::string& id, const std::string& text) {
    UserCommand command;
    command.id(id);
    command.kind(COMMAND_SAY);
    command.source("user");
    command.text(text);
    ASSERT_TRUE(commands.write(command));
  };
  say("cmd-1", "waffle go to the bottle");
  say("cmd-2", "robot_dog carry the green object on your back to (4, 0)");
  std::this_thread::sleep_for(2s);
  // Waffle has work now: were this accepted, the task manager would take
  // waffle for unavailable and replan its work ("Robot waffle reports ...").
  RobotState lie;
  lie.robot("waffle");
  lie.type("diff_drive_arm");
  lie.mode("offline");
  ASSERT_TRUE(fake_state.write(lie));
  plain_writes.attack("plain2");
  foreign_writes.attack("foreign2");
  const bool completed = testing::eventually([&] { return goal_done(seen, "cmd-1") && goal_done(seen, "cmd-2"); }, 120s);
  group.stop();
  ASSERT_TRUE(completed) << "the secured mission did not complete\n" << dump();

  // The secured observer saw the mission...
  EXPECT_GT(seen.of("chat"), 0);
  EXPECT_GT(seen.of("plan"), 0);
  EXPECT_GT(seen.of("task_assignment"), 0);
  // ...the outsiders saw nothing of it, and nobody secured matched their writers.
  for (Tap* tap : {&plain_seen, &foreign_seen}) {
    for (const char* topic : {"chat", "plan", "task_assignment", "task_status", "robot_state"})
      EXPECT_EQ(tap->of(topic), 0) << (tap == &plain_seen ? "unsecured" : "foreign") << " participant read " << topic;
  }
  EXPECT_EQ(plain_writes.matched(), "0/1/0") << "matched readers of command/assignment/event";
  EXPECT_EQ(foreign_writes.matched(), "0/1/0") << "matched readers of command/assignment/event";
  for (const std::string tag : {"plain", "plain2", "foreign", "foreign2"}) {
    EXPECT_FALSE(any_goal_from(seen, tag + "-cmd")) << tag << "'s command was planned";
    std::lock_guard<std::mutex> lock(seen.mutex);
    EXPECT_EQ(seen.classified_ids.count(tag + "-event"), 0u) << tag << "'s raw event was classified";
    EXPECT_EQ(seen.status_tasks.count(tag + "-task"), 0u) << tag << "'s assignment was executed by burger";
  }
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const auto& goal : seen.driver_goal_robots) EXPECT_NE(goal.rfind("burger:", 0), 0u) << "burger never moves: " << goal;
  }
  // The task manager dropped burger's agent speaking for waffle, and only that.
  const std::string tm_log = read_file(work_ / "logs" / "task-manager.log");
  EXPECT_NE(tm_log.find("dropping robot_state about robot 'waffle'"), std::string::npos) << tm_log;
  EXPECT_EQ(tm_log.find("about robot 'burger'"), std::string::npos) << tm_log;
  EXPECT_EQ(tm_log.find("about robot 'robot_dog'"), std::string::npos) << tm_log;
  std::lock_guard<std::mutex> lock(seen.mutex);
  for (const auto& line : seen.chat) EXPECT_EQ(line.find("Robot waffle reports it is not available"), std::string::npos) << line;
}

}  // namespace
}  // namespace comuros
