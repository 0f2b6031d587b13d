#include "comuros/task_manager/brain.h"

#include <spdlog/spdlog.h>

#include "comuros/clock.h"
#include "comuros/ids.h"
#include "comuros/task_manager/model_trouble.h"
#include "comuros/task_manager/plan_verifier.h"
#include "comuros/task_manager/planning_input.h"
#include "comuros/task_manager/records.h"
#include "comuros/task_manager/text_plan_reader.h"
#include "comuros/task_manager/text_prompt.h"
#include "comuros/text.h"

namespace comuros::task_manager {

using nlohmann::json;

namespace {

json events_json(const journal::Event& event) {
  json observations = json::array();
  for (const journal::Observation& o : event.observations()) {
    json item = {{"object", o.object()}, {"relation", o.relation()}, {"on", o.support()}};
    if (o.has_position()) item["position"] = {o.x(), o.y()};
    observations.push_back(item);
  }
  json out = {{"id", event.id()}, {"source", event.source()}, {"text", event.text()}, {"observations", observations}};
  if (!event.observations().empty()) {
    const journal::Observation& first = event.observations(0);
    json observation = {{"object", first.object()}, {"on", first.support()}};
    if (first.has_position()) observation["position"] = {first.x(), first.y()};
    out["observation"] = observation;
  }
  return json::array({out});
}

// FAILED, or replanned as infeasible (no steps; PENDING whatever its earlier steps did): a goal
// nothing works on until it is planned again.
bool left_without_work(TaskState state, const Goal& goal) {
  return state == TASK_FAILED || (state == TASK_PENDING && goal.classification == "infeasible");
}

std::string input_id(const journal::Record& record) {
  switch (record.body_case()) {
    case journal::Record::kCommand: return record.command().id();
    case journal::Record::kEvent: return record.event().id();
    case journal::Record::kTrigger: return record.trigger().id();
    default: return "";
  }
}

}  // namespace

bool is_planning_failure(const std::string& chat_text) {
  return chat_text.rfind(kCouldNotPlan, 0) == 0 || chat_text.rfind(kNoValidPlan, 0) == 0;
}

Expected<Profile> parse_profile(const std::string& text) {
  if (text == "json") return Profile::kJson;
  if (text == "comuros-text") return Profile::kComurosText;
  return make_error(ErrorCode::kInvalidArgument, "profile '" + text + "' is unknown: use json or comuros-text");
}

// --- one planning round --------------------------------------------------------

PlanningRound Planner::run(PlanningInput input, const MissionView& mission, const Ask& ask) const {
  PlanningRound round;
  PlanCheckInput check;
  std::vector<RobotNames::Robot> names;
  for (const scenario::RobotSpec& robot : scenario_.robots) {
    check.robots.insert(robot.name);
    names.push_back({robot.name, robot.aliases});
  }
  check.existing_goals = mission.existing_goals;
  check.existing_steps = mission.existing_steps;
  TextPlanInput text_input{RobotNames(names), input.command, mission.resumable, mission.existing_goals,
                           mission.existing_steps};
  for (int attempt = 0; attempt < 2; ++attempt) {
    round.attempts = attempt + 1;
    const json context = planning_context(input);
    LlmRequest request;
    request.route("planner");
    request.temperature(options_.temperature);
    request.max_tokens(options_.profile == Profile::kJson ? 2048 : 600);
    request.schema_json(options_.profile == Profile::kJson ? plan_schema().dump() : "");
    request.messages_json((options_.profile == Profile::kJson ? planning_messages(input) : text_planning_messages(input)).dump());
    request.context_json(context.dump());
    auto reply = ask(request);
    if (!reply) {
      round.failure = "the LLM gateway did not answer (" + reply.error().message + ")";
      return round;
    }
    if (!reply->ok()) {
      const std::string error = reply->error().empty() ? std::string("the model gave no answer") : reply->error();
      if (attempt + 1 < 2) {
        // A bad reply is often a one-off (cut off, garbage twice in a row):
        // ask once more, telling the model what went wrong.
        spdlog::warn("planner request failed (attempt {}), asking again: {}", attempt + 1, error);
        round.model_trouble.push_back("the first request failed (" + error + "), so I asked again");
        input.previous_problems = {"your previous answer could not be used: " + error +
                                   ". Answer again with only the JSON object, as short as the schema allows."};
        continue;
      }
      round.failure = error;
      return round;
    }
    if (const std::string trouble = describe_model_trouble(*reply); !trouble.empty()) {
      round.model_trouble.push_back(trouble);
    }
    ReadPlan read = options_.profile == Profile::kJson ? read_plan(reply->content(), check)
                                                       : read_text_plan(reply->content(), text_input);
    round.plan = read.plan;
    round.problems = read.problems;
    round.warnings.clear();
    if (round.problems.empty()) {
      Verification verification = verify_plan(read.plan, context, input.command);
      round.problems = verification.errors;
      round.warnings = verification.warnings;
    }
    if (round.problems.empty()) return round;
    spdlog::warn("plan rejected (attempt {}): {}", attempt + 1, round.problems.front());
    input.previous_problems = round.problems;
  }
  return round;
}

// --- the brain -----------------------------------------------------------------

Brain::Brain(const scenario::Scenario& scenario, BrainOptions options, Journal& journal, BrainPorts& ports)
    : scenario_(scenario),
      robot_names_([&scenario] {
        std::set<std::string> names;
        for (const scenario::RobotSpec& robot : scenario.robots) names.insert(robot.name);
        return names;
      }()),
      options_(options),
      journal_(journal),
      ports_(ports),
      belief_(scenario),
      history_(options.history),
      chat_log_(options.chat_kept),
      planner_(scenario, options),
      seen_inputs_(options.remembered_inputs),
      discovery_deadline_(std::chrono::steady_clock::now() + options.robot_discovery),
      watchdog_(options.watchdog) {}

bool Brain::hold(const journal::Record& accepted) {
  if (pending_.empty() && !waiting_for_robots() && !waiting_for_fresh_states()) return false;
  pending_.push_back(accepted);  // after earlier held inputs: order is kept
  if (!told_waiting_ && waiting_for_robots()) {
    told_waiting_ = true;
    say("Waiting for " + text::join(unreported_robots(), ", ") + " to report a state before planning.", input_id(accepted));
  }
  return true;
}

std::string Brain::assignment_id(const std::string& mission_id, const std::string& step_id) {
  return mission_id + "/" + step_id;
}

bool Brain::record(journal::Record record) {
  if (Status appended = journal_.append(record); !appended) {
    spdlog::error("{}", appended.error().message);
    say("I cannot write my journal, so I do not act on this (" + appended.error().message + ").", "");
    return false;
  }
  apply(record);
  return true;
}

void Brain::accepted(const std::string& input_id) {
  if (seen_inputs_.insert(input_id)) unhandled_.insert(input_id);
}

void Brain::apply(const journal::Record& r) {
  switch (r.body_case()) {
    case journal::Record::kHeader:
      mission_id_ = r.header().mission_id();
      break;
    case journal::Record::kCommand:
      accepted(r.command().id());
      break;
    case journal::Record::kEvent:
      accepted(r.event().id());
      if (r.event().relevant()) belief_.on_observations(observations_of(r.event()));
      break;
    case journal::Record::kTrigger: {
      accepted(r.trigger().id());
      const Step* step = mission_.step(r.trigger().step());
      if (step != nullptr && r.trigger().kind() == "failed") ++failure_replans_[step->goal];
      // The replan it triggers notes them again if need be (GoalsWaiting); what a human was
      // asked to do for them is replanned too (robot_back).
      if (r.trigger().kind() == "robot_back") {
        for (const std::string& id : r.trigger().goals()) {
          waiting_for_robots_.erase(id);
          mission_.release_human_steps(id, "no longer needed: robot " + r.trigger().robot() + " is back");
        }
      }
      break;
    }
    case journal::Record::kWaiting:
      for (const std::string& goal : r.waiting().goals()) {
        waiting_for_robots_[goal] = std::set<std::string>(r.waiting().robots().begin(), r.waiting().robots().end());
      }
      break;
    case journal::Record::kPlan:
      last_trigger_ = r.plan().origin();
      unhandled_.erase(r.plan().origin());
      mission_.apply(plan_of(r.plan()), r.plan().origin(), r.plan().supersede());
      break;
    case journal::Record::kDispatched:
      mission_.mark_dispatched(r.dispatched().step());
      break;
    case journal::Record::kStatus:
      mission_.on_status(r.status().step(), r.status().robot(), static_cast<TaskState>(r.status().state()),
                         r.status().detail());
      break;
    case journal::Record::kHumanDone:
      unhandled_.erase(r.human_done().command());
      mission_.on_human_done(r.human_done().step());
      break;
    case journal::Record::kHandled:
      unhandled_.erase(r.handled().id());
      break;
    case journal::Record::kChat: {
      const ChatMessage message = chat_message_of(r.chat());
      if (chat_log_.add(message)) history_.add({to_string(message.role()), message.source(), message.text()});
      break;
    }
    case journal::Record::BODY_NOT_SET:
      break;
  }
  if (r.has_status() || r.has_plan() || r.has_human_done()) retire_finished_goals(r.has_plan() ? r.plan().origin() : "");
}

void Brain::retire_finished_goals(const std::string& planned_by) {
  // Part of applying a record, so that recovery from the journal ends with the same live mission.
  std::set<std::string> kept;  // replanned when their robot is back: not finished
  for (auto entry = waiting_for_robots_.begin(); entry != waiting_for_robots_.end();) {
    // A waiting goal the user withdrew, or a later plan finished, waits no more.
    const TaskState state = mission_.goal(entry->first) ? mission_.goal_state(entry->first) : TASK_CANCELLED;
    if (state == TASK_COMPLETED || state == TASK_CANCELLED) {
      entry = waiting_for_robots_.erase(entry);
      continue;
    }
    kept.insert(entry->first);
    ++entry;
  }
  for (const Goal& goal : mission_.goals()) {
    // Goals of the plan being applied: Brain::plan has yet to see them (infeasible ones may wait for a robot).
    if (!planned_by.empty() && goal.origin == planned_by) kept.insert(goal.id);
  }
  const Mission::Retired retired = mission_.retire_finished(options_.live_finished_goals, kept);
  for (const std::string& goal : retired.goals) failure_replans_.erase(goal);
  for (const std::string& step : retired.steps) {
    const std::string prefix = step + "/";
    for (auto sent = last_sent_.lower_bound(prefix); sent != last_sent_.end() && sent->first.rfind(prefix, 0) == 0;) {
      sent = last_sent_.erase(sent);
    }
  }
}

void Brain::recover() {
  replaying_ = true;
  for (const journal::Record& r : journal_.recovered()) apply(r);
  replaying_ = false;
  if (!journal_.recovery_problem().empty()) say("Journal damaged: " + journal_.recovery_problem(), "");
  if (mission_id_.empty()) {
    journal::Record header;
    header.mutable_header()->set_format(1);
    header.mutable_header()->set_mission_id(unique_id("mission"));
    header.mutable_header()->set_created_unix_s(wall_now_s());
    header.mutable_header()->set_scenario(scenario_.name);
    if (!record(header)) mission_id_ = unique_id("mission-unjournaled");
    publish_plan("started");
    return;
  }
  say("I restarted and recovered the mission from my journal (" + std::to_string(journal_.recovered().size()) +
          " records: " + std::to_string(mission_.goals().size()) + " goals, " +
          std::to_string(mission_.steps().size()) + " steps); carrying on.",
      "");
  // Work that was dispatched and is not finished: send it again with the same id
  // (an agent that already has it ignores it).
  for (const Step& step : mission_.steps()) {
    if (!step.dispatched || is_terminal(step.state)) continue;
    if (step.kind == STEP_HUMAN) {
      say("Still waiting for the human (" + step.id + "): " + step.task + ". Report done when finished.", step.id);
      continue;
    }
    for (const auto& [robot, state] : step.member_states) {
      if (!is_terminal(state)) send(step, robot);
    }
  }
  publish_plan("recovered from the journal");
  // Inputs accepted before the restart but not handled yet: handled once every
  // robot has reported its state again (or before the next command or event).
  for (const journal::Record& r : journal_.recovered()) {
    const std::string id = input_id(r);
    if (!id.empty() && unhandled_.count(id) > 0) pending_.push_back(r);
  }
  journal_.release_recovered();
  dispatch();
}

std::vector<std::string> Brain::unreported_robots() const {
  std::vector<std::string> missing;
  for (const scenario::RobotSpec& robot : scenario_.robots) {
    if (!belief_.known(robot.name)) missing.push_back(robot.name);
  }
  return missing;
}

bool Brain::waiting_for_robots() const {
  return std::chrono::steady_clock::now() < discovery_deadline_ && !unreported_robots().empty();
}

bool Brain::waiting_for_fresh_states() {
  const auto now = std::chrono::steady_clock::now();
  for (auto stale = stale_states_.begin(); stale != stale_states_.end();) {
    if (now < stale->second.give_up) return true;
    spdlog::warn("{} sent no state after its last task status within {} ms; planning with its last state",
                 stale->first, options_.fresh_state_wait.count());
    stale = stale_states_.erase(stale);
  }
  return false;
}

void Brain::handle_pending_inputs() {
  if (pending_.empty() || waiting_for_robots() || waiting_for_fresh_states()) return;
  if (const auto missing = unreported_robots(); !missing.empty()) {
    say("Robot(s) " + text::join(missing, ", ") + " have not reported a state; planning without them.", "");
  }
  std::vector<journal::Record> pending;
  pending.swap(pending_);
  for (const journal::Record& r : pending) {
    if (unhandled_.count(input_id(r)) > 0) handle_pending(r);
  }
  dispatch();
}

void Brain::on_tick() {
  handle_pending_inputs();
  handle_due_failures(false);
  resend_unacknowledged();
  check_watchdog();
}

void Brain::check_watchdog() {
  bool changed = false;
  for (const Watchdog::Change& change : watchdog_.check(mission_)) {
    const Step* step = mission_.step(change.step_id);
    if (step == nullptr) continue;
    const std::string who = text::join(step->assignees, " + ");
    if (change.stalled) {
      say("Watchdog: step " + step->id + " (" + who + ": " + step->task + ") has shown no progress for " +
              std::to_string(change.quiet.count() / 1000) + " s (deadline " +
              std::to_string(watchdog_.deadline().count() / 1000) + " s). Please check on " + who +
              " and tell me how to proceed (e.g. cancel the goal, or give the step to another robot).",
          step->id);
    } else {
      say("Step " + step->id + " (" + who + ") is making progress again.", step->id);
    }
    changed = true;
  }
  if (changed) publish_plan("watchdog");
}

void Brain::resend_unacknowledged() {
  const auto now = std::chrono::steady_clock::now();
  for (const Step& step : mission_.steps()) {
    if (!step.dispatched || step.kind == STEP_HUMAN || is_terminal(step.state)) continue;
    for (const auto& [robot, state] : step.member_states) {
      if (state != TASK_PENDING || lost_.count(robot) > 0) continue;
      auto sent = last_sent_.find(step.id + "/" + robot);
      if (sent != last_sent_.end() && now - sent->second < options_.resend_after) continue;
      spdlog::info("{} has not acknowledged {} yet; sending it again", robot, step.id);
      send(step, robot);
    }
  }
}

void Brain::handle_pending(const journal::Record& r) {
  switch (r.body_case()) {
    case journal::Record::kCommand: handle_command(r.command()); break;
    case journal::Record::kEvent: handle_event(r.event()); break;
    case journal::Record::kTrigger: handle_trigger(r.trigger()); break;
    default: break;
  }
}

void Brain::finish(const std::string& id) {
  if (unhandled_.count(id) > 0) record(handled_record(id));
}

void Brain::on_chat(const ChatMessage& message) {
  if (message.id().empty() || chat_log_.contains(message.id())) return;
  journal::Record line = chat_record(message);
  // A failed append is logged, not said in the chat: that message would come back here.
  if (Status appended = journal_.append(line); !appended) spdlog::error("{}", appended.error().message);
  apply(line);
}

void Brain::on_command(const UserCommand& command) {
  handle_pending_inputs();
  if (command.id().empty() || seen_inputs_.contains(command.id())) return;  // a repeat of an accepted command
  if (Status checked = check_command(command, options_.input_limits); !checked) {
    // Refused before the journal: nothing accepted earlier changes. The text is never echoed.
    spdlog::warn("refused user command from '{}': {}", text::valid_utf8(command.source()) ? command.source() : "?",
                 checked.error().message);
    const bool id_ok = command.id().size() <= options_.input_limits.max_name_bytes && text::valid_utf8(command.id());
    say("I cannot accept this message: " + checked.error().message + ".", id_ok ? command.id() : "");
    return;
  }
  if (command.kind() == COMMAND_EVENT) return;  // events go through the classifier (comuros/event/raw)
  if (!record(command_record(command))) return;
  const std::string source = command.source().empty() ? "user" : command.source();
  if (command.kind() == COMMAND_HUMAN_DONE) {
    post(CHAT_HUMAN, source, command.text().empty() ? "done: " + command.ref() : command.text(), command.ref());
  } else {
    post(CHAT_USER, source, command.text(), command.id());
  }
  if (hold(command_record(command))) return;
  handle_command(command_record(command).command());
}

void Brain::handle_command(const journal::Command& command) {
  if (command.kind() == COMMAND_HUMAN_DONE) {
    const Step* step = mission_.step(command.ref());
    if (step != nullptr && step->kind == STEP_HUMAN && step->dispatched && !is_terminal(step->state)) {
      journal::Record done;
      done.mutable_human_done()->set_step(command.ref());
      done.mutable_human_done()->set_command(command.id());
      if (!record(done)) return;
      say("Thank you: step " + command.ref() + " is done.", command.ref());
      publish_plan("human step " + command.ref() + " done");
      dispatch();
    } else {
      say("There is no open human step '" + command.ref() + "' (report done with the id of a waiting human step).",
          command.id());
    }
    finish(command.id());
    return;
  }
  if (command.text().find_first_not_of(" \t\r\n") == std::string::npos) {
    say("I received an empty command; please say what the robots should do.", command.id());
  } else {
    plan(command.text(), json::array(), command.id(), false);
  }
  finish(command.id());
}

void Brain::on_event(const ClassifiedEvent& event) {
  handle_pending_inputs();
  if (event.id().empty() || seen_inputs_.contains(event.id())) return;
  if (Status checked = check_event(event, options_.input_limits); !checked) {
    spdlog::warn("dropped a classified event: {}", checked.error().message);
    return;
  }
  if (!record(event_record(event))) return;
  if (hold(event_record(event))) return;
  handle_event(event_record(event).event());
}

void Brain::handle_event(const journal::Event& event) {
  if (!event.relevant()) {
    say("Event from " + event.source() + " (\"" + event.text() + "\") is not relevant to the active tasks (" +
            event.reason() + "); nothing changes.",
        event.id());
  } else if (!mission_.has_goals() || (mission_.all_goals_finished() && settling_.empty())) {
    say("Event from " + event.source() + " noted; no task is active, so nothing changes.", event.id());
  } else {
    std::vector<std::string> folded;
    std::set<std::string> retried;
    json events = events_json(event);
    for (json& failure : take_failures_json(folded, retried)) events.push_back(std::move(failure));
    plan("", events, event.id(), true, retried);
    for (const std::string& id : folded) finish(id);
  }
  finish(event.id());
}

void Brain::handle_trigger(const journal::Trigger& trigger) {
  // Raised only while the robot had unfinished work, so there is always something to replan.
  json events = json::array({{{"id", trigger.id()}, {"source", trigger.robot()}, {"text", trigger.text()}}});
  plan("", events, trigger.id(), true, std::set<std::string>(trigger.goals().begin(), trigger.goals().end()));
  finish(trigger.id());
}

std::set<std::string> Brain::given_up_goals(const std::set<std::string>& retried) const {
  std::set<std::string> given_up;
  for (const Goal& goal : mission_.goals()) {
    if (retried.count(goal.id) > 0) continue;  // this round asks for it again
    if (!left_without_work(mission_.goal_state(goal.id), goal)) continue;
    // Infeasible when commanded, with no robot to wait for: the user was told why.
    const bool refused = goal.infeasible && waiting_for_robots_.count(goal.id) == 0;
    // "I stop retrying it. Tell me how to proceed."
    const auto failures = failure_replans_.find(goal.id);
    const bool retried_enough = failures != failure_replans_.end() && failures->second >= options_.max_failure_replans;
    if (refused || retried_enough) given_up.insert(goal.id);
  }
  return given_up;
}

json Brain::take_failures_json(std::vector<std::string>& ids, std::set<std::string>& retried) {
  json events = json::array();
  for (const SettlingFailure& failure : settling_) {
    const journal::Trigger& t = failure.trigger;
    events.push_back({{"id", t.id()}, {"source", t.robot()}, {"text", t.text()}});
    ids.push_back(t.id());
    retried.insert(t.goals().begin(), t.goals().end());
  }
  settling_.clear();
  return events;
}

void Brain::handle_due_failures(bool all) {
  if (settling_.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  const bool due = all || std::any_of(settling_.begin(), settling_.end(),
                                      [&](const SettlingFailure& f) { return f.due <= now; });
  if (!due) return;
  // Every failure waiting now is replanned in one round: they share the same belief.
  std::vector<std::string> ids;
  std::set<std::string> retried;
  json events = take_failures_json(ids, retried);
  plan("", events, ids.front(), true, retried);
  for (const std::string& id : ids) finish(id);
}

void Brain::on_status(const TaskStatus& status) {
  if (Status checked = check_task_status(status, options_.input_limits); !checked) {
    spdlog::warn("dropped a task status: {}", checked.error().message);
    return;
  }
  if (!mission_.accepts_status(status.task_id(), status.robot(), status.state())) return;
  // A team step fails with its first failing member; the others' failures that follow (the
  // team broken up) are the same failure, not one replan (and one of max_failure_replans) each.
  const Step* before = mission_.step(status.task_id());
  const bool already_failed = before != nullptr && is_terminal(before->state);
  if (!record(status_record(status.task_id(), status.robot(), status.state(), status.detail()))) return;
  watchdog_.on_status(status.task_id());
  if (is_terminal(status.state()) && status.stamp() > 0 && options_.fresh_state_wait.count() > 0) {
    const double seen = belief_.state_stamp(status.robot());
    if (seen < status.stamp()) {
      stale_states_[status.robot()] = {status.stamp(), std::chrono::steady_clock::now() + options_.fresh_state_wait};
    }
  }
  const Step* step = mission_.step(status.task_id());
  if (status.state() == TASK_FAILED && step != nullptr && already_failed) {
    spdlog::info("{} failed {} too (the step had ended: {})", status.robot(), step->id, to_string(step->state));
  } else if (status.state() == TASK_FAILED && step != nullptr) {
    stop_team_members(*step, status.robot() + " failed");
    const std::string what = "step " + step->id + " (" + status.robot() + ": " + step->task + ") failed: " + status.detail();
    const std::string goal = step->goal;
    if (failure_replans_[goal] < options_.max_failure_replans) {
      say(what + ". Replanning.", step->id);
      journal::Record trigger;
      trigger.mutable_trigger()->set_id(unique_id("failure"));
      trigger.mutable_trigger()->set_kind("failed");
      trigger.mutable_trigger()->set_robot(status.robot());
      trigger.mutable_trigger()->set_step(step->id);
      trigger.mutable_trigger()->set_text("robot " + status.robot() + " reports: " + what);
      trigger.mutable_trigger()->add_goals(goal);
      if (record(trigger)) {
        if (options_.failure_settle.count() <= 0 || replaying_) handle_trigger(trigger.trigger());
        else settling_.push_back({trigger.trigger(), std::chrono::steady_clock::now() + options_.failure_settle});
      }
    } else {
      say(what + ". Goal " + goal + " has failed " + std::to_string(failure_replans_[goal] + 1) +
              " times; I stop retrying it. Tell me how to proceed.",
          step->id);
    }
  }
  std::vector<std::string> human_calls;
  dispatch_ready(human_calls);  // the next step goes out before the plan sample is written
  call_humans(human_calls);
  publish_plan(status.robot() + " " + to_string(status.state()) + " " + status.task_id());
}

void Brain::on_robot_state(const RobotState& state) {
  if (Status checked = check_robot_state(state, robot_names_, options_.input_limits); !checked) {
    spdlog::warn("dropped a robot state (the last good one is kept): {}", checked.error().message);
    return;
  }
  belief_.on_robot_state(state);
  watchdog_.on_robot_state(state, mission_);
  if (auto stale = stale_states_.find(state.robot()); stale != stale_states_.end() &&
                                                      state.stamp() >= stale->second.status_stamp) {
    stale_states_.erase(stale);
  }
  handle_pending_inputs();
  if (!state.available()) {
    robot_lost(state.robot(), "reports it is not available (mode " + state.mode() + ")");
  } else if (lost_.erase(state.robot()) > 0 || waited_for(state.robot())) {
    robot_back(state.robot());
  }
}

bool Brain::waited_for(const std::string& robot) const {
  return std::any_of(waiting_for_robots_.begin(), waiting_for_robots_.end(),
                     [&](const auto& goal) { return goal.second.count(robot) > 0; });
}

void Brain::robot_back(const std::string& robot) {
  // The replan while it was gone may have failed goals only it can do: look at them again. Also
  // those it found infeasible then (an existing goal replanned as "infeasible" gets no steps and
  // is PENDING whatever its earlier steps did, so it is not FAILED; found by `comuros soak`).
  // Goals infeasible from the start (`infeasible`) only if they were found so while this robot
  // was away (waiting_for_robots_: a command given while its robot was lost); for the others
  // nothing changed. (Any robot's return replanned them once: at N = 100, robots whose states
  // came late during the start made 88 replans of the 100-robot team, for a probe "hello".)
  // Work given to a person while it was away goes back to the robots if nobody has reported it
  // done yet: a human was the last resort (found by the crash test of a formation follower's
  // driver, whose robot was lost before its step failed).
  std::vector<std::string> failed, handed_back, released;
  for (const Goal& goal : mission_.goals()) {
    const TaskState state = mission_.goal_state(goal.id);
    const auto waiting = waiting_for_robots_.find(goal.id);
    const bool waited = waiting != waiting_for_robots_.end() && waiting->second.count(robot) > 0;
    if (goal.infeasible && !waited) continue;
    if (left_without_work(state, goal)) {
      failed.push_back(goal.id);
    } else if (waited && mission_.only_humans_work_on(goal.id)) {
      handed_back.push_back(goal.id);
      for (const std::string& step : mission_.open_human_steps(goal.id)) released.push_back(step);
    }
  }
  if (failed.empty() && handed_back.empty()) return;
  journal::Record trigger;
  trigger.mutable_trigger()->set_id(unique_id("back"));
  trigger.mutable_trigger()->set_kind("robot_back");
  trigger.mutable_trigger()->set_robot(robot);
  trigger.mutable_trigger()->set_text("robot " + robot + " is back and available again");
  for (const std::string& goal : failed) trigger.mutable_trigger()->add_goals(goal);
  for (const std::string& goal : handed_back) trigger.mutable_trigger()->add_goals(goal);
  std::string text = "Robot " + robot + " is back; replanning";
  if (!failed.empty()) text += " the failed goal(s) " + text::join(failed, ", ");
  if (!failed.empty() && !handed_back.empty()) text += " and";
  if (!handed_back.empty()) {
    text += " goal(s) " + text::join(handed_back, ", ") + ", given to a human while it was away: human step(s) " +
            text::join(released, ", ") + " no longer needed, thank you";
  }
  say(text + ".", "");
  if (record(trigger)) handle_trigger(trigger.trigger());
  publish_plan("robot " + robot + " back");
  dispatch();
}

void Brain::on_robot_gone(const std::string& robot) {
  belief_.on_robot_gone(robot);
  robot_lost(robot, "is lost (its agent dropped off DDS or went silent: no comuros/robot_state from it within the lease)");
}

void Brain::robot_lost(const std::string& robot, const std::string& why) {
  stale_states_.erase(robot);  // nothing more will come from it
  if (lost_.count(robot) > 0) return;
  // Lost even with nothing to do: its step may have failed just before (the failure's
  // replan, while it is away, then finds its goal infeasible), and that goal must be
  // replanned when it is back (found by `comuros soak`).
  lost_.insert(robot);
  const auto unfinished = mission_.unfinished_steps_of(robot);
  if (unfinished.empty()) return;  // nothing depends on it now
  for (const std::string& id : unfinished) {
    const Step* step = mission_.step(id);
    if (step->dispatched && mission_.accepts_status(id, robot, TASK_FAILED)) {
      if (!record(status_record(id, robot, TASK_FAILED, "robot " + robot + " " + why))) return;
      stop_team_members(*mission_.step(id), robot + " is lost");
    }
  }
  journal::Record trigger;
  trigger.mutable_trigger()->set_id(unique_id("lost"));
  trigger.mutable_trigger()->set_kind("robot_lost");
  trigger.mutable_trigger()->set_robot(robot);
  trigger.mutable_trigger()->set_text("robot " + robot + " " + why);
  say("Robot " + robot + " " + why + "; replanning its unfinished work (" + text::join(unfinished, ", ") + ").", "");
  if (record(trigger)) handle_trigger(trigger.trigger());
  publish_plan("robot " + robot + " lost");
  dispatch();
}

bool Brain::plan(const std::string& command, const json& events, const std::string& trigger, bool replanning,
                 const std::set<std::string>& retried) {
  const PlanningInput input =
      make_planning_input(scenario_, belief_, mission_, &history_, command, events, given_up_goals(retried));
  const Planner::MissionView view = mission_view(mission_);
  PlanningRound round = planner_.run(input, view, [this](const LlmRequest& request) {
    make_durable();
    return ports_.ask_model(request, options_.planning_timeout);
  });
  const std::string what = command.empty() ? std::string("for the events") : "\"" + command + "\"";
  if (!round.failure.empty()) {
    say(std::string(kCouldNotPlan) + " " + what + " (asked the model " + std::to_string(round.attempts) +
            " times): " + round.failure +
            ". I need help: check the LLM providers (the gateway's deploy/llm.json, --llm or --llm-config) "
            "and give the command again, or tell me what to do.",
        trigger);
    return false;
  }
  if (!round.valid()) {
    std::string text = std::string(kNoValidPlan) + " " + what + " (asked the model " + std::to_string(round.attempts) +
                       " times). I need help: rephrase the command or tell me which robot should do what. Problems:";
    for (const std::string& problem : round.problems) text += "\n- " + problem;
    say(text, trigger);
    return false;
  }
  if (!round.model_trouble.empty()) {
    say("The planner model had trouble before this plan: " + text::join(round.model_trouble, "; ") + ".", trigger);
  }
  // By id, not position: applying the plan may retire finished goals (Mission::retire_finished).
  std::set<std::string> steps_before;
  for (const Step& step : mission_.steps()) steps_before.insert(step.id);
  std::set<std::string> goals_before;
  for (const Goal& goal : mission_.goals()) goals_before.insert(goal.id);
  if (!record(plan_record(round.plan, trigger, replanning))) return false;
  std::vector<std::string> added;
  for (const Step& step : mission_.steps()) {
    if (steps_before.count(step.id) == 0) added.push_back(step.id);
  }
  // The robots first: the chat and the plan sample are for watchers and can wait a moment.
  std::vector<std::string> human_calls;
  dispatch_ready(human_calls);
  say(render(added, round.plan, round.warnings), trigger);
  call_humans(human_calls);
  note_goals_waiting_for_robots(round.plan, goals_before, added, trigger);
  publish_plan(round.plan.message);
  return true;
}

void Brain::note_goals_waiting_for_robots(const ProposedPlan& plan, const std::set<std::string>& goals_before,
                                          const std::vector<std::string>& added, const std::string& trigger) {
  std::set<std::string> away;
  for (const scenario::RobotSpec& robot : scenario_.robots) {
    if (!belief_.available(robot.name)) away.insert(robot.name);
  }
  if (away.empty()) return;
  std::vector<std::string> waiting;
  auto note = [&](const Goal& goal) {
    const TaskState state = mission_.goal_state(goal.id);
    if (goal.classification != "infeasible" || (state != TASK_PENDING && state != TASK_FAILED)) return;
    waiting.push_back(goal.id);
  };
  for (const ProposedGoal& proposed : plan.goals) {
    if (const Goal* existing = mission_.goal(proposed.id)) note(*existing);  // new goals: below
  }
  for (const Goal& goal : mission_.goals()) {
    if (goals_before.count(goal.id) == 0) note(goal);
  }
  std::vector<std::string> handed;  // to a person: taken back by robot_back
  for (const std::string& id : added) {
    const Step* step = mission_.step(id);
    if (step == nullptr || step->kind != STEP_HUMAN || is_terminal(step->state)) continue;
    if (std::find(handed.begin(), handed.end(), step->goal) == handed.end()) handed.push_back(step->goal);
  }
  if (waiting.empty() && handed.empty()) return;
  const std::vector<std::string> robots(away.begin(), away.end());
  journal::Record noted;
  for (const std::string& goal : waiting) noted.mutable_waiting()->add_goals(goal);
  for (const std::string& goal : handed) noted.mutable_waiting()->add_goals(goal);
  for (const std::string& robot : robots) noted.mutable_waiting()->add_robots(robot);
  if (!record(noted)) return;
  if (!waiting.empty()) {
    say("Goal(s) " + text::join(waiting, ", ") + " wait for " + text::join(robots, ", ") +
            " to be available again; I replan them then. Tell me if you want something else instead.",
        trigger);
  }
  if (!handed.empty()) {
    say("Goal(s) " + text::join(handed, ", ") + " went to a human while " + text::join(robots, ", ") +
            (robots.size() == 1 ? " is" : " are") +
            " away; if one is back before the human reports done, I give the work back to the robots.",
        trigger);
  }
}

// Every ready step is journaled first and the journal synced once, then the
// assignments go out: one fdatasync for a dispatch, not one per step (a
// dispatch to 50 robots waited on 50 of them). A crash between the sync and
// the sends loses nothing: recovery re-sends dispatched work.
bool Brain::dispatch_ready(std::vector<std::string>& human_calls) {
  std::vector<std::string> dispatched;
  for (const std::string& id : mission_.ready_steps()) {
    if (!record(dispatched_record(id))) break;
    dispatched.push_back(id);
  }
  if (dispatched.empty()) return false;
  make_durable();
  for (const std::string& id : dispatched) {
    const Step* step = mission_.step(id);
    if (step->kind == STEP_HUMAN) {
      human_calls.push_back(step->id);
      continue;
    }
    for (const std::string& robot : step->assignees) send(*step, robot);
  }
  return true;
}

void Brain::call_humans(const std::vector<std::string>& step_ids) {
  for (const std::string& id : step_ids) {
    const Step* step = mission_.step(id);
    say("Human help needed (" + step->id + "): " + step->task + ". Report done when finished.", step->id);
  }
}

void Brain::dispatch() {
  std::vector<std::string> human_calls;
  if (!dispatch_ready(human_calls)) return;
  call_humans(human_calls);
  publish_plan("dispatched");
}

void Brain::send(const Step& step, const std::string& robot) {
  TaskAssignment assignment;
  assignment.robot(robot);
  assignment.assignment_id(assignment_id(mission_id_, step.id));
  assignment.kind(step.kind);
  assignment.task_id(step.id);
  assignment.plan_id("mission");
  assignment.team_id(step.team_id);
  assignment.text(step.kind == STEP_STOP ? "stop" : step.task);
  assignment.stamp(wall_now_s());
  assignment.resumes(step.resumes);
  last_sent_[step.id + "/" + robot] = std::chrono::steady_clock::now();
  make_durable();
  ports_.assign(assignment);
}

void Brain::stop_team_members(const Step& step, const std::string& why) {
  if (replaying_ || step.member_states.size() < 2) return;
  for (const auto& [robot, state] : step.member_states) {
    if (is_terminal(state) || lost_.count(robot) > 0) continue;
    TaskAssignment stop;
    stop.robot(robot);
    stop.assignment_id(assignment_id(mission_id_, step.id + "/stop/" + robot));
    stop.kind(STEP_STOP);
    stop.task_id(step.id + "/stop");
    stop.plan_id("mission");
    stop.team_id(step.team_id);
    stop.text("stop: " + why);
    stop.stamp(wall_now_s());
    spdlog::info("stopping {} in {} ({})", robot, step.id, why);
    make_durable();
    ports_.assign(stop);
  }
}

void Brain::publish_plan(const std::string& message) {
  Plan plan = mission_.snapshot("mission", static_cast<uint32_t>(journal_.last_seq()), last_trigger_, message);
  // A goal whose failed step waits for its replan is not failed yet: watchers
  // (`comuros demo`, the web interface) must not take it for the end.
  std::map<std::string, std::string> replanning;  // goal -> failed step
  for (const SettlingFailure& failure : settling_) {
    if (const Step* step = mission_.step(failure.trigger.step())) replanning[step->goal] = step->id;
  }
  for (PlanGoal& goal : plan.goals()) {
    const auto waiting = replanning.find(goal.id());
    if (waiting == replanning.end() || goal.state() != TASK_FAILED) continue;
    goal.state(TASK_IN_PROGRESS);
    goal.reason("step " + waiting->second + " failed; replanning");
  }
  for (PlanStep& step : plan.steps()) {
    const std::string flag = watchdog_.flag(step.id());
    if (!flag.empty()) step.detail(step.detail().empty() ? flag : flag + "; " + step.detail());
  }
  plan.stamp(wall_now_s());
  make_durable();
  ports_.publish(plan);
}

void Brain::say(const std::string& text, const std::string& ref) { post(CHAT_TASK_MANAGER, "task_manager", text, ref); }

void Brain::post(ChatRole role, const std::string& source, const std::string& text, const std::string& ref) {
  ChatMessage message;
  message.id("task_manager-" + std::to_string(++chat_seq_) + unique_id(""));
  message.stamp(wall_now_s());
  message.role(role);
  message.source(source);
  message.text(text);
  message.ref(ref);
  make_durable();
  ports_.chat(message);
}

void Brain::make_durable() {
  // The records are written already (a killed process loses none); this is for a power cut.
  if (Status synced = journal_.sync(); !synced) spdlog::error("{}", synced.error().message);
}

std::string Brain::render(const std::vector<std::string>& step_ids, const ProposedPlan& plan,
                          const std::vector<std::string>& warnings) const {
  std::string text;
  if (!plan.message.empty()) text += plan.message + "\n";
  for (const std::string& id : plan.cancel_goals) text += "Cancelled goal " + id + ".\n";
  for (const ProposedGoal& proposed : plan.goals) {
    if (proposed.classification == "infeasible") text += "Infeasible: " + proposed.text + " (" + proposed.reason + ")\n";
    // An existing goal the plan found done already (its robot did it while the task manager
    // could not see it): the builtin planner's message says only "no change needed".
    const Goal* existing = mission_.goal(proposed.id);
    if (existing != nullptr && existing->holds && mission_.goal_state(existing->id) == TASK_COMPLETED) {
      text += "Done already: " + existing->id + " " + existing->text +
              (proposed.reason.empty() ? std::string() : " (" + proposed.reason + ")") + "\n";
    }
  }
  std::set<std::string> classes;
  for (const ProposedGoal& proposed : plan.goals) classes.insert(proposed.classification);
  if (!step_ids.empty()) text += "Plan (" + text::join({classes.begin(), classes.end()}, ", ") + "):\n";
  for (const std::string& id : step_ids) {
    const Step* step = mission_.step(id);
    text += "  " + step->id + " " + text::join(step->assignees, " + ") + ": ";
    text += step->kind == STEP_STOP ? std::string("STOP") : step->task;
    if (!step->depends_on.empty()) text += "  (after " + text::join(step->depends_on, ", ") + ")";
    text += "\n";
  }
  for (const std::string& warning : warnings) text += "Note: " + warning + "\n";
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace comuros::task_manager
