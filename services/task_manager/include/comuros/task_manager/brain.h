// The task manager's decisions, without DDS: commands, events, status reports
// and robot liveness in; plans, assignments, chat and mission snapshots out
// (through BrainPorts). One thread calls it (TaskManager's brain thread).
//
// Every state change is a journal record, appended before it is applied:
// record() = Journal::append, then apply(). Recovery replays the records
// through the same apply(), so a restarted task manager has exactly the state
// it had; inputs that were accepted but not fully handled (no plan, no
// Handled record) are handled again; assignments of dispatched, unfinished
// steps are sent again with the same deterministic id (<mission>/<step>),
// which agents that already have them ignore.
//
// Replanning triggers: relevant events, user commands (interrupts, changed
// intentions), a step reported FAILED (at most `max_failure_replans` times per
// goal), a robot lost (liveliness or available=false) while it has unfinished
// steps, and that robot back while goals are FAILED, were replanned infeasible
// while it was away, or wait for it (found infeasible while robots were away,
// also new commands). Irrelevant events change nothing and the chat says so.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <comuros_idl/Chat.h>
#include <comuros_idl/Event.h>
#include <comuros_idl/Llm.h>
#include <comuros_idl/Robot.h>
#include <comuros_idl/Task.h>

#include "comuros/recent_ids.h"
#include "comuros/expected.h"
#include "comuros/scenario/scenario.h"
#include "comuros/task_manager/belief.h"
#include "comuros/task_manager/chat_log.h"
#include "comuros/task_manager/history.h"
#include "comuros/task_manager/input_checks.h"
#include "comuros/task_manager/journal.h"
#include "comuros/task_manager/mission.h"
#include "comuros/task_manager/plan_reader.h"
#include "comuros/task_manager/prompt.h"
#include "comuros/task_manager/watchdog.h"

namespace comuros::task_manager {

enum class Profile { kJson, kComurosText };
Expected<Profile> parse_profile(const std::string& text);  // "json" | "comuros-text"

struct BrainOptions {
  double temperature = 0.5;
  std::chrono::milliseconds planning_timeout{60000};
  HistoryLimits history;
  Profile profile = Profile::kJson;
  int max_failure_replans = 2;
  // A freshly started task manager may hear a command before every robot's
  // first state has arrived (DDS discovery); it holds planning that long at
  // most, then plans with what it knows (unreported robots count as unavailable).
  std::chrono::milliseconds robot_discovery{10000};
  // Assignments are volatile: one written while an agent's reader had not
  // matched yet is lost. Until the robot reports a status for it, it is sent
  // again (same id; agents ignore repeats) this often.
  std::chrono::milliseconds resend_after{2000};
  // A robot that reports a failure often reports what it saw at the same time
  // (an event through the classifier, a fresher state). The failure's replan
  // waits this long for it; failures and an event arriving meanwhile are
  // replanned together, once, from the fresher belief.
  std::chrono::milliseconds failure_settle{1500};
  // What commands, robot states and statuses from other participants may be
  // (input_checks.h): longer or malformed ones are refused or dropped.
  InputLimits input_limits;
  // A step IN_PROGRESS with no sign of progress (status, a change in its
  // robots' state) for this long is flagged in the chat and the plan and the
  // user is asked for help (watchdog.h). 0 = off.
  std::chrono::milliseconds watchdog{60000};
  // Finished goals kept in the live mission (Mission::retire_finished): the
  // rest leave the plan, the planning context and the task manager's memory.
  std::size_t live_finished_goals = 10;
  // Chat messages kept in memory for the chat interface's pages (the oldest go
  // first; the journal keeps them all). The planner's history is `history`.
  std::size_t chat_kept = 1000;
  // Input ids remembered for dropping repeats (the oldest are forgotten).
  std::size_t remembered_inputs = 4096;
  // A robot's state and its task status arrive on different topics, so a step's
  // COMPLETED can overtake the state that shows its effect (the pose after the
  // move). Planning waits until every robot that just finished a step has sent
  // a state stamped after it (its agent publishes one at once), this long at most.
  std::chrono::milliseconds fresh_state_wait{1000};
};

class BrainPorts {
 public:
  virtual ~BrainPorts() = default;
  virtual Expected<LlmReply> ask_model(const LlmRequest& request, std::chrono::milliseconds timeout) = 0;
  virtual void assign(const TaskAssignment& assignment) = 0;
  virtual void chat(const ChatMessage& message) = 0;
  virtual void publish(const Plan& plan) = 0;
};

// The result of one planning round (also what `comuros plan` prints).
struct PlanningRound {
  ProposedPlan plan;
  std::vector<std::string> problems;  // errors of the last attempt; empty = valid
  std::vector<std::string> warnings;
  int attempts = 0;
  std::string failure;                // the model could not be asked (gateway down, ...)
  std::vector<std::string> model_trouble;  // failed models, fallbacks, retries and re-asks on the way (for the chat)
  bool valid() const { return failure.empty() && problems.empty(); }
};

// The chat texts that start the brain's message when a planning round gave
// no plan (the user is told why and asked for help); `comuros demo` ends a
// mission on them instead of waiting for its timeout.
inline constexpr const char* kCouldNotPlan = "I could not plan";
inline constexpr const char* kNoValidPlan = "I could not make a valid plan";
bool is_planning_failure(const std::string& chat_text);

// Builds requests for a profile and reads the replies, verifying each plan;
// asks once more with the exact problems when a plan is rejected, and once
// more with the error when the gateway's reply failed (every model of the
// chain failed: a cut-off reply, a reply that stayed invalid after repair).
class Planner {
 public:
  Planner(const scenario::Scenario& scenario, BrainOptions options) : scenario_(scenario), options_(options) {}

