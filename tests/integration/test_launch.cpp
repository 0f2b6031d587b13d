// `comuros launch deploy/compose.yaml`: the real compose file as local
// processes, on this test's own domain and partition. The canonical mission
// runs to completion through the CLI, a killed service comes back by its
// restart policy, and neither SIGINT nor a killed launcher leaves a process.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "comuros/dds/participant.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/ids.h"
#include "comuros/process/process_group.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const fs::path kCompose = fs::path(COMUROS_SOURCE_DIR) / "deploy" / "compose.yaml";

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Every "started NAME (pid N)" line of a launcher's output, in order.
std::vector<std::pair<std::string, pid_t>> started(const std::string& log) {
  static const std::regex line("comuros launch: started (\\S+) \\(pid (\\d+)\\)");
  std::vector<std::pair<std::string, pid_t>> out;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it) {
    out.emplace_back((*it)[1].str(), static_cast<pid_t>(std::stol((*it)[2].str())));
  }
  return out;
}

pid_t last_pid_of(const std::string& log, const std::string& service) {
  pid_t pid = -1;
  for (const auto& [name, p] : started(log)) {
    if (name == service) pid = p;
  }
  return pid;
}

// Processes (other than zombies) whose environment holds our partition: what a
// leak would look like, whoever its parent is now.
std::vector<pid_t> processes_of_partition(const std::string& partition) {
  std::vector<pid_t> found;
  const std::string needle = "COMUROS_PARTITION=" + partition;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(name));
    if (pid == getpid()) continue;
    const std::string stat = read(entry.path() / "stat");
    const size_t close = stat.rfind(')');
    if (close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z') continue;
    std::ifstream environ(entry.path() / "environ", std::ios::binary);
    std::string item;
    while (std::getline(environ, item, '\0')) {
      if (item == needle) {
        found.push_back(pid);
        break;
      }
    }
  }
  return found;
}

// The test's own view of comuros/services: which pid announced which state.
class ServiceWatch {
 public:
  explicit ServiceWatch(const testing::Isolation& isolation)
      : participant_(testing::participant_options(isolation, "test-launch")),
        reader_(participant_, topics::kServiceStatus, [this](const ServiceStatus& status) {
          std::lock_guard<std::mutex> lock(mutex_);
          ready_[status.name()] = status.state() == "ready" ? status.pid() : -1;
        }) {}
  // The pid that last announced `name` ready, or -1.
  int ready_pid(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = ready_.find(name);
    return found == ready_.end() ? -1 : found->second;
  }

 private:
  dds::Participant participant_;
  std::mutex mutex_;
  std::map<std::string, int> ready_;
  dds::Reader<ServiceStatus> reader_;
};

class LaunchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    isolation_ = testing::make_isolation();
    work_ = fs::temp_directory_path() / ("comuros-launch-" + unique_id("t"));
    fs::create_directories(work_);
    group_ = std::make_unique<process::ProcessGroup>(work_ / "logs");
  }
  void TearDown() override {
    group_->stop();
    EXPECT_TRUE(testing::eventually([&] { return processes_of_partition(isolation_.partition).empty(); }, 10s));
    std::error_code ignored;
    fs::remove_all(work_, ignored);
  }

  static fs::path bin(const std::string& name) { return fs::path(COMUROS_BIN_DIR) / name; }
  std::map<std::string, std::string> env() const {
    return {{"COMUROS_DOMAIN", std::to_string(isolation_.domain_id)},
            {"COMUROS_PARTITION", isolation_.partition},
            {"COMUROS_HOME", COMUROS_SOURCE_DIR}};
  }
  // The launcher, with the test's isolation given as --env overrides (the way a user would).
  process::Child launch(const fs::path& file, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> args{"launch", file.string(),
                                  "--env", "COMUROS_DOMAIN=" + std::to_string(isolation_.domain_id),
                                  "--env", "COMUROS_PARTITION=" + isolation_.partition,
                                  "--env", "COMUROS_STATE_DIR=" + (work_ / "state").string(),
                                  "--env", "COMUROS_CHAT_PORT=0"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto child = group_->start({"launch-" + unique_id("l"), bin("comuros"), args, {{"COMUROS_HOME", COMUROS_SOURCE_DIR}}});
    EXPECT_TRUE(child) << child.error().message;
    return child ? *child : process::Child{};
  }
  // Runs `comuros ARGS...` to completion; returns exit code and output.
  std::pair<int, std::string> run(const std::vector<std::string>& args, std::chrono::seconds timeout = 150s) {
    process::ProcessGroup one(work_ / "logs");
    auto child = one.start({"cli-" + unique_id(args.front()), bin("comuros"), args, env()});
    if (!child) return {-1, child.error().message};
    int status = -1;
    testing::eventually([&] {
      const auto exited = one.reap();
      if (!exited.empty()) status = exited.front().second;
      return !exited.empty();
    }, timeout);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read(child->log)};
  }
  // Waits for a child of group_ to exit; returns its wait status or -1.
  int wait_exit(const process::Child& child, std::chrono::seconds timeout) {
    int status = -1;
    testing::eventually([&] {
      for (const auto& [name, s] : group_->reap()) {
        if (name == child.name) {
          status = s;
          return true;
        }
      }
      return false;
    }, timeout);
    return status;
  }

  testing::Isolation isolation_;
  fs::path work_;
  std::unique_ptr<process::ProcessGroup> group_;
};

