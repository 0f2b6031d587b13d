// The system across "hosts": network namespaces joined by veth pairs to a
// bridge, all made (and always removed) by this test. The core services run in
// one namespace, each robot's agent and driver in its own, the test's observer
// in the root namespace on a veth of its own. Discovery is unicast
// (COMUROS_PEERS) with COMUROS_INTERFACE pinned to the namespace's address, so
// it does not depend on multicast across the bridge (docs/multihost.md).
// Mid-mission the link of the robot doing the work is cut: the task manager
// must notice within the lease, fail its step and replan the goal to another
// robot; when the link returns, the robot's state arrives again and a new
// goal for it is assigned to it and completes. Everything is checked on what
// crosses DDS (plans, assignments, robot states), not on log or chat text.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/dds/writer.h"
#include "comuros/env.h"
#include "comuros/process/process_group.h"
#include "comuros/testing/isolation.h"

namespace comuros {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Runs a command; returns its exit status and output.
int sh(const std::string& command, std::string* output = nullptr) {
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string text;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) text += buffer;
  const int status = pclose(pipe);
  if (output != nullptr) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The network, torn down in the destructor whatever happened: namespaces
// (which takes their veth ends with them), then the root's veth end.
class Network {
 public:
  explicit Network(int subnet) : subnet_(subnet), tag_(std::to_string(getpid() % 100000)) {}
  ~Network() {
    for (const std::string& ns : namespaces_) sh("ip netns del " + ns);
    for (const std::string& link : root_links_) sh("ip link del " + link);
  }
  Network(const Network&) = delete;
  Network& operator=(const Network&) = delete;

  // A namespace ("host") with lo up. Returns its name, "" + error on failure.
  std::string add_host(const std::string& role, std::string& error) {
    const std::string ns = "cmr" + tag_ + role;
    if (!run("ip netns add " + ns, error)) return "";
    namespaces_.push_back(ns);
    if (!run("ip netns exec " + ns + " ip link set lo up", error)) return "";
    return ns;
  }
  // The bridge lives in the core host; multicast snooping off so nothing is filtered.
  bool make_bridge(const std::string& core, std::string& error) {
    core_ = core;
    return run("ip netns exec " + core + " ip link add br0 type bridge", error) &&
           run("ip netns exec " + core + " ip link set br0 type bridge mcast_snooping 0", error) &&
           run("ip netns exec " + core + " ip addr add " + address(1) + "/24 dev br0", error) &&
           run("ip netns exec " + core + " ip link set br0 up", error);
  }
  // A veth from `ns` ("" = the root namespace) to the bridge, with address .host.
  // Returns the bridge-side name (cut that to cut the host off).
  std::string connect(const std::string& ns, int host, std::string& error) {
    const std::string inside = "cv" + tag_ + "i" + std::to_string(host);
    const std::string bridge_side = "cv" + tag_ + "b" + std::to_string(host);
    if (!run("ip link add " + inside + " type veth peer name " + bridge_side, error)) return "";
    if (ns.empty()) {
      root_links_.push_back(inside);
    } else if (!run("ip link set " + inside + " netns " + ns, error)) {
      root_links_.push_back(inside);
      return "";
    }
    // Until moved, the bridge side is in the root namespace; deleting the
    // inside end (with its namespace) deletes its peer too.
    if (!run("ip link set " + bridge_side + " netns " + core_, error)) return "";
    const std::string in = ns.empty() ? "" : "ip netns exec " + ns + " ";
    const std::string at_core = "ip netns exec " + core_ + " ";
    if (!run(in + "ip addr add " + address(host) + "/24 dev " + inside, error) ||
        !run(in + "ip link set " + inside + " up", error) ||
        !run(at_core + "ip link set " + bridge_side + " master br0", error) ||
        !run(at_core + "ip link set " + bridge_side + " up", error)) {
      return "";
    }
    return bridge_side;
  }
  bool set_link(const std::string& bridge_side, bool up, std::string& error) {
    return run("ip netns exec " + core_ + " ip link set " + bridge_side + (up ? " up" : " down"), error);
  }
  std::string address(int host) const { return "10.201." + std::to_string(subnet_) + "." + std::to_string(host); }

