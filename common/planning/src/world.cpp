#include "comuros/planning/world.h"

#include <algorithm>
#include <cmath>

#include "json_access.h"

namespace comuros::planning {

using detail::at_index;
using detail::at_key;
using detail::invalid;
using nlohmann::json;

double RobotInfo::number(const char* key, double fallback) const {
  auto it = properties.find(key);
  if (it != properties.end() && it->is_number()) return it->get<double>();
  return fallback;
}

const RobotInfo* World::robot(const std::string& name) const {
  for (const auto& r : robots)
    if (r.name == name) return &r;
  return nullptr;
}
const ObjectInfo* World::object(const std::string& name) const {
  for (const auto& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}
const PlaceInfo* World::place(const std::string& name) const {
  for (const auto& p : places)
    if (p.name == name) return &p;
  return nullptr;
}
const StepInfo* World::step(const std::string& id) const {
  for (const auto& s : steps)
    if (s.id == id) return &s;
  return nullptr;
}

std::optional<Point> World::position_of(const std::string& name) const {
  if (auto p = parse_point_constant(name)) return *p;
  if (const auto* r = robot(name)) return r->pose;
  if (const auto* pl = place(name)) return pl->position;
  if (const auto* o = object(name)) {
    if (o->on.rfind("held:", 0) == 0) {
      if (const auto* h = robot(o->on.substr(5))) return h->pose;
    } else if (const auto* carrier = robot(o->on)) {
      return carrier->pose;
    }
    if (o->position) return o->position;
    for (const auto& r : robots)
      for (const auto& c : r.carrying)
        if (c == name && o->on.empty()) return r.pose;
    return std::nullopt;
  }
  return std::nullopt;
}

Lexicon World::lexicon() const {
  Lexicon lex;
  for (const auto& r : robots) lex.add(EntityKind::kRobot, r.name, r.aliases);
  for (const auto& o : objects) lex.add(EntityKind::kObject, o.name, o.aliases);
  for (const auto& p : places) lex.add(EntityKind::kPlace, p.name, p.aliases);
  return lex;
}

bool is_active_status(const std::string& status) {
  return status != "COMPLETED" && status != "CANCELLED" && status != "SUPERSEDED";
}

Expected<RobotInfo> load_robot(const json& j, const std::string& where, bool need_primitives) {
  RobotInfo r;
  if (!j.is_object()) return invalid(where, "must be an object");
  if (auto e = detail::get_string(j, where, "name", r.name, true)) return *e;
  if (r.name.empty()) return invalid(at_key(where, "name"), "must not be empty");
  if (auto e = detail::get_string(j, where, "type", r.type, false)) return *e;
  if (auto e = detail::get_string_list(j, where, "aliases", r.aliases, false)) return *e;
  if (auto it = j.find("properties"); it != j.end() && !it->is_null()) {
    if (!it->is_object()) return invalid(at_key(where, "properties"), "must be an object");
    r.properties = *it;
  }
  const json* prims = nullptr;
  if (auto e = detail::get_array(j, where, "primitives", prims, need_primitives)) return *e;
  if (prims != nullptr) {
    auto p = parse_primitives(*prims, at_key(where, "primitives"));
    if (!p) return p.error();
    r.primitives = std::move(*p);
  }
  if (auto it = j.find("state"); it != j.end() && !it->is_null()) {
    std::string sw = at_key(where, "state");
    const json& s = *it;
    if (!s.is_object()) return invalid(sw, "must be an object");
    if (auto e = detail::get_point(s, sw, "pose", r.pose, false)) return *e;
    if (auto pose = s.find("pose"); pose != s.end() && pose->is_array() && pose->size() == 3 && (*pose)[2].is_number()) {
      r.theta = (*pose)[2].get<double>();
    }
    if (auto d = s.find("descriptors"); d != s.end() && !d->is_null()) {
      if (!d->is_object()) return invalid(at_key(sw, "descriptors"), "must be an object");
      if (auto e = detail::get_string(*d, at_key(sw, "descriptors"), "posture", r.posture, false)) return *e;
    }
    if (auto e = detail::get_string_list(s, sw, "carrying", r.carrying, false)) return *e;
    if (auto e = detail::get_string_list(s, sw, "holding", r.holding, false)) return *e;
    if (auto e = detail::get_bool(s, sw, "busy", r.busy, false)) return *e;
    if (auto e = detail::get_bool(s, sw, "available", r.available, false)) return *e;
    if (auto e = detail::get_string(s, sw, "current_step", r.current_step, false)) return *e;
  }
  return r;
}

namespace {

template <typename F>
std::optional<Error> each(const json& ctx, const char* key, F&& f) {
  const json* arr = nullptr;
  if (auto e = detail::get_array(ctx, "context", key, arr, false)) return e;
  if (arr == nullptr) return std::nullopt;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    std::string w = at_index(at_key("context", key), i);
    if (!(*arr)[i].is_object()) return invalid(w, "must be an object");
    if (auto e = f((*arr)[i], w)) return e;
  }
  return std::nullopt;
}

// Teams become robot-like entries whose state follows from their members':
// the pose of the formation centre (the leader's pose less its slot), available
// when every member is, busy when any member is. What rests in a container the
// team carries rides on the team.
std::optional<Error> load_teams(const json& ctx, World& w) {
  const json* teams = nullptr;
  if (auto e = detail::get_array(ctx, "context", "teams", teams, false)) return e;
  if (teams == nullptr) return std::nullopt;
  for (std::size_t i = 0; i < teams->size(); ++i) {
    const std::string where = at_index("context.teams", i);
    auto team = load_robot((*teams)[i], where, false);
    if (!team) return team.error();
    if (w.robot(team->name) != nullptr) return invalid(where, "duplicate robot or team '" + team->name + "'");
    if (auto e = detail::get_string_list((*teams)[i], where, "members", team->members, true)) return e;
    if (auto e = detail::get_string((*teams)[i], where, "leader", team->leader, true)) return e;
    if (team->members.size() < 2) return invalid(at_key(where, "members"), "a team needs two or more members");
    std::string common_step;
    bool first = true;
    for (const std::string& name : team->members) {
      const RobotInfo* member = w.robot(name);
      if (member == nullptr) return invalid(at_key(where, "members"), "'" + name + "' is not in context.robots");
      team->available = team->available && member->available;
      team->busy = team->busy || member->busy;
      if (first) common_step = member->current_step;
      else if (common_step != member->current_step) common_step.clear();
      first = false;
    }
    team->current_step = common_step;
    const RobotInfo* leader = w.robot(team->leader);
    if (leader == nullptr || std::find(team->members.begin(), team->members.end(), team->leader) == team->members.end()) {
      return invalid(at_key(where, "leader"), "'" + team->leader + "' is not one of the members");
    }
    if (leader->pose) {
      double dx = 0.0;
      double dy = 0.0;
      if (auto slots = (*teams)[i].find("slots"); slots != (*teams)[i].end() && slots->is_object()) {
        if (auto s = slots->find(team->leader); s != slots->end() && s->is_array() && s->size() == 2 &&
                                                (*s)[0].is_number() && (*s)[1].is_number()) {
          dx = (*s)[0].get<double>();
          dy = (*s)[1].get<double>();
        }
      }
      const double c = std::cos(leader->theta);
      const double s = std::sin(leader->theta);
      team->pose = Point{leader->pose->first - (c * dx - s * dy), leader->pose->second - (s * dx + c * dy)};
      team->theta = leader->theta;
    }
    w.robots.push_back(std::move(*team));
  }
  // Objects in a container ride on what carries the container.
  for (ObjectInfo& o : w.objects) {
    const ObjectInfo* under = w.object(o.on);
    if (under != nullptr && w.robot(under->on) != nullptr) {
      o.on = under->on;
      o.position.reset();
    }
  }
  return std::nullopt;
}

}  // namespace

Expected<World> load_world(const json& ctx, bool need_primitives) {
  World w;
  if (!ctx.is_object()) return invalid("context", "must be a JSON object");
  if (auto e = detail::get_string(ctx, "context", "command", w.command, false)) return *e;
  if (auto e = detail::get_bool(ctx, "context", "humans", w.humans, false)) return *e;
  const json* intents = nullptr;
  if (auto e = detail::get_array(ctx, "context", "intents", intents, false)) return *e;
  if (intents != nullptr) {
    for (std::size_t i = 0; i < intents->size(); ++i) {
      const std::string where = at_index("context.intents", i);
      IntentInfo intent;
      if (auto e = detail::get_string_list((*intents)[i], where, "phrases", intent.phrases, true)) return *e;
      if (auto e = detail::get_string((*intents)[i], where, "means", intent.means, false)) return *e;
      if (auto e = detail::get_bool((*intents)[i], where, "cancels_latest", intent.cancels_latest, false)) return *e;
      w.intents.push_back(std::move(intent));
    }
  }
  const json* robots = nullptr;
  if (auto e = detail::get_array(ctx, "context", "robots", robots, need_primitives)) return *e;
  if (robots != nullptr) {
    for (std::size_t i = 0; i < robots->size(); ++i) {
      auto r = load_robot((*robots)[i], at_index("context.robots", i), need_primitives);
      if (!r) return r.error();
      if (w.robot(r->name) != nullptr) return invalid(at_index("context.robots", i), "duplicate robot '" + r->name + "'");
      w.robots.push_back(std::move(*r));
    }
  }
  auto err = each(ctx, "objects", [&](const json& o, const std::string& wh) -> std::optional<Error> {
    ObjectInfo obj;
    if (auto e = detail::get_string(o, wh, "name", obj.name, true)) return e;
    if (auto e = detail::get_string_list(o, wh, "aliases", obj.aliases, false)) return e;
    double mass = -1;
    if (auto e = detail::get_number(o, wh, "mass_kg", mass, false)) return e;
    if (mass >= 0) obj.mass_kg = mass;
    if (auto e = detail::get_point(o, wh, "position", obj.position, false)) return e;
    if (auto e = detail::get_string(o, wh, "on", obj.on, false)) return e;
    w.objects.push_back(std::move(obj));
    return std::nullopt;
  });
  if (err) return *err;
  err = each(ctx, "places", [&](const json& o, const std::string& wh) -> std::optional<Error> {
    PlaceInfo p;
    if (auto e = detail::get_string(o, wh, "name", p.name, true)) return e;
    if (auto e = detail::get_string_list(o, wh, "aliases", p.aliases, false)) return e;
    if (auto e = detail::get_point(o, wh, "position", p.position, false)) return e;
    w.places.push_back(std::move(p));
    return std::nullopt;
  });
  if (err) return *err;
  err = each(ctx, "goals", [&](const json& o, const std::string& wh) -> std::optional<Error> {
    GoalInfo g;
    if (auto e = detail::get_string(o, wh, "id", g.id, true)) return e;
    if (auto e = detail::get_string(o, wh, "text", g.text, true)) return e;
    if (auto e = detail::get_string(o, wh, "status", g.status, false)) return e;
    if (auto e = detail::get_string_list(o, wh, "assignees", g.assignees, false)) return e;
    if (auto e = detail::get_bool(o, wh, "given_up", g.given_up, false)) return e;
    w.goals.push_back(std::move(g));
    return std::nullopt;
  });
  if (err) return *err;
  err = each(ctx, "steps", [&](const json& o, const std::string& wh) -> std::optional<Error> {
    StepInfo s;
    if (auto e = detail::get_string(o, wh, "id", s.id, true)) return e;
    if (auto e = detail::get_string(o, wh, "goal", s.goal, false)) return e;
    if (auto e = detail::get_string(o, wh, "task", s.task, true)) return e;
    if (auto e = detail::get_string(o, wh, "status", s.status, false)) return e;
    if (auto e = detail::get_string_list(o, wh, "assignees", s.assignees, false)) return e;
    w.steps.push_back(std::move(s));
    return std::nullopt;
  });
  if (err) return *err;
  err = each(ctx, "events", [&](const json& o, const std::string& wh) -> std::optional<Error> {
    EventInfo ev;
    if (auto e = detail::get_string(o, wh, "id", ev.id, false)) return e;
    if (auto e = detail::get_string(o, wh, "source", ev.source, false)) return e;
    if (auto e = detail::get_string(o, wh, "text", ev.text, true)) return e;
    if (auto it = o.find("observation"); it != o.end() && !it->is_null()) {
      std::string ow = at_key(wh, "observation");
      if (!it->is_object()) return invalid(ow, "must be an object or null");
      ev.has_observation = true;
      if (auto e = detail::get_string(*it, ow, "object", ev.obs_object, true)) return e;
      if (auto e = detail::get_string(*it, ow, "on", ev.obs_on, false)) return e;
      if (auto e = detail::get_point(*it, ow, "position", ev.obs_position, false)) return e;
    }
    w.events.push_back(std::move(ev));
    return std::nullopt;
  });
  if (err) return *err;
  if (auto e = load_teams(ctx, w)) return *e;
  if (auto it = ctx.find("planner"); it != ctx.end() && it->is_object()) {
    double limit = static_cast<double>(w.node_limit);
    if (auto e = detail::get_number(*it, "context.planner", "node_limit", limit, false)) return *e;
    if (limit < 1) return invalid("context.planner.node_limit", "must be at least 1");
    w.node_limit = static_cast<std::size_t>(limit);
  }
  return w;
}

void apply_observations(World& world) {
  for (const auto& ev : world.events) {
    if (!ev.has_observation) continue;
    for (auto& o : world.objects) {
      if (o.name != ev.obs_object) continue;
      o.on = ev.obs_on.empty() ? (ev.obs_position ? "floor" : o.on) : ev.obs_on;
      if (ev.obs_position) o.position = ev.obs_position;
      o.observed = true;
    }
  }
}

}  // namespace comuros::planning