const std::vector<std::pair<std::string, std::string>> kServices{
    {"world-sim", "world-sim"},
    {"llm-gateway", "llm-gateway"},
    {"event-classifier", "event-classifier"},
    {"task-manager", "task-manager"},
    {"chat", "chat"},
    {"driver-robot_dog", "driver-sim/robot_dog"},
    {"agent-robot_dog", "robot-agent/robot_dog"},
    {"driver-waffle", "driver-sim/waffle"},
    {"agent-waffle", "robot-agent/waffle"},
    {"driver-burger", "driver-sim/burger"},
    {"agent-burger", "robot-agent/burger"}};

TEST_F(LaunchTest, TheComposeFileRunsTheMissionRestartsAKilledServiceAndStopsCleanly) {
  ServiceWatch watch(isolation_);
  const process::Child launcher = launch(kCompose);
  ASSERT_GT(launcher.pid, 0);
  // Every compose service runs as the process that announces itself ready on DDS.
  ASSERT_TRUE(testing::eventually([&] {
    const std::string log = read(launcher.log);
    for (const auto& [compose_name, dds_name] : kServices) {
      const pid_t pid = last_pid_of(log, compose_name);
      if (pid < 0 || watch.ready_pid(dds_name) != pid) return false;
    }
    return true;
  }, 90s)) << read(launcher.log);
  const std::string startup = read(launcher.log);
  EXPECT_EQ(started(startup).size(), kServices.size()) << "chat-public has a profile and stays out\n" << startup;
  EXPECT_NE(startup.find("\nchat             | comuros-chat: serving http://127.0.0.1:"), std::string::npos)
      << "each line prefixed with its service, padded to the longest name\n" << startup;
  // depends_on: each agent after its driver.
  EXPECT_LT(startup.find("started driver-waffle"), startup.find("started agent-waffle")) << startup;

  // The canonical mission, scripted with the CLI like a user would.
  auto first = run({"say", "waffle go to the bottle"});
  ASSERT_EQ(first.first, 0) << first.second << read(launcher.log);
  auto second = run({"say", "robot_dog carry the green object on your back to (4, 0)"});
  ASSERT_EQ(second.first, 0) << second.second;
  auto waited = run({"wait", "--until", "all-completed", "--timeout", "120"});
  ASSERT_EQ(waited.first, 0) << waited.second << read(launcher.log);
  auto tasks = run({"tasks", "--json"});
  ASSERT_EQ(tasks.first, 0) << tasks.second;
  const auto mission = nlohmann::json::parse(tasks.second);
  ASSERT_EQ(mission["goals"].size(), 2u) << tasks.second;
  for (const auto& goal : mission["goals"]) EXPECT_EQ(goal["status"], "COMPLETED") << goal.dump();
  // The object fell and was put back: a recovery step had waffle handle the green object.
  bool recovery = false;
  for (const auto& task : mission["tasks"]) {
    if (task["assignees"].dump().find("waffle") != std::string::npos &&
        task["task"].get<std::string>().find("green") != std::string::npos) {
      recovery = true;
    }
  }
  EXPECT_TRUE(recovery) << tasks.second;
  auto robots = run({"robots", "--json"});
  ASSERT_EQ(robots.first, 0) << robots.second;
  for (const auto& robot : nlohmann::json::parse(robots.second)) {
    if (robot["robot"] != "robot_dog") continue;
    EXPECT_NEAR(robot["pose"][0].get<double>(), 4.0, 0.35) << robot.dump();
    EXPECT_NEAR(robot["pose"][1].get<double>(), 0.0, 0.35) << robot.dump();
    EXPECT_NE(robot["carrying"].dump().find("green_object"), std::string::npos) << robot.dump();
  }

  // restart: on-failure brings a SIGKILLed service back, as a new ready process.
  const pid_t classifier = last_pid_of(read(launcher.log), "event-classifier");
  ASSERT_GT(classifier, 0);
  ASSERT_EQ(kill(classifier, SIGKILL), 0);
  pid_t restarted = -1;
  ASSERT_TRUE(testing::eventually([&] {
    restarted = last_pid_of(read(launcher.log), "event-classifier");
    return restarted != classifier && restarted > 0 && watch.ready_pid("event-classifier") == restarted;
  }, 30s)) << read(launcher.log);
  EXPECT_NE(read(launcher.log).find("event-classifier killed by signal 9"), std::string::npos) << read(launcher.log);
  EXPECT_NE(read(launcher.log).find("(restart: on-failure, 1/5)"), std::string::npos) << read(launcher.log);
  // Discovery is not symmetric: the CLI's writer can match the new classifier's
  // reader a moment before that reader matches it, and a volatile event written
  // in between is lost (the CLI then says "sent; no decision"). So a fresh
  // event is sent at most three times; the restarted classifier must answer one.
  std::pair<int, std::string> event;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    event = run({"event", "--source", "window", "--timeout", "10", "it stopped raining, attempt " + std::to_string(attempt)});
    if (event.first != 0 || event.second.rfind("sent; no decision", 0) != 0) break;
  }
  ASSERT_EQ(event.first, 0) << "the restarted classifier answers\n" << event.second;
  EXPECT_EQ(event.second.rfind("irrelevant", 0), 0u) << event.second;

  // SIGINT: everything stops, the launcher exits 0, no process is left.
  const auto children = started(read(launcher.log));
  ASSERT_EQ(kill(launcher.pid, SIGINT), 0);
  const int status = wait_exit(launcher, 30s);
  ASSERT_TRUE(WIFEXITED(status)) << status << "\n" << read(launcher.log);
  EXPECT_EQ(WEXITSTATUS(status), 0) << read(launcher.log);
  for (const auto& [name, pid] : children) EXPECT_NE(kill(pid, 0), 0) << name << " (pid " << pid << ") survived";
  EXPECT_TRUE(processes_of_partition(isolation_.partition).empty());
  EXPECT_EQ(read(launcher.log).find("did not stop within"), std::string::npos) << "services stop on SIGTERM\n"
                                                                               << read(launcher.log);
}

