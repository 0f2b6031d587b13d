// The launcher's process supervision with small shell commands: prefixed
// output, depends_on order, restart policies, stopping, nothing left behind.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "comuros/launch/supervisor.h"

namespace comuros::launch {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string output;    // the services' prefixed lines
  std::string messages;  // the launcher's own
  std::chrono::milliseconds took{0};
};

std::string slurp(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  char buffer[4096];
  for (size_t n; (n = std::fread(buffer, 1, sizeof(buffer), file)) > 0;) text.append(buffer, n);
  return text;
}

// Runs `yaml` to the end (or until `stop_after`), with fast restart limits.
Outcome run(const std::string& yaml, std::optional<std::chrono::milliseconds> stop_after = std::nullopt,
            LaunchOptions options = {}) {
  Outcome outcome;
  auto project = parse_compose(yaml, "test.yaml", fs::temp_directory_path(), Variables::fixed({}));
  if (!project) {
    outcome.messages = project.error().message;
    return outcome;
  }
  options.bin_dir = "/nonexistent";  // everything from PATH (sh, sleep)
  options.limits = RestartLimits{5, 20ms, 80ms, 10s};
  std::FILE* out = std::tmpfile();
  std::FILE* messages = std::tmpfile();
  std::atomic<int> stop{0};
  std::thread stopper;
  if (stop_after) {
    stopper = std::thread([&stop, delay = *stop_after] {
      std::this_thread::sleep_for(delay);
      stop = 1;
    });
  }
  const auto begin = std::chrono::steady_clock::now();
  {
    Supervisor supervisor(*project, Variables::fixed({}), options, out, messages);
    if (Status prepared = supervisor.prepare(); !prepared) {
      outcome.messages = prepared.error().message;
    } else {
      outcome.exit_code = supervisor.run(stop);
    }
  }
  outcome.took = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - begin);
  if (stopper.joinable()) stopper.join();
  outcome.output = slurp(out);
  outcome.messages += slurp(messages);
  std::fclose(out);
  std::fclose(messages);
  return outcome;
}

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::vector<pid_t> started_pids(const std::string& messages) {
  std::vector<pid_t> pids;
  for (size_t at = messages.find("(pid "); at != std::string::npos; at = messages.find("(pid ", at + 1)) {
    pids.push_back(static_cast<pid_t>(std::stol(messages.substr(at + 5))));
  }
  return pids;
}