  using Ask = std::function<Expected<LlmReply>(const LlmRequest&)>;
  struct MissionView {
    std::set<std::string> existing_goals;        // unfinished goals
    std::set<std::string> existing_steps;
    std::map<std::string, std::string> resumable;  // robot -> unfinished goal
  };
  PlanningRound run(PlanningInput input, const MissionView& mission, const Ask& ask) const;

 private:
  const scenario::Scenario& scenario_;
  BrainOptions options_;
};

class Brain {
 public:
  Brain(const scenario::Scenario& scenario, BrainOptions options, Journal& journal, BrainPorts& ports);

  // Replays the journal (call once, before any input). Returns what the chat
  // should know about a damaged journal, if anything.
  void recover();

  void on_command(const UserCommand& command);
  void on_event(const ClassifiedEvent& event);
  void on_status(const TaskStatus& status);
  void on_robot_state(const RobotState& state);
  void on_robot_gone(const std::string& robot);
  void on_chat(const ChatMessage& message);
  // Called periodically by the service: ends a wait for robot states that ran
  // out, re-sends assignments no robot has acknowledged yet and runs the watchdog.
  void on_tick();

  const Mission& mission() const { return mission_; }
  // The journaled chat, page by page. Thread-safe (called from DDS threads).
  ChatPage chat_page(uint64_t after, std::size_t max) const { return chat_log_.page(after, max); }
  const std::string& mission_id() const { return mission_id_; }
  static std::string assignment_id(const std::string& mission_id, const std::string& step_id);

 private:
  // Appends then applies; false (and a chat message) if the journal refused it.
  bool record(journal::Record record);
  void apply(const journal::Record& record);
  void retire_finished_goals(const std::string& planned_by);  // keeps the goals that input just set
  void handle_pending(const journal::Record& record);
  void handle_pending_inputs();
  bool hold(const journal::Record& accepted);  // true: queued until the robots have reported
  bool waiting_for_robots() const;  // some robot never reported and the discovery wait is not over
  bool waiting_for_fresh_states();  // a robot finished a step and its state since has not arrived (bounded)
  std::vector<std::string> unreported_robots() const;
  void resend_unacknowledged();
  void check_watchdog();

