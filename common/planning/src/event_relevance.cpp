#include "comuros/planning/event_relevance.h"

#include <algorithm>
#include <map>
#include <set>

#include "comuros/planning/builtin.h"
#include "comuros/planning/command_parser.h"
#include "comuros/planning/standing_orders.h"
#include "json_access.h"

namespace comuros::planning {

namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

}  // namespace

Relevance classify_event(const EventInfo& event, const World& world) {
  const Lexicon lex = world.lexicon();
  // Entities involved in unfinished goals and steps -> the goal/step ids needing them.
  std::map<std::string, std::set<std::string>> involved;
  std::vector<std::string> active;
  struct Carry {
    std::string goal, object, robot;
  };
  std::vector<Carry> carries;
  std::vector<StandingOrder> orders;
  auto note = [&](const std::string& text, const std::vector<std::string>& assignees, const std::string& id) {
    for (const auto& a : assignees) involved[a].insert(id);
    std::string actor = assignees.size() == 1 ? assignees[0] : "";
    for (const auto& g : parse_command(text, lex, actor))
      for (const auto& c : g.clauses) {
        for (const auto* name : {&c.robot, &c.object, &c.target})
          if (!name->empty() && !is_point_constant(*name)) involved[*name].insert(id);
        if (c.verb == Verb::kCarry && !c.robot.empty()) carries.push_back({id, c.object, c.robot});
      }
  };
  for (const auto& g : world.goals)
    if (is_active_status(g.status) && !g.given_up) {
      note(g.text, g.assignees, g.id);
      active.push_back(g.id);
    }
  for (const auto& s : world.steps)
    if (is_active_status(s.status)) note(s.task, s.assignees, s.id);

  // A newly found object that a standing order waits for ("each survivor"); the
  // order may be part of a goal already done (the search that found it).
  for (const auto& g : world.goals)
    for (const auto& p : parse_command(g.text, lex, g.assignees.size() == 1 ? g.assignees[0] : ""))
      for (const auto& c : p.clauses)
        if (auto order = standing_order_of(c, g.id)) orders.push_back(*order);
  if (event.has_observation && !involved.count(event.obs_object))
    if (const ObjectInfo* found = world.object(event.obs_object))
      for (const auto& order : orders)
        if (is_of_kind(*found, order.kind) && !is_named_by(*found, order.object_words))
          return {true, "it finds " + found->name + ", and " + order.goal_id + " gives " + order.object_words +
                            " to each " + order.kind + " found"};

  if (active.empty() && involved.empty()) return {false, "there are no unfinished goals or steps for it to affect"};

  // Observation contradicting an active carry: the object must ride on the carrier.
  if (event.has_observation) {
    for (const auto& c : carries)
      if (c.object == event.obs_object && !event.obs_on.empty() && event.obs_on != c.robot)
        return {true, "the observation contradicts " + c.goal + ": " + c.object + " must ride on " + c.robot +
                          "'s carrier but is observed on " + (event.obs_on == "floor" ? "the floor" : event.obs_on)};
    if (involved.count(event.obs_object)) {
      std::vector<std::string> ids(involved[event.obs_object].begin(), involved[event.obs_object].end());
      const ObjectInfo* o = world.object(event.obs_object);
      std::string moved = (o != nullptr && !event.obs_on.empty() && !o->on.empty() && o->on != event.obs_on)
                              ? " and it is no longer where the plan assumes (" + o->on + ")"
                              : "";
      return {true, "it observes " + event.obs_object + ", which " + join(ids) + " involve" + moved};
    }
  }
  std::vector<std::string> hits;
  std::set<std::string> ids;
  for (const auto& m : lex.mentions(tokenize(event.text))) {
    if (m.kind == EntityKind::kPoint || m.kind == EntityKind::kSelf) continue;
    auto it = involved.find(m.name);
    if (it == involved.end()) continue;
    if (std::find(hits.begin(), hits.end(), m.name) == hits.end()) hits.push_back(m.name);
    ids.insert(it->second.begin(), it->second.end());
  }
  if (!hits.empty())
    return {true, "it mentions " + join(hits) + ", involved in " + join(std::vector<std::string>(ids.begin(), ids.end()))};
  return {false, "it names no robot, object or place of the unfinished goals (" + join(active) +
                     ") and observes nothing they need"};
}

Expected<nlohmann::json> builtin_classify_event(const nlohmann::json& context) {
  if (!context.is_object()) return detail::invalid("context", "must be a JSON object");
  auto it = context.find("event");
  if (it == context.end() || it->is_null()) return detail::invalid("context.event", "missing");
  if (!it->is_object()) return detail::invalid("context.event", "must be an object");
  nlohmann::json wrapped = context;
  wrapped.erase("event");
  wrapped.erase("command");
  wrapped["events"] = nlohmann::json::array({*it});
  auto world = load_world(wrapped, false);
  if (!world) {
    std::string msg = world.error().message;
    const std::string from = "context.events[0]";
    if (msg.rfind(from, 0) == 0) msg = "context.event" + msg.substr(from.size());
    return make_error(world.error().code, msg);
  }
  Relevance r = classify_event(world->events.front(), *world);
  return nlohmann::json{{"relevant", r.relevant}, {"reason", r.reason}};
}

}  // namespace comuros::planning