TEST(Supervisor, PrefixesEveryLineWithItsPaddedServiceName) {
  const Outcome outcome = run(R"(
services:
  a: {command: [sh, -c, "echo one; echo two >&2; printf 'no newline'"]}
  longer-name: {command: [sh, -c, "echo three"], depends_on: {a: {condition: service_completed_successfully}}}
)");
  EXPECT_EQ(outcome.exit_code, 0) << outcome.messages;
  EXPECT_NE(outcome.output.find("a           | one\n"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.output.find("a           | two\n"), std::string::npos) << "stderr too: " << outcome.output;
  EXPECT_NE(outcome.output.find("a           | no newline\n"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.output.find("longer-name | three\n"), std::string::npos) << outcome.output;
  EXPECT_LT(outcome.output.find("one"), outcome.output.find("three")) << "depends_on: completed first";
  EXPECT_NE(outcome.messages.find("every service has ended"), std::string::npos) << outcome.messages;
}

TEST(Supervisor, StartsInDependencyOrderWhateverTheFileOrder) {
  const Outcome outcome = run(R"(
services:
  last: {command: [sh, -c, "echo last"], depends_on: {middle: {condition: service_completed_successfully}}}
  middle: {command: [sh, -c, "echo middle"], depends_on: {first: {condition: service_completed_successfully}}}
  first: {command: [sh, -c, "echo first"]}
)");
  EXPECT_EQ(outcome.exit_code, 0) << outcome.messages;
  EXPECT_LT(outcome.output.find("| first"), outcome.output.find("| middle")) << outcome.output;
  EXPECT_LT(outcome.output.find("| middle"), outcome.output.find("| last")) << outcome.output;
}

TEST(Supervisor, OnFailureRestartsWithBackoffUpToTheLimit) {
  const Outcome outcome = run("services:\n  flaky: {command: [sh, -c, \"echo run; exit 3\"], restart: \"on-failure:2\"}\n");
  EXPECT_EQ(outcome.exit_code, 1) << "it never succeeded";
  EXPECT_EQ(count(outcome.output, "flaky | run"), 3u) << "first run + 2 restarts\n" << outcome.output;
  EXPECT_NE(outcome.messages.find("flaky exited with code 3; restarting in 0.0 s (restart: on-failure, 1/2)"),
            std::string::npos) << outcome.messages;
  EXPECT_NE(outcome.messages.find("restart: on-failure, 2/2"), std::string::npos) << outcome.messages;
  EXPECT_NE(outcome.messages.find("not restarted: gave up after 2 restarts in a row"), std::string::npos) << outcome.messages;
}

TEST(Supervisor, OnFailureLeavesASuccessAlone) {
  const Outcome outcome = run("services:\n  done: {command: [sh, -c, \"echo ok\"], restart: on-failure}\n");
  EXPECT_EQ(outcome.exit_code, 0);
  EXPECT_EQ(count(outcome.output, "done | ok"), 1u) << outcome.output;
}

TEST(Supervisor, ADependentOfAFailedServiceIsNotStarted) {
  const Outcome outcome = run(R"(
services:
  setup: {command: [sh, -c, "exit 1"]}
  app: {command: [sh, -c, "echo should-not-run"], depends_on: {setup: {condition: service_completed_successfully}}}
)");
  EXPECT_EQ(outcome.exit_code, 1);
  EXPECT_EQ(outcome.output.find("should-not-run"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.messages.find("app not started: setup (service_completed_successfully) ended without meeting it"),
            std::string::npos) << outcome.messages;
}

TEST(Supervisor, AStopRequestEndsEverythingAndLeavesNoProcess) {
  const Outcome outcome = run("services:\n  a: {command: [sleep, \"30\"], restart: always}\n  b: {command: [sleep, \"30\"]}\n",
                              400ms);
  EXPECT_EQ(outcome.exit_code, 0) << outcome.messages;
  EXPECT_LT(outcome.took, 5s);
  const auto pids = started_pids(outcome.messages);
  ASSERT_EQ(pids.size(), 2u) << outcome.messages;
  for (pid_t pid : pids) EXPECT_NE(kill(pid, 0), 0) << pid << " is still there";
  EXPECT_NE(outcome.messages.find("a stopped"), std::string::npos) << "stopping is not a crash to restart: " << outcome.messages;
}

TEST(Supervisor, AServiceIgnoringItsStopSignalIsKilledAfterItsGracePeriod) {
  const Outcome outcome = run(
      "services:\n  stubborn:\n    command: [sh, -c, \"trap '' TERM; echo armed; sleep 30\"]\n    stop_grace_period: 300ms\n",
      500ms);
  EXPECT_NE(outcome.output.find("armed"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.messages.find("stubborn did not stop within 0.3 s; killing it"), std::string::npos) << outcome.messages;
  EXPECT_LT(outcome.took, 5s);
  for (pid_t pid : started_pids(outcome.messages)) EXPECT_NE(kill(pid, 0), 0);
}

TEST(Supervisor, OnlyStartsTheChosenServices) {
  LaunchOptions options;
  options.only = {"b"};
  const Outcome outcome =
      run("services:\n  a: {command: [sh, -c, \"echo a-ran\"]}\n  b: {command: [sh, -c, \"echo b-ran\"], depends_on: [a]}\n",
          std::nullopt, options);
  EXPECT_EQ(outcome.exit_code, 0) << outcome.messages;
  EXPECT_EQ(outcome.output.find("a-ran"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.output.find("b-ran"), std::string::npos) << outcome.output;
  EXPECT_NE(outcome.messages.find("b depends on a, which is not selected: assuming it runs elsewhere"), std::string::npos);
}

TEST(Supervisor, BadSelectionsAndCommandsFailBeforeAnythingStarts) {
  LaunchOptions options;
  options.only = {"nope"};
  const Outcome unknown = run("services:\n  a: {command: [sh]}\n", std::nullopt, options);
  EXPECT_NE(unknown.messages.find("--only nope: test.yaml has no such service (services: a)"), std::string::npos)
      << unknown.messages;
  const Outcome missing = run("services:\n  a: {command: [sh]}\n  b: {command: [comuros-no-such-thing]}\n");
  EXPECT_NE(missing.messages.find("test.yaml:3: services.b.command[0]: 'comuros-no-such-thing' is neither in"),
            std::string::npos) << missing.messages;
  EXPECT_EQ(missing.messages.find("started"), std::string::npos) << "nothing started: " << missing.messages;
}

TEST(Supervisor, ProfilesKeepAServiceOutUnlessChosen) {
  const Outcome outcome =
      run("services:\n  a: {command: [sh, -c, \"echo a-ran\"]}\n  extra: {command: [sh, -c, \"echo extra-ran\"], profiles: [x]}\n");
  EXPECT_NE(outcome.output.find("a-ran"), std::string::npos);
  EXPECT_EQ(outcome.output.find("extra-ran"), std::string::npos) << outcome.output;
}

}  // namespace
}  // namespace comuros::launch
