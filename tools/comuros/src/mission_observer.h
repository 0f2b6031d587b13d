// Watches a running system from the outside over DDS: the mission (Plan
// snapshots), the chat, services, robots and the simulated world. Used by
// `comuros demo` to drive and judge a scenario.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "comuros/dds/reader.h"
#include "comuros/dds/topics.h"
#include "comuros/scenario/scenario.h"

namespace comuros::cli {

struct ChatRecord {
  double stamp;
  std::string role;
  std::string source;
  std::string text;
  std::string ref;
};

class MissionObserver {
 public:
  MissionObserver(dds::Participant& participant, std::function<void(const ChatMessage&)> on_chat);

  std::set<std::string> ready_services() const;
  // Whether the process `pid` announced service `name` ready (a restarted
  // service is ready when its new pid is; the killed one's sample may linger).
  bool ready_with_pid(const std::string& name, long pid) const;
  std::set<std::string> robots_with_state() const;
  std::map<std::string, RobotState> robots() const;
  std::vector<ClassifiedEvent> classified_events() const;
  // The latest plan, with the goals (and their steps) that left the live plan
  // since this observer started, as last seen (Mission::retire_finished).
  std::optional<Plan> plan() const;
  // The latest plan as the task manager sent it (the live mission only).
  std::optional<Plan> live_plan() const;
  std::optional<WorldState> world() const;
  std::vector<ChatRecord> chat() const;
  // The task manager's first "I could not plan ..." message (it tells the
  // user why and asks for help: a demo has nobody to give it), if any.
  std::optional<ChatRecord> planning_failure() const;

  // Each goal's classifications in the order this observer saw them: as commanded,
  // then each different one a replan gave it (a goal joins a sequential recovery).
  std::vector<std::string> classifications_of(const std::string& goal_id) const;

  // Goals created by this command (origin), with their states.
  std::vector<PlanGoal> goals_of(const std::string& command_id) const;
  // Each failed success check, described; empty when all hold.
  std::vector<std::string> failed_checks(const scenario::Scenario& scenario) const;

 private:
  void on_plan(const Plan& plan);

  mutable std::mutex mutex_;
  std::map<std::string, std::string> services_;  // name -> state
  std::map<std::string, std::set<long>> ready_pids_;  // name -> pids that said ready
  std::map<std::string, RobotState> robots_;
  std::vector<ClassifiedEvent> classified_;
  std::optional<Plan> plan_;
  std::vector<PlanGoal> retired_goals_;
  std::vector<PlanStep> retired_steps_;
  std::map<std::string, std::vector<std::string>> classifications_;  // goal -> as seen, in order
  std::optional<WorldState> world_;
  std::vector<ChatRecord> chat_;
  std::set<std::string> chat_ids_;
  std::function<void(const ChatMessage&)> on_chat_;

  dds::Reader<ServiceStatus> services_reader_;
  dds::Reader<RobotState> robots_reader_;
  dds::Reader<Plan> plan_reader_;
  dds::Reader<WorldState> world_reader_;
  dds::Reader<ChatMessage> chat_reader_;
  dds::Reader<ClassifiedEvent> classified_reader_;
};

}  // namespace comuros::cli
