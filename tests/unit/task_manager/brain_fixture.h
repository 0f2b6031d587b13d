// The brain under test with scripted model replies: ports that record what it
// sends, a fixture with a fresh journal and the canonical scenario's robots
// reported, and helpers that write plans in the JSON profile.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <deque>
#include <functional>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "comuros/task_manager/brain.h"
#include "test_support.h"

namespace comuros::task_manager {

namespace fs = std::filesystem;
using nlohmann::json;

struct ScriptedPorts : BrainPorts {
  std::deque<std::string> replies;
  std::vector<LlmRequest> requests;
  std::vector<TaskAssignment> assignments;
  std::vector<ChatMessage> chats;
  std::vector<Plan> plans;

  std::deque<LlmReply> full_replies;  // answered before `replies` (failures, attempts, retries)
  // When set, answers once the scripts are used up (the builtin planner: builtin_rounds.h).
  std::function<Expected<LlmReply>(const LlmRequest&)> model;

  Expected<LlmReply> ask_model(const LlmRequest& request, std::chrono::milliseconds) override {
    requests.push_back(request);
    if (!full_replies.empty()) {
      LlmReply scripted = full_replies.front();
      full_replies.pop_front();
      return scripted;
    }
    LlmReply reply;
    if (replies.empty() && model) return model(request);
    if (replies.empty()) {
      reply.ok(false);
      reply.error("no scripted reply left");
      return reply;
    }
    reply.ok(true);
    reply.content(replies.front());
    replies.pop_front();
    return reply;
  }
  void assign(const TaskAssignment& a) override { assignments.push_back(a); }
  void chat(const ChatMessage& m) override { chats.push_back(m); }
  void publish(const Plan& p) override { plans.push_back(p); }

  bool said(const std::string& text) const {
    for (const auto& m : chats)
      if (m.text().find(text) != std::string::npos) return true;
    return false;
  }
  std::string chat_dump() const {
    std::string out;
    for (const auto& m : chats) out += "\n  " + m.text();
    return out;
  }
  std::vector<std::string> assigned(const std::string& robot) const {
    std::vector<std::string> out;
    for (const auto& a : assignments)
      if (a.robot() == robot) out.push_back(a.task_id() + ":" + a.text());
    return out;
  }
};

inline std::string step_json(const std::string& id, const std::string& kind, const std::vector<std::string>& assignees,
                      const std::string& task, const std::vector<std::string>& deps, const std::string& goal,
                      const std::string& resumes = "") {
  return json({{"id", id}, {"kind", kind}, {"assignees", assignees}, {"task", task}, {"depends_on", deps},
               {"resumes", resumes}, {"goal", goal}}).dump();
}

inline std::string plan_json(const std::string& goal_id, const std::string& classification, const std::vector<std::string>& steps,
                      const std::string& reason = "", const std::string& text = "the goal") {
  std::vector<std::string> ids;
  for (const auto& s : steps) ids.push_back(json::parse(s)["id"]);
  std::string out = R"({"goals": [)" + json({{"id", goal_id}, {"text", text}, {"classification", classification},
                                              {"reason", reason}, {"steps", ids}}).dump() + R"(], "steps": [)";
  for (size_t i = 0; i < steps.size(); ++i) out += (i ? "," : "") + steps[i];
  return out + R"(], "message": "ok"})";
}

struct Fixture : ::testing::Test {
  fs::path journal_path = fs::temp_directory_path() / ("comuros-brain-" + std::to_string(getpid()) + "-" +
                                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  ScriptedPorts ports;
  std::unique_ptr<Journal> journal;
  std::unique_ptr<Brain> brain;

  void SetUp() override {
    fs::remove(journal_path);
    start();
  }
  void TearDown() override {
    brain.reset();
    journal.reset();
    std::error_code ignored;
    fs::remove(journal_path, ignored);
  }
  void start(BrainOptions options = {}) {
    brain.reset();
    journal.reset();
    auto opened = Journal::open(journal_path, JournalSync::kNone);
    ASSERT_TRUE(opened) << opened.error().message;
    journal = std::move(*opened);
    brain = std::make_unique<Brain>(testing::hardware(), options, *journal, ports);
    brain->recover();
    report_robot_states();
  }
  void report_robot_states() {
    for (const auto& spec : testing::hardware().robots) report_robot_state(spec.name);
  }
  // The robot idle and available where the scenario starts it.
  void report_robot_state(const std::string& robot) {
    const scenario::RobotSpec* spec = testing::hardware().robot(robot);
    ASSERT_NE(spec, nullptr) << robot;
    RobotState state;
    state.robot(spec->name);
    state.type(spec->type);
    Pose2D pose;
    pose.x(spec->start[0]);
    pose.y(spec->start[1]);
    pose.theta(spec->start[2]);
    state.pose(pose);
    state.mode("idle");
    state.available(true);
    if (spec->name == "robot_dog") state.carrying({"green_object"});
    brain->on_robot_state(state);
  }
  void say(const std::string& id, const std::string& text) {
    UserCommand command;
    command.id(id);
    command.kind(COMMAND_SAY);
    command.source("user");
    command.text(text);
    brain->on_command(command);
  }
  void status(const std::string& step, const std::string& robot, TaskState state, const std::string& detail = "") {
    TaskStatus s;
    s.task_id(step);
    s.robot(robot);
    s.state(state);
    s.detail(detail);
    brain->on_status(s);
  }
};

}  // namespace comuros::task_manager
