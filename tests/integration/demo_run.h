// Running `comuros demo` as a child process while this test process watches
// what crosses DDS on the same (isolated) domain: driver goals, results,
// cancels and task assignments in arrival order, the last mission plan, every
// task status, and the LLM requests and replies through the gateway.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "comuros/dds/driver_topic_readers.h"
#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/process/process_group.h"
#include "comuros/scenario/scenario.h"
#include "comuros/testing/isolation.h"

namespace comuros::testing {

// Everything the test saw on the driver and task topics, in arrival order.
// Runs `comuros ARGS` (as process NAME, its log in LOG_DIR/NAME.log) on the
// test's own domain and partition until it exits or `timeout` passes; returns
// its wait status, -1 if it did not start or did not end in time (it is then
// stopped) — the CLI under test, as a user would run it.
inline int run_comuros(const std::filesystem::path& log_dir, const std::string& name, const std::vector<std::string>& args,
                       const Isolation& isolation, std::chrono::seconds timeout) {
  process::ProcessGroup group(log_dir);
  auto started = group.start({name, std::filesystem::path(COMUROS_BIN_DIR) / "comuros", args,
                              {{"COMUROS_DOMAIN", std::to_string(isolation.domain_id)},
                               {"COMUROS_PARTITION", isolation.partition},
                               {"COMUROS_HOME", COMUROS_SOURCE_DIR}}});
  if (!started) return -1;
  int status = -1;
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    const auto exited = group.reap();
    if (!exited.empty()) {
      status = exited.front().second;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  group.stop();
  return status;
}

struct Timeline {
  struct Entry {
    std::string what;  // goal | result | cancel | assignment | event (classified; code 1 = relevant)
    std::string robot;
    std::string primitive;
    std::string goal_id;
    int code = -1;
    std::string text;
  };
  std::mutex mutex;
  std::vector<Entry> entries;
  std::map<std::string, std::string> primitive_of;

  void add(Entry entry) {
    std::lock_guard<std::mutex> lock(mutex);
    if (entry.what == "goal") primitive_of[entry.goal_id] = entry.primitive;
    if (entry.what == "result") entry.primitive = primitive_of[entry.goal_id];
    entries.push_back(std::move(entry));
  }

  // Index of the first entry matching, from `from`; -1 if none.
  long find(const std::string& what, const std::string& robot, const std::string& primitive, long from = 0,
            int code = -1) {
    std::lock_guard<std::mutex> lock(mutex);
    for (size_t i = static_cast<size_t>(from); i < entries.size(); ++i) {
      const Entry& e = entries[i];
      if (e.what == what && e.robot == robot && (primitive.empty() || e.primitive == primitive) &&
          (code < 0 || e.code == code)) {
        return static_cast<long>(i);
      }
    }
    return -1;
  }
  long find_last(const std::string& what, const std::string& robot, const std::string& primitive) {
    std::lock_guard<std::mutex> lock(mutex);
    for (size_t i = entries.size(); i-- > 0;) {
      if (entries[i].what == what && entries[i].robot == robot && entries[i].primitive == primitive) {
        return static_cast<long>(i);
      }
    }
    return -1;
  }
  std::string dump() {
    std::lock_guard<std::mutex> lock(mutex);
    std::string out;
    for (size_t i = 0; i < entries.size(); ++i) {
      const Entry& e = entries[i];
      out += std::to_string(i) + " " + e.what + " " + e.robot + " " + e.primitive + " " + e.text +
             (e.code >= 0 ? " code=" + std::to_string(e.code) : "") + "\n";
    }
    return out;
  }
};


// Watches the DDS traffic of one demo run; run() starts `comuros demo`, waits
// for it to exit and returns its exit status (-1: it did not finish in time).
class DemoRun {
 public:
  explicit DemoRun(const std::string& name)
      : isolation_(make_isolation()),
        participant_(participant_options(isolation_, "demo-observer")),
        work_(std::filesystem::temp_directory_path() / ("comuros-" + name + "-" + std::to_string(getpid()))) {
    std::filesystem::remove_all(work_);
    std::filesystem::create_directories(work_);
    assignments_ = std::make_unique<dds::Reader<TaskAssignment>>(
        participant_, topics::kTaskAssignment, [this](const TaskAssignment& a) {
          {
            std::lock_guard<std::mutex> lock(mutex_);
            // Re-sent assignments keep their id: each (task, robot) must have one.
            if (!assignment_ids[a.task_id() + "/" + a.robot()].insert(a.assignment_id()).second) return;
          }
          timeline.add({"assignment", a.robot(), a.kind() == STEP_STOP ? "stop" : "task", a.task_id(), -1, a.text()});
        });
    events_ = std::make_unique<dds::Reader<ClassifiedEvent>>(participant_, topics::kClassifiedEvent,
                                                             [this](const ClassifiedEvent& e) {
                                                               timeline.add({"event", e.source(), "", e.id(),
                                                                             e.relevant() ? 1 : 0, e.text()});
                                                               std::lock_guard<std::mutex> lock(mutex_);
                                                               classified.push_back(e);
                                                             });
    plans_ = std::make_unique<dds::Reader<Plan>>(participant_, topics::kPlan, [this](const Plan& p) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!plan || p.revision() >= plan->revision()) plan = p;
    });
    statuses_ = std::make_unique<dds::Reader<TaskStatus>>(participant_, topics::kTaskStatus, [this](const TaskStatus& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      task_statuses_.push_back(s);
    });
    llm_requests_reader_ = std::make_unique<dds::Reader<LlmRequest>>(participant_, topics::kLlmRequest,
                                                                      [this](const LlmRequest& r) {
                                                                        std::lock_guard<std::mutex> lock(mutex_);
                                                                        llm_requests_.push_back(r);
                                                                      });
    llm_replies_reader_ = std::make_unique<dds::Reader<LlmReply>>(participant_, topics::kLlmReply, [this](const LlmReply& r) {
      std::lock_guard<std::mutex> lock(mutex_);
      llm_replies_.push_back(r);
    });
  }
  ~DemoRun() {
    llm_replies_reader_.reset();
    llm_requests_reader_.reset();
    statuses_.reset();
    plans_.reset();
    events_.reset();
    assignments_.reset();
    cancels_.reset();
    results_.reset();
    goals_.reset();
    // Logs stay for a failed test (not for a failed demo: several tests expect
    // the demo to fail, and left a directory in /tmp at every run).
    if (::testing::Test::HasFailure()) {
      std::fprintf(stderr, "the demo's report and logs are kept in %s\n", work_.c_str());
      return;
    }
    std::error_code ignored;
    std::filesystem::remove_all(work_, ignored);
  }