 private:
  bool run(const std::string& command, std::string& error) {
    std::string out;
    if (sh(command, &out) == 0) return true;
    error = "'" + command + "' failed: " + out;
    return false;
  }
  int subnet_;
  std::string tag_;
  std::string core_;
  std::vector<std::string> namespaces_;
  std::vector<std::string> root_links_;
};

struct Seen {
  std::mutex mutex;
  std::optional<Plan> plan;
  std::set<std::string> ready;
  std::vector<std::string> chat;
  std::vector<std::pair<std::string, std::string>> assignments;  // robot, task id
  std::map<std::string, Clock::time_point> last_state;
  // The robot whose link is cut, and when the first plan arrived in which a
  // step of its had FAILED (the task manager's verdict "lost", on DDS).
  std::string victim;
  std::optional<Clock::time_point> victim_step_failed;
  std::string victim_failed_detail;
  std::string dump() {
    std::lock_guard<std::mutex> lock(mutex);
    std::string out = "chat:\n";
    for (const auto& line : chat) out += "  " + line + "\n";
    out += "assignments:\n";
    for (const auto& [robot, task] : assignments) out += "  " + robot + " " + task + "\n";
    if (plan) {
      for (const auto& s : plan->steps()) out += "step " + s.id() + " " + s.task() + " state " + std::to_string(s.state()) + "\n";
    }
    return out;
  }
};

bool goal_state(Seen& seen, const std::string& origin, TaskState wanted) {
  std::lock_guard<std::mutex> lock(seen.mutex);
  if (!seen.plan) return false;
  for (const PlanGoal& g : seen.plan->goals()) {
    if (g.origin() != origin) continue;
    if (wanted == TASK_IN_PROGRESS) return g.state() == TASK_IN_PROGRESS || g.state() == TASK_COMPLETED;
    return g.state() == wanted;
  }
  return false;
}

TEST(MultiHost, RobotHostCutMidMissionIsLostReplannedAndRejoins) {
  if (geteuid() != 0) {
    GTEST_SKIP() << "SKIPPED: needs root for ip netns and veth pairs (run the integration tests as root)";
  }
  {
    // Root is not enough in every container: try the one operation we need.
    const std::string probe = "cmrprobe" + std::to_string(getpid());
    std::string out;
    if (sh("ip netns add " + probe, &out) != 0) {
      GTEST_SKIP() << "SKIPPED: cannot create a network namespace here (" << out
                   << "); the test needs CAP_SYS_ADMIN and CAP_NET_ADMIN";
    }
    sh("ip netns del " + probe);
  }
  const std::vector<std::string> robots{"robot_dog", "waffle", "burger"};
  const auto isolation = testing::make_isolation();
  Network net(isolation.domain_id);  // the domain is unique per test process: so is the subnet
  std::string error;
  const std::string core = net.add_host("c", error);
  ASSERT_FALSE(core.empty()) << error;
  ASSERT_TRUE(net.make_bridge(core, error)) << error;
  ASSERT_FALSE(net.connect("", 2, error).empty()) << error;  // the test's own host
  std::map<std::string, std::string> host_of, cut_link_of;
  std::map<std::string, int> address_of;
  for (size_t i = 0; i < robots.size(); ++i) {
    const std::string ns = net.add_host("r" + std::to_string(i), error);
    ASSERT_FALSE(ns.empty()) << error;
    const int host = 10 + static_cast<int>(i);
    const std::string link = net.connect(ns, host, error);
    ASSERT_FALSE(link.empty()) << error;
    host_of[robots[i]] = ns;
    cut_link_of[robots[i]] = link;
    address_of[robots[i]] = host;
  }
  std::string all_peers = net.address(1) + "," + net.address(2);
  for (const auto& [robot, host] : address_of) all_peers += "," + net.address(host);

  const int lease_ms = 2000;
  // The test's observer: on the root's veth, unicast to every host.
  dds::ParticipantOptions options = testing::participant_options(isolation, "multihost-observer");
  options.interface_address = net.address(2);
  options.peers = {net.address(1), net.address(2)};
  for (const auto& [robot, host] : address_of) options.peers.push_back(net.address(host));
  dds::Participant participant(options);
  Seen seen;
  dds::Reader<Plan> plans(participant, topics::kPlan, [&](const Plan& p) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (!seen.plan || p.revision() >= seen.plan->revision()) seen.plan = p;
    for (const PlanStep& step : p.steps()) {
      const bool victims = !seen.victim.empty() &&
                           std::find(step.assignees().begin(), step.assignees().end(), seen.victim) != step.assignees().end();
      // FAILED when the task manager takes the step from the lost robot; the
      // replanning right after may already have made it CANCELLED (the plan
      // topic keeps only the latest revision).
      const bool taken = step.state() == TASK_FAILED || step.state() == TASK_CANCELLED;
      if (victims && taken && !seen.victim_step_failed) {
        seen.victim_step_failed = Clock::now();
        seen.victim_failed_detail = step.id() + ": " + step.detail();
      }
    }
  });
  dds::Reader<ServiceStatus> services(participant, topics::kServiceStatus, [&](const ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (s.state() == "ready") seen.ready.insert(s.name());
  });
  dds::Reader<ChatMessage> chat(participant, topics::kChat, [&](const ChatMessage& m) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.chat.push_back(m.source() + ": " + m.text());
  });
  dds::Reader<TaskAssignment> assignments(participant, topics::kTaskAssignment, [&](const TaskAssignment& a) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    const std::pair<std::string, std::string> key{a.robot(), a.task_id()};
    if (std::find(seen.assignments.begin(), seen.assignments.end(), key) == seen.assignments.end()) seen.assignments.push_back(key);
  });
  dds::Reader<RobotState> states(participant, topics::kRobotState, [&](const RobotState& s) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.last_state[s.robot()] = Clock::now();
  });
  dds::Writer<UserCommand> commands(participant, topics::kUserCommand);

  const fs::path work = fs::temp_directory_path() / ("comuros-multihost-" + std::to_string(getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path bin(COMUROS_BIN_DIR);
  const std::string scenario = std::string(COMUROS_SOURCE_DIR) + "/scenarios/hardware_experiment/scenario.json";
  const auto env_at = [&](int host) {
    return std::map<std::string, std::string>{{"COMUROS_DOMAIN", std::to_string(isolation.domain_id)},
                                              {"COMUROS_PARTITION", isolation.partition},
                                              {"COMUROS_HOME", COMUROS_SOURCE_DIR},
                                              {"COMUROS_INTERFACE", net.address(host)},
                                              {"COMUROS_PEERS", all_peers},
                                              {"COMUROS_LEASE_MS", std::to_string(lease_ms)},
                                              // info unless asked for more (COMUROS_LOG_LEVEL=debug shows DDS matches)
                                              {"COMUROS_LOG_LEVEL", env::string("COMUROS_LOG_LEVEL", "info")}};
  };
  // `ip netns exec NS program args...`: the child runs on that host.
  const auto on_host = [&](const std::string& ns, const std::string& name, const fs::path& program,
                           std::vector<std::string> args, int host) {
    args.insert(args.begin(), {"netns", "exec", ns, program.string()});
    return process::ChildSpec{name, "/usr/sbin/ip", args, env_at(host)};
  };
  process::ProcessGroup group(work / "logs");
  std::vector<process::ChildSpec> specs{
      on_host(core, "world-sim", bin / "comuros-world-sim", {"--scenario", scenario}, 1),
      on_host(core, "llm-gateway", bin / "comuros-llm-gateway", {}, 1),
      on_host(core, "event-classifier", bin / "comuros-event-classifier", {"--scenario", scenario}, 1),
      on_host(core, "task-manager", bin / "comuros-task-manager", {"--scenario", scenario, "--journal", (work / "tm.journal").string()}, 1)};
  for (const std::string& robot : robots) {
    specs.push_back(on_host(host_of[robot], "driver-sim-" + robot, bin / "comuros-driver-sim", {"--scenario", scenario, "--robot", robot}, address_of[robot]));
    specs.push_back(on_host(host_of[robot], "robot-agent-" + robot, bin / "comuros-robot-agent", {"--scenario", scenario, "--robot", robot}, address_of[robot]));
  }
  for (const auto& spec : specs) ASSERT_TRUE(group.start(spec)) << spec.name;
  // Stop the processes before the network goes (the Network outlives the group).
  struct StopAtEnd {
    process::ProcessGroup& group;
    ~StopAtEnd() { group.stop(); }
  } stop_at_end{group};

  const auto started = Clock::now();
  ASSERT_TRUE(testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    return seen.ready.size() >= 10;
  }, 90s)) << "the system did not come up across the namespaces; logs in " << work / "logs";
  std::cout << "[multihost] all 10 services ready across 4 namespaces after "
            << std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - started).count() << " ms\n";
  ASSERT_TRUE(commands.wait_for_readers(1, 10s));

  UserCommand command;
  command.id("cmd-1");
  command.kind(COMMAND_SAY);
  command.source("user");
  // No robot named: the planner picks one; that robot's host is cut.
  command.text("go to the bottle");
  ASSERT_TRUE(commands.write(command));
  ASSERT_TRUE(testing::eventually([&] { return goal_state(seen, "cmd-1", TASK_IN_PROGRESS); }, 40s)) << seen.dump();
  std::string victim;
  ASSERT_TRUE(testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (seen.assignments.empty()) return false;
    victim = seen.victim = seen.assignments.front().first;
    return true;
  }, 10s)) << seen.dump();
  std::this_thread::sleep_for(500ms);  // under way

  ASSERT_TRUE(net.set_link(cut_link_of[victim], false, error)) << error;
  const auto cut_at = Clock::now();
  const bool noticed = testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    return seen.victim_step_failed.has_value();
  }, std::chrono::milliseconds(lease_ms * 4 + 3000));
  ASSERT_TRUE(noticed) << "the task manager never failed " << victim << "'s step (robot lost)\n" << seen.dump();
  const auto noticed_ms = std::chrono::duration_cast<std::chrono::milliseconds>(*seen.victim_step_failed - cut_at).count();
  std::cout << "[multihost] " << victim << " lost " << noticed_ms << " ms after its link went down (lease " << lease_ms
            << " ms; step " << seen.victim_failed_detail << ")\n";
  // The participant lease and robot_state's liveliness are both the configured
  // lease; the last message before the cut may be up to one announcement
  // period (a quarter lease) old. One second for the task manager to replan
  // and the plan to arrive on a loaded machine.
  EXPECT_LE(noticed_ms, lease_ms + lease_ms / 4 + 1000) << "not noticed within the lease";
  EXPECT_GE(noticed_ms, lease_ms / 2) << "noticed before any lease could expire: not the cut that did it";

  // Its unfinished work goes to another robot: a step of the same goal,
  // assigned (as sent on comuros/task_assignment) to someone else.
  const bool replanned = testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (!seen.plan) return false;
    std::string goal;
    for (const PlanGoal& g : seen.plan->goals())
      if (g.origin() == "cmd-1") goal = g.id();
    for (const PlanStep& step : seen.plan->steps()) {
      if (step.goal() != goal || step.state() == TASK_FAILED) continue;
      for (const auto& [robot, task] : seen.assignments)
        if (robot != victim && task == step.id()) return true;
    }
    return false;
  }, 40s);
  EXPECT_TRUE(replanned) << victim << "'s work was not reassigned\n" << seen.dump();

  // The link returns: the robot rejoins (its state arrives again) ...
  ASSERT_TRUE(net.set_link(cut_link_of[victim], true, error)) << error;
  const auto restored_at = Clock::now();
  const bool rejoined = testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    return seen.last_state[victim] > restored_at;
  }, 30s);
  EXPECT_TRUE(rejoined) << victim << "'s RobotState was not seen after the link returned\n" << seen.dump();
  if (rejoined) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    std::cout << "[multihost] " << victim << "'s state seen again "
              << std::chrono::duration_cast<std::chrono::milliseconds>(seen.last_state[victim] - restored_at).count()
              << " ms after the link came back\n";
  }
  const bool completed = testing::eventually([&] { return goal_state(seen, "cmd-1", TASK_COMPLETED); }, 60s);
  EXPECT_TRUE(completed) << "the replanned goal did not complete\n" << seen.dump();

  // ... and is used again: a new goal for it is assigned to it and completes.
  command.id("cmd-2");
  command.text(victim + " go to home");
  ASSERT_TRUE(commands.write(command));
  const bool used_again = testing::eventually([&] { return goal_state(seen, "cmd-2", TASK_COMPLETED); }, 60s);
  EXPECT_TRUE(used_again) << victim << "'s new goal did not complete after it rejoined\n" << seen.dump();
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    std::string goal;
    if (seen.plan)
      for (const PlanGoal& g : seen.plan->goals())
        if (g.origin() == "cmd-2") goal = g.id();
    bool to_victim = false;
    if (seen.plan)
      for (const PlanStep& step : seen.plan->steps())
        if (step.goal() == goal)
          for (const auto& [robot, task] : seen.assignments)
            if (robot == victim && task == step.id()) to_victim = true;
    EXPECT_TRUE(to_victim) << "the new goal was not assigned to " << victim << "\n";
  }
  if (!HasFailure()) fs::remove_all(work);
}

}  // namespace
}  // namespace comuros