TEST_F(LaunchTest, AKilledLauncherTakesItsServicesWithIt) {
  ServiceWatch watch(isolation_);
  const process::Child launcher = launch(kCompose, {"--only", "world-sim,llm-gateway"});
  ASSERT_GT(launcher.pid, 0);
  ASSERT_TRUE(testing::eventually([&] {
    return watch.ready_pid("world-sim") > 0 && watch.ready_pid("llm-gateway") > 0;
  }, 60s)) << read(launcher.log);
  EXPECT_EQ(started(read(launcher.log)).size(), 2u) << read(launcher.log);
  ASSERT_EQ(processes_of_partition(isolation_.partition).size(), 2u) << "the two services";
  ASSERT_EQ(kill(launcher.pid, SIGKILL), 0);
  wait_exit(launcher, 10s);
  EXPECT_TRUE(testing::eventually([&] { return processes_of_partition(isolation_.partition).empty(); }, 10s))
      << "PR_SET_PDEATHSIG ends the services when their launcher dies";
}

TEST_F(LaunchTest, ServiceHealthyWaitsForTheReadyAnnouncement) {
  const fs::path file = work_ / "healthy.yaml";
  std::ofstream(file) << "services:\n"
                         "  world-sim:\n"
                         "    command: [comuros-world-sim, --scenario, hardware_experiment]\n"
                         "  after:\n"
                         "    command: [sh, -c, \"echo after-ran; sleep 30\"]\n"
                         "    depends_on:\n"
                         "      world-sim: {condition: service_healthy}\n";
  ServiceWatch watch(isolation_);
  const process::Child launcher = launch(file);
  ASSERT_TRUE(testing::eventually([&] { return read(launcher.log).find("after     | after-ran") != std::string::npos; }, 60s))
      << read(launcher.log);
  const std::string log = read(launcher.log);
  EXPECT_NE(log.find("after waits for world-sim (service_healthy)"), std::string::npos) << log;
  // The launcher's own reader saw the announcement; ours may get the same sample a moment later.
  const int world_pid = last_pid_of(log, "world-sim");
  EXPECT_TRUE(testing::eventually([&] { return watch.ready_pid("world-sim") == world_pid; }, 10s))
      << "the world sim did announce itself ready (pid " << world_pid << ", seen " << watch.ready_pid("world-sim") << ")";
  EXPECT_LT(log.find("started world-sim"), log.find("started after")) << log;
  ASSERT_EQ(kill(launcher.pid, SIGTERM), 0);
  const int status = wait_exit(launcher, 30s);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status << "\n" << read(launcher.log);
}

TEST_F(LaunchTest, ABadFileIsAClearErrorAndStartsNothing) {
  const fs::path file = work_ / "bad.yaml";
  std::ofstream(file) << "services:\n  world-sim:\n    command: [comuros-world-sim]\n    restart: sometimes\n";
  auto bad = run({"launch", file.string()});
  EXPECT_EQ(bad.first, 2) << bad.second;
  EXPECT_NE(bad.second.find(file.string() + ":4: services.world-sim.restart: 'sometimes' is not a restart policy"),
            std::string::npos) << bad.second;
  EXPECT_EQ(bad.second.find("started"), std::string::npos) << bad.second;
  auto usage = run({"launch"});
  EXPECT_EQ(usage.first, 2);
  EXPECT_NE(usage.second.find("usage: comuros launch FILE"), std::string::npos) << usage.second;
  auto bad_env = run({"launch", kCompose.string(), "--env", "NOEQUALS"});
  EXPECT_EQ(bad_env.first, 2);
  EXPECT_NE(bad_env.second.find("--env 'NOEQUALS': use --env KEY=VALUE"), std::string::npos) << bad_env.second;
}

}  // namespace
}  // namespace comuros