  // The driver topics are per robot: watched for the robots of the scenario
  // the demo runs (`--scenario`, else comuros demo's default), before it starts.
  void watch_drivers(const std::vector<std::string>& demo_args) {
    std::string name = "hardware_experiment";
    for (size_t i = 0; i + 1 < demo_args.size(); ++i)
      if (demo_args[i] == "--scenario") name = demo_args[i + 1];
    const std::string file = std::string(COMUROS_SOURCE_DIR) + "/scenarios/" + name + "/scenario.json";
    auto loaded = scenario::load(std::filesystem::exists(file) ? file : name);
    ASSERT_TRUE(loaded) << loaded.error().message;
    const std::vector<std::string> robots = loaded->robot_names();
    goals_ = std::make_unique<dds::DriverTopicReaders<DriverGoal>>(participant_, robots, &topics::DriverTopics::goal, [this](const DriverGoal& g) {
      // Text: the arguments ("object=kit_1 target=survivor_1"), and "resume" for a resumed goal.
      std::string args;
      for (const Arg& a : g.args()) {
        args += (args.empty() ? "" : " ") + a.name() + "=" +
                (a.kind() == ARG_POINT ? "(" + std::to_string(a.x()) + "," + std::to_string(a.y()) + ")" : a.text());
      }
      if (g.resume()) args += " resume";
      timeline.add({"goal", g.robot(), g.primitive(), g.goal_id(), -1, args});
    });
    results_ = std::make_unique<dds::DriverTopicReaders<DriverResult>>(participant_, robots, &topics::DriverTopics::result, [this](const DriverResult& r) {
      timeline.add({"result", r.robot(), "", r.goal_id(), static_cast<int>(r.code()), r.message()});
    });
    cancels_ = std::make_unique<dds::DriverTopicReaders<DriverCancel>>(participant_, robots, &topics::DriverTopics::cancel, [this](const DriverCancel& c) {
      timeline.add({"cancel", c.robot(), "", c.goal_id(), -1, c.reason()});
    });
  }

