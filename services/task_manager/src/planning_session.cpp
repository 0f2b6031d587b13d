#include "comuros/task_manager/planning_session.h"

#include <utility>

#include "comuros/planning/text.h"
#include "comuros/planning/world.h"
#include "comuros/task_manager/planning_input.h"

namespace comuros::task_manager {

using nlohmann::json;

std::vector<Observation> observations_from(const std::string& text, const scenario::Scenario& scenario) {
  planning::Lexicon lexicon;
  for (const scenario::ObjectSpec& object : scenario.objects) lexicon.add(planning::EntityKind::kObject, object.name, object.aliases);
  const auto tokens = planning::tokenize(text);
  std::string object;
  std::string point;
  for (const planning::Mention& m : lexicon.mentions(tokens)) {
    if (m.kind == planning::EntityKind::kObject && object.empty()) object = m.name;
    if (m.kind == planning::EntityKind::kPoint && point.empty()) point = m.name;
  }
  if (object.empty()) return {};
  bool fell = false;
  for (const planning::Token& t : tokens) fell = fell || t.word == "fell" || t.word == "dropped" || t.word == "floor" || t.word == "fallen";
  Observation o;
  o.object(object);
  o.relation(fell ? "fell" : "seen");
  o.support(fell ? "floor" : "");
  if (auto p = planning::parse_point_constant(point)) {
    o.has_position(true);
    o.x(p->first);
    o.y(p->second);
  }
  return {o};
}

PlanningSession::PlanningSession(const scenario::Scenario& scenario, BrainOptions options, Planner::Ask ask)
    : scenario_(scenario), planner_(scenario, options), ask_(std::move(ask)), belief_(scenario, true) {}

bool PlanningSession::run(const std::string& command, const json& events, const std::string& origin, bool replanning) {
  auto input = make_planning_input(scenario_, belief_, mission_, nullptr, command, events);
  SessionRound session_round;
  session_round.command = command;
  session_round.events = events;
  session_round.context = planning_context(input);
  session_round.round = planner_.run(input, mission_view(mission_), ask_);
  rounds_.push_back(session_round);
  const PlanningRound& round = rounds_.back().round;
  if (!round.valid()) return false;
  // The robots start what was planned (no robots here: their steps count as running).
  for (const std::string& id : mission_.apply(round.plan, origin, replanning)) {
    mission_.mark_dispatched(id);
    const Step* step = mission_.step(id);
    for (const std::string& robot : step->assignees) {
      if (step->kind == STEP_TASK) mission_.on_status(id, robot, TASK_IN_PROGRESS, "");
      if (step->kind == STEP_STOP) mission_.on_status(id, robot, TASK_COMPLETED, "");
    }
  }
  return true;
}

bool PlanningSession::say(const std::string& command) { return run(command, json::array(), "say", false); }

bool PlanningSession::event(const std::string& text) {
  const std::string id = "event-" + std::to_string(++events_);
  const auto observations = observations_from(text, scenario_);
  belief_.on_observations(observations);
  json event = {{"id", id}, {"source", "user"}, {"text", text}};
  if (!observations.empty()) {
    const Observation& o = observations.front();
    json observation = {{"object", o.object()}, {"on", o.support()}};
    if (o.has_position()) observation["position"] = {o.x(), o.y()};
    event["observation"] = observation;
  }
  return run("", json::array({event}), id, true);
}

}  // namespace comuros::task_manager