  void handle_command(const journal::Command& command);
  void handle_event(const journal::Event& event);
  void handle_trigger(const journal::Trigger& trigger);
  // Failure triggers waiting for their settle time: handled when due (on_tick) or
  // folded into the replan of an event that comes first.
  void handle_due_failures(bool all);
  // The settling failures as events; their trigger ids into `ids`, the goals they retry into `retried`.
  nlohmann::json take_failures_json(std::vector<std::string>& ids, std::set<std::string>& retried);
  // `retried`: goals this round is asked to plan again (a failure's or a robot's return), which
  // the planning context does not mark given up.
  bool plan(const std::string& command, const nlohmann::json& events, const std::string& trigger, bool replanning,
            const std::set<std::string>& retried = {});
  // Records and sends every step that may start; human steps are returned (to
  // ask for them in the chat at the right moment). True if any was dispatched.
  bool dispatch_ready(std::vector<std::string>& human_calls);
  void call_humans(const std::vector<std::string>& step_ids);
  void dispatch();  // dispatch_ready, ask the humans, publish the plan
  void send(const Step& step, const std::string& robot);
  // A team step failed: its members still running it are stopped (not journaled: an effect,
  // like a send), so that they do not run a broken team's motion ahead of the replan's steps
  // in their queues (found by the crash test of a formation follower's driver).
  void stop_team_members(const Step& step, const std::string& why);
  void robot_lost(const std::string& robot, const std::string& why);
  // A lost robot reports again: replan failed goals, and take back from the humans the work
  // handed to them while it was away (if they have not reported it done).
  void robot_back(const std::string& robot);
  bool waited_for(const std::string& robot) const;  // a goal waits for this robot (waiting_for_robots_)
  // Unfinished goals a plan leaves (the planning context marks them "given_up"): infeasible when
  // commanded and waiting for no robot, or failed max_failure_replans times; not those in `retried`.
  std::set<std::string> given_up_goals(const std::set<std::string>& retried) const;
  // After a plan made while robots were away: its infeasible goals without steps, and the goals
  // it gave human steps (`added`: the plan's steps), wait for them (robot_back); the chat says so.
  void note_goals_waiting_for_robots(const ProposedPlan& plan, const std::set<std::string>& goals_before,
                                     const std::vector<std::string>& added, const std::string& trigger);
  void finish(const std::string& input_id);
  void accepted(const std::string& input_id);  // a command, event or trigger record: seen, not handled yet

  void publish_plan(const std::string& message);
  void make_durable();  // before every effect others see: the journal's records so far on disk
  void say(const std::string& text, const std::string& ref);
  void post(ChatRole role, const std::string& source, const std::string& text, const std::string& ref);
  std::string render(const std::vector<std::string>& step_ids, const ProposedPlan& plan,
                     const std::vector<std::string>& warnings) const;

  const scenario::Scenario& scenario_;
  std::set<std::string> robot_names_;  // the scenario's robots: states of others are dropped
  BrainOptions options_;
  Journal& journal_;
  BrainPorts& ports_;
  Belief belief_;
  Mission mission_;
  ChatHistory history_;
  ChatLog chat_log_;
  Planner planner_;
  std::string mission_id_;
  std::string last_trigger_;
  // Command, event and trigger ids accepted: the most recent ones, for dropping repeats (DDS
  // re-delivers at most a history of 256 commands or 64 events per writer).
  RecentIds seen_inputs_;
  // Accepted inputs not fully handled yet (a restart handles them; all others are done).
  std::set<std::string> unhandled_;
  std::map<std::string, int> failure_replans_;  // goal -> automatic replans after failures
  std::set<std::string> lost_;          // robots currently lost (also those that had nothing to do)
  // goal -> robots away when it was found infeasible or given to a human. Journaled (GoalsWaiting
  // records, erased on replaying robot_back triggers) so that a restarted task manager still replans them.
  std::map<std::string, std::set<std::string>> waiting_for_robots_;
  std::vector<journal::Record> pending_;  // accepted inputs held until the robots have reported
  std::chrono::steady_clock::time_point discovery_deadline_;
  bool told_waiting_ = false;
  std::map<std::string, std::chrono::steady_clock::time_point> last_sent_;  // "step/robot"
  struct StaleState {
    double status_stamp;  // the robot's clock: its state must be stamped at least this
    std::chrono::steady_clock::time_point give_up;
  };
  std::map<std::string, StaleState> stale_states_;  // robot -> since its last terminal status
  struct SettlingFailure {
    journal::Trigger trigger;
    std::chrono::steady_clock::time_point due;
  };
  std::vector<SettlingFailure> settling_;
  Watchdog watchdog_;
  uint64_t chat_seq_ = 0;
  bool replaying_ = false;
};

}  // namespace comuros::task_manager