  int run(const std::vector<std::string>& demo_args, std::chrono::seconds timeout = std::chrono::seconds(150)) {
    watch_drivers(demo_args);
    std::vector<std::string> args{"demo", "--report", (work_ / "report.json").string(), "--no-color", "--logs",
                                  (work_ / "logs" / "system").string()};
    args.insert(args.end(), demo_args.begin(), demo_args.end());
    const int status = run_comuros(work_ / "logs", "comuros-demo", args, isolation_, timeout);
    std::ifstream log(work_ / "logs" / "comuros-demo.log");
    std::stringstream buffer;
    buffer << log.rdbuf();
    output = buffer.str();
    std::ifstream report_in(work_ / "report.json");
    if (report_in) report = nlohmann::json::parse(report_in, nullptr, false);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    return ok ? 0 : (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  }
  // Status of a plan goal by the command text it came from ("" when unknown).
  std::optional<TaskState> goal_state_of(const std::string& text_part) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!plan) return std::nullopt;
    for (const PlanGoal& g : plan->goals())
      if (g.text().find(text_part) != std::string::npos) return g.state();
    return std::nullopt;
  }
  std::optional<TaskState> step_state_of(const std::string& task_part) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!plan) return std::nullopt;
    for (const PlanStep& step : plan->steps())
      if (step.task().find(task_part) != std::string::npos) return step.state();
    return std::nullopt;
  }
  std::string explain() { return output + "\n" + timeline.dump(); }
  // Every sample seen so far, in arrival order (re-sent requests appear again).
  std::vector<TaskStatus> task_statuses() {
    std::lock_guard<std::mutex> lock(mutex_);
    return task_statuses_;
  }
  std::vector<LlmRequest> llm_requests() {
    std::lock_guard<std::mutex> lock(mutex_);
    return llm_requests_;
  }
  std::vector<LlmReply> llm_replies() {
    std::lock_guard<std::mutex> lock(mutex_);
    return llm_replies_;
  }
  // The replies to requests of one route (matched by client and request id).
  std::vector<LlmReply> llm_replies_of(const std::string& route) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::set<std::string> ids;
    for (const LlmRequest& r : llm_requests_) {
      if (r.route() == route) ids.insert(r.header().client_id() + "/" + r.header().request_id());
    }
    std::vector<LlmReply> out;
    for (const LlmReply& r : llm_replies_) {
      if (ids.count(r.header().client_id() + "/" + r.header().request_id()) > 0) out.push_back(r);
    }
    return out;
  }
  const std::filesystem::path& work_dir() const { return work_; }

  Timeline timeline;
  std::map<std::string, std::set<std::string>> assignment_ids;  // "task/robot" -> ids
  std::vector<ClassifiedEvent> classified;
  std::optional<Plan> plan;
  std::string output;
  nlohmann::json report;

 private:
  Isolation isolation_;
  dds::Participant participant_;
  std::filesystem::path work_;
  std::mutex mutex_;
  std::unique_ptr<dds::DriverTopicReaders<DriverGoal>> goals_;
  std::unique_ptr<dds::DriverTopicReaders<DriverResult>> results_;
  std::unique_ptr<dds::DriverTopicReaders<DriverCancel>> cancels_;
  std::unique_ptr<dds::Reader<TaskAssignment>> assignments_;
  std::unique_ptr<dds::Reader<ClassifiedEvent>> events_;
  std::unique_ptr<dds::Reader<Plan>> plans_;
  std::unique_ptr<dds::Reader<TaskStatus>> statuses_;
  std::unique_ptr<dds::Reader<LlmRequest>> llm_requests_reader_;
  std::unique_ptr<dds::Reader<LlmReply>> llm_replies_reader_;
  std::vector<TaskStatus> task_statuses_;
  std::vector<LlmRequest> llm_requests_;
  std::vector<LlmReply> llm_replies_;
};

}  // namespace comuros::testing
