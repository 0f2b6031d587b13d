// The system across "hosts": network namespaces joined by veth pairs to a
// bridge, all made (and always removed) by this test. The core services run in
// one namespace, each robot's agent and driver in its own, the test's observer
// in the root namespace on a veth of its own. Discovery is unicast
// (COMUROS_PEERS) with COMUROS_INTERFACE pinned to the namespace's address, so
// it does not depend on multicast across the bridge (docs/multihost.md).
// Mid-mission waffle's link is cut: the task manager must notice within the
// lease, mark it lost and replan its unfinished work to another robot; when
// the link returns, waffle's state is seen again.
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
  std::optional<Clock::time_point> lost_said;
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
    FAIL() << "needs root for ip netns and veth (run the integration tests as root)";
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
  });
  dds::Reader<ServiceStatus> services(participant, topics::kServiceStatus, [&](const ServiceStatus& s) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    if (s.state() == "ready") seen.ready.insert(s.name());
  });
  dds::Reader<ChatMessage> chat(participant, topics::kChat, [&](const ChatMessage& m) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    seen.chat.push_back(m.source() + ": " + m.text());
    if (!seen.lost_said && m.text().find("Robot waffle is lost") != std::string::npos) seen.lost_said = Clock::now();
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
                                              {"COMUROS_LEASE_MS", std::to_string(lease_ms)}};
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
  command.text("waffle go to the bottle");
  ASSERT_TRUE(commands.write(command));
  ASSERT_TRUE(testing::eventually([&] { return goal_state(seen, "cmd-1", TASK_IN_PROGRESS); }, 40s)) << seen.dump();

  // Cut waffle's host off mid-task.
  ASSERT_TRUE(net.set_link(cut_link_of["waffle"], false, error)) << error;
  const auto cut_at = Clock::now();
  const bool noticed = testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    return seen.lost_said.has_value();
  }, std::chrono::milliseconds(lease_ms * 4 + 3000));
  ASSERT_TRUE(noticed) << "the task manager never said waffle is lost\n" << seen.dump();
  const auto noticed_ms = std::chrono::duration_cast<std::chrono::milliseconds>(*seen.lost_said - cut_at).count();
  std::cout << "[multihost] waffle lost " << noticed_ms << " ms after its link went down (participant lease "
            << lease_ms << " ms, robot_state liveliness 3000 ms)\n";
  // Liveliness on robot_state is 3 s and the participant lease 2 s: whichever
  // fires first, plus one announcement period and the reader's poll.
  EXPECT_LE(noticed_ms, 3000 + lease_ms / 4 + 1000) << "not noticed within the lease";

  // Waffle's unfinished work goes to another robot.
  const bool replanned = testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    for (const auto& [robot, task] : seen.assignments)
      if (robot != "waffle") return true;
    return false;
  }, 40s);
  EXPECT_TRUE(replanned) << "waffle's work was not reassigned\n" << seen.dump();

  // The link returns: waffle rejoins (its state is seen again).
  ASSERT_TRUE(net.set_link(cut_link_of["waffle"], true, error)) << error;
  const auto restored_at = Clock::now();
  const bool rejoined = testing::eventually([&] {
    std::lock_guard<std::mutex> lock(seen.mutex);
    return seen.last_state["waffle"] > restored_at;
  }, 30s);
  EXPECT_TRUE(rejoined) << "waffle's RobotState was not seen after the link returned\n" << seen.dump();
  if (rejoined) {
    std::lock_guard<std::mutex> lock(seen.mutex);
    std::cout << "[multihost] waffle's state seen again "
              << std::chrono::duration_cast<std::chrono::milliseconds>(seen.last_state["waffle"] - restored_at).count()
              << " ms after the link came back\n";
  }
  const bool completed = testing::eventually([&] { return goal_state(seen, "cmd-1", TASK_COMPLETED); }, 60s);
  EXPECT_TRUE(completed) << "the replanned goal did not complete\n" << seen.dump();
  if (!HasFailure()) fs::remove_all(work);
}

}  // namespace
}  // namespace comuros
