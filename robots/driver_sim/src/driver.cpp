#include "comuros/driver_sim/driver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include <spdlog/spdlog.h>

#include "comuros/clock.h"
#include "comuros/text.h"
#include "number_text.h"

namespace comuros::driver_sim {

namespace {

using namespace std::chrono_literals;

constexpr size_t kRememberedResults = 1000;

enum class Param { kTarget, kName, kNumber };

struct Signature {
  const char* primitive;
  std::vector<std::pair<const char*, Param>> params;
};

const std::vector<Signature>& signatures() {
  static const std::vector<Signature> table = {
      {"walk_to", {{"target", Param::kTarget}}},
      {"go_to", {{"target", Param::kTarget}}},
      {"sit", {}},
      {"stand", {}},
      {"carry_to", {{"object", Param::kName}, {"target", Param::kTarget}}},
      {"drop_off", {{"object", Param::kName}, {"target", Param::kTarget}}},
      {"find", {{"object", Param::kName}}},
      {"pick", {{"object", Param::kName}}},
      {"take", {{"object", Param::kName}, {"from", Param::kName}}},
      {"place_on", {{"object", Param::kName}, {"target", Param::kName}}},
      // arms (on a base or fixed)
      {"reach", {{"target", Param::kTarget}}},
      {"push", {{"object", Param::kName}, {"target", Param::kTarget}}},
      // drones
      {"take_off", {}},
      {"land", {}},
      {"fly_to", {{"target", Param::kTarget}}},
      {"hover", {{"seconds", Param::kNumber}}},
      {"look", {{"object", Param::kName}}},
      {"describe", {}},
      {"search", {{"area", Param::kName}}},
      // formation team members
      {"take_slot", {{"leader", Param::kName}, {"dx", Param::kNumber}, {"dy", Param::kNumber}}},
      {"follow_in_formation",
       {{"leader", Param::kName}, {"dx", Param::kNumber}, {"dy", Param::kNumber}, {"seconds", Param::kNumber}}},
      {"formation_go_to", {{"target", Param::kTarget}}},
      {"formation_carry_to", {{"object", Param::kName}, {"target", Param::kTarget}}},
      {"push_into", {{"object", Param::kName}, {"into", Param::kName}}},
  };
  return table;
}

const Signature* signature_of(const std::string& primitive) {
  for (const Signature& s : signatures()) {
    if (primitive == s.primitive) return &s;
  }
  return nullptr;
}

std::string signature_text(const Signature& s) {
  std::string out = std::string(s.primitive) + "(";
  for (size_t i = 0; i < s.params.size(); ++i) {
    if (i > 0) out += ", ";
    const Param kind = s.params[i].second;
    out += std::string(s.params[i].first) +
           (kind == Param::kTarget ? ": point or entity name" : kind == Param::kName ? ": entity name" : ": number");
  }
  return out + ")";
}

std::string normalise(const std::string& name) {
  std::string out = text::lower(text::trim(name));
  std::replace(out.begin(), out.end(), ' ', '_');
  std::replace(out.begin(), out.end(), '-', '_');
  if (text::starts_with(out, "the_")) out = out.substr(4);
  return out;
}


std::string where_is(const EntityState& object) {
  const std::string& s = object.support();
  if (s == "floor") return "on the floor at " + point_text(object.x(), object.y());
  if (text::starts_with(s, "held:")) return "held by " + s.substr(5);
  return "on " + s;
}

}  // namespace

std::string Target::text() const { return is_point ? point_text(x, y) : name; }

std::optional<Target> parse_point_text(const std::string& raw) {
  std::string t = text::trim(raw);
  if (!t.empty() && (t.front() == '(' || t.front() == '[')) t = t.substr(1);
  if (!t.empty() && (t.back() == ')' || t.back() == ']')) t.pop_back();
  std::replace(t.begin(), t.end(), ',', ' ');
  const char* begin = t.c_str();
  char* end = nullptr;
  const double x = std::strtod(begin, &end);
  if (end == begin) return std::nullopt;
  const char* second = end;
  const double y = std::strtod(second, &end);
  if (end == second) return std::nullopt;
  if (!text::trim(end).empty()) return std::nullopt;
  if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
  Target target;
  target.is_point = true;
  target.x = x;
  target.y = y;
  return target;
}

Capabilities Capabilities::from_spec(const scenario::RobotSpec& spec) {
  Capabilities c;
  c.can_fly = spec.flag("can_fly");
  c.fixed_base = spec.flag("fixed_base");
  c.has_posture = c.can_fly || spec.type == "quadruped" ||
                  spec.type_definition.value("properties", nlohmann::json::object()).contains("sit_time_s");
  c.has_arm = spec.flag("has_arm");
  c.arm_reach_m = spec.property("arm_reach_m", c.has_arm ? 0.4 : 0.0);
  c.reach_time_s = spec.property("reach_time_s", c.reach_time_s);
  c.push_speed_mps = spec.property("push_speed_mps", c.push_speed_mps);
  if (!(c.push_speed_mps > 0.0)) c.push_speed_mps = 0.2;
  c.take_off_time_s = spec.property("take_off_time_s", c.take_off_time_s);
  c.land_time_s = spec.property("land_time_s", c.land_time_s);
  c.has_carrier = spec.flag("has_carrier");
  c.speed_mps = spec.property("speed_mps", c.speed_mps);
  if (!(c.speed_mps > 0.0)) c.speed_mps = 0.5;
  c.approach_distance_m = spec.property("approach_distance_m", c.approach_distance_m);
  c.camera_range_m = spec.property("camera_range_m", 0.0);
  c.sit_time_s = spec.property("sit_time_s", c.sit_time_s);
  c.stand_time_s = spec.property("stand_time_s", c.stand_time_s);
  c.pick_time_s = spec.property("pick_time_s", c.pick_time_s);
  c.place_time_s = spec.property("place_time_s", c.place_time_s);
  c.search_lane_spacing_m = spec.property("search_lane_spacing_m", c.search_lane_spacing_m);
  const auto primitives = spec.type_definition.value("primitives", nlohmann::json::array());
  for (const auto& p : primitives) {
    if (p.is_object() && p.contains("name") && p["name"].is_string()) {
      const std::string name = p["name"].get<std::string>();
      if (signature_of(name) != nullptr) c.primitives.push_back(name);
    }
  }
  if (c.primitives.empty()) {
    if (spec.type == "quadruped") c.primitives = {"walk_to", "sit", "stand", "carry_to"};
    else if (spec.type == "diff_drive_arm") c.primitives = {"go_to", "find", "pick", "place_on"};
    else c.primitives = {"go_to", "find"};
  }
  return c;
}

// ---------------------------------------------------------------------------
// Life cycle

Driver::Driver(const scenario::Scenario& scenario, const std::string& robot, WorldPort& port, FeedbackSink feedback)
    : scenario_(scenario), robot_(robot), port_(port), feedback_(std::move(feedback)) {
  const scenario::RobotSpec* spec = scenario_.robot(robot_);
  if (spec == nullptr) throw std::invalid_argument("robot '" + robot_ + "' is not in scenario " + scenario_.name);
  caps_ = Capabilities::from_spec(*spec);
  team_ = scenario_.team_of(robot_);
  if (team_ != nullptr) {
    auto geometry = formation::Geometry::from(*team_);
    if (!geometry) throw std::invalid_argument(geometry.error().message);
    geometry_ = std::move(*geometry);
  }
  worker_ = std::thread([this] { worker(); });
  feedback_thread_ = std::thread([this] { feedback_loop(); });
}

Driver::~Driver() {
  shutdown("driver stopping");
  if (worker_.joinable()) worker_.join();
  if (feedback_thread_.joinable()) feedback_thread_.join();
}

bool Driver::shutdown(const std::string& reason, std::chrono::milliseconds timeout) {
  bool running = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    running = current_.has_value();
  }
  wake_.notify_all();
  stop_cv_.notify_all();
  if (running) cancel("", reason);
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!ended_.wait_for(lock, timeout, [&] { return !current_.has_value(); })) return false;
  }
  if (worker_.joinable()) worker_.join();
  if (feedback_thread_.joinable()) feedback_thread_.join();
  return true;
}

std::string Driver::running_goal() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_ ? current_->goal.goal_id() : "";
}

// ---------------------------------------------------------------------------
// Goals and cancels

void Driver::submit(const DriverGoal& goal, Reply reply) {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::string& id = goal.goal_id();
  if (stopping_) {
    lock.unlock();
    DriverResult stopping = result(DRIVER_REJECTED, robot_ + "'s driver is stopping");
    stopping.goal_id(id);
    reply(stopping);
    return;
  }
  if (id.empty()) {
    lock.unlock();
    reply(result(DRIVER_REJECTED, "goal_id is empty: every goal needs a unique id"));
    return;
  }
  if (auto cached = results_.find(id); cached != results_.end()) {
    const bool resuming = goal.resume() && cached->second.code() == DRIVER_CANCELLED;
    if (!resuming && !(current_ && current_->goal.goal_id() == id)) {
      DriverResult copy = cached->second;
      lock.unlock();
      reply(copy);
      return;
    }
  }
  if (current_) {
    if (current_->goal.goal_id() == id) {
      current_->replies.push_back(std::move(reply));  // a repeat: answered with the same result
      return;
    }
    const std::string busy_with = current_->goal.goal_id();
    lock.unlock();
    DriverResult busy = result(DRIVER_REJECTED, "busy with goal " + busy_with);
    busy.goal_id(id);
    reply(busy);
    return;
  }
  current_ = Job{goal, {}};
  current_->replies.push_back(std::move(reply));
  job_pending_ = true;
  cancel_ = false;
  cancel_reason_.clear();
  progress_ = nullptr;
  lock.unlock();
  wake_.notify_all();
  stop_cv_.notify_all();  // the feedback loop: a goal runs now
}

void Driver::cancel(const std::string& goal_id, const std::string& reason) {
  std::string running;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool matches = current_ && (goal_id.empty() || goal_id == current_->goal.goal_id());
    if (!matches && !goal_id.empty()) return;  // a goal that is not running here
    if (matches) {
      running = current_->goal.goal_id();
      cancel_ = true;
      cancel_reason_ = reason.empty() ? "requested" : reason;
    }
  }
  send_halt();
  if (running.empty()) return;
  // The halt may have overtaken a move that was being sent: halt again until the goal ends.
  for (int attempt = 0; attempt < 8; ++attempt) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (ended_.wait_for(lock, 250ms, [&] { return !current_ || current_->goal.goal_id() != running; })) return;
    }
    send_halt();
  }
  spdlog::warn("{}: goal {} did not end after cancel", robot_, running);
}

void Driver::send_halt() {
  std::lock_guard<std::mutex> lock(halt_mutex_);
  WorldCommand command;
  command.robot(robot_);
  command.op(WORLD_HALT);
  auto reply = port_.call(command, 2s);
  if (!reply) spdlog::warn("{}: halt not confirmed: {}", robot_, reply.error().message);
}

bool Driver::cancel_requested() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cancel_;
}

DriverResult Driver::cancelled_result() const {
  std::string reason;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    reason = cancel_reason_;
  }
  return result(DRIVER_CANCELLED, "cancelled: " + reason, pose_values());
}

void Driver::worker() {
  for (;;) {
    DriverGoal goal;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return job_pending_ || (stopping_ && !current_); });
      if (!job_pending_) return;
      job_pending_ = false;
      goal = current_->goal;
    }
    DriverResult outcome = execute(goal);
    outcome.robot(robot_);
    outcome.goal_id(goal.goal_id());
    std::vector<Reply> replies;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      results_[goal.goal_id()] = outcome;
      result_order_.push_back(goal.goal_id());
      while (result_order_.size() > kRememberedResults) {
        results_.erase(result_order_.front());
        result_order_.pop_front();
      }
      replies = std::move(current_->replies);
      current_.reset();
      cancel_ = false;
      progress_ = nullptr;
    }
    if (feedback_) {
      DriverFeedback last;
      last.robot(robot_);
      last.goal_id(goal.goal_id());
      last.progress(outcome.code() == DRIVER_OK ? 1.0 : 0.0);
      last.detail(outcome.message());
      last.stamp(wall_now_s());
      feedback_(last);
    }
    spdlog::info("{}: goal {} {} -> {} {}", robot_, goal.goal_id(), goal.primitive(), static_cast<int>(outcome.code()),
                 outcome.message());
    for (Reply& reply : replies) reply(outcome);
    ended_.notify_all();
  }
}

void Driver::feedback_loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_ || current_) {
    if (!current_) {
      // Nothing runs: sleep until a goal is submitted or the driver stops
      // (it woke every 500 ms for nothing; docs/performance.md, "Idle wake-ups, session 7").
      stop_cv_.wait(lock, [&] { return stopping_ || current_.has_value(); });
      continue;
    }
    stop_cv_.wait_for(lock, 500ms);
    if (!current_ || job_pending_ || !feedback_) continue;
    const std::string id = current_->goal.goal_id();
    auto fn = progress_;
    lock.unlock();
    std::pair<double, std::string> progress{0.0, "starting"};
    if (fn) progress = fn();
    DriverFeedback feedback;
    feedback.robot(robot_);
    feedback.goal_id(id);
    feedback.progress(std::clamp(progress.first, 0.0, 1.0));
    feedback.detail(progress.second);
    feedback.stamp(wall_now_s());
    feedback_(feedback);
    lock.lock();
  }
}

void Driver::set_progress(std::function<std::pair<double, std::string>()> fn) {
  std::lock_guard<std::mutex> lock(mutex_);
  progress_ = std::move(fn);
}

void Driver::set_timed_progress(double start, double duration, const std::string& label, double instant_fraction) {
  set_progress([this, start, duration, label, instant_fraction] {
    auto now = state();
    const double elapsed = now ? now->sim_time() - start : 0.0;
    return std::make_pair(duration > 0.0 ? elapsed / duration : instant_fraction, label);
  });
}

DriverResult Driver::result(DriverResultCode code, std::string message, std::vector<Arg> values) const {
  DriverResult out;
  out.robot(robot_);
  out.code(code);
  out.message(std::move(message));
  out.values(std::move(values));
  return out;
}

std::vector<Arg> Driver::pose_values() const {
  auto world = state();
  if (!world) return {};
  const EntityState* self = find_entity(*world, robot_);
  if (self == nullptr) return {};
  return {point_arg("pose", self->x(), self->y()), number_arg("theta", self->theta())};
}

// ---------------------------------------------------------------------------
// Execution

DriverResult Driver::execute(const DriverGoal& goal) {
  std::string primitive = goal.primitive();
  std::vector<Arg> args = goal.args();
  bool resumed = false;
  if (goal.resume()) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (saved_ && resumes_saved(*saved_, goal)) {
      primitive = saved_->primitive;
      if (args.empty()) args = saved_->args;
      resumed = true;
    }
  }
  if (primitive.empty()) {
    return result(DRIVER_REJECTED, goal.resume() ? "nothing to resume: no cancelled primitive is saved"
                                                 : "primitive is empty");
  }
  DriverResult outcome = run_primitive(primitive, args, goal.goal_id());
  if (resumed && outcome.code() == DRIVER_OK) outcome.message("resumed " + primitive + ": " + outcome.message());
  std::lock_guard<std::mutex> lock(mutex_);
  if (outcome.code() == DRIVER_CANCELLED) {
    saved_ = Saved{goal.goal_id(), primitive, args};
  } else if (resumed && outcome.code() != DRIVER_REJECTED) {
    saved_.reset();  // consumed; other goals in between (a recovery) leave it in place
  }
  return outcome;
}

bool Driver::resumes_saved(const Saved& saved, const DriverGoal& goal) {
  if (!goal.primitive().empty() && goal.primitive() != saved.primitive) return false;
  if (goal.args().empty()) return true;
  if (goal.args().size() != saved.args.size()) return false;
  for (std::size_t i = 0; i < saved.args.size(); ++i) {
    const Arg& a = goal.args()[i];
    const Arg& b = saved.args[i];
    if (a.name() != b.name() || a.kind() != b.kind() || a.text() != b.text() || a.number() != b.number() ||
        a.x() != b.x() || a.y() != b.y() || a.flag() != b.flag()) {
      return false;
    }
  }
  return true;
}

DriverResult Driver::run_primitive(const std::string& primitive, const std::vector<Arg>& args,
                                   const std::string& goal_id) {
  (void)goal_id;
  const Signature* sig = signature_of(primitive);
  const bool offered = std::find(caps_.primitives.begin(), caps_.primitives.end(), primitive) != caps_.primitives.end();
  if (sig == nullptr || !offered) {
    std::vector<std::string> expected;
    for (const std::string& p : caps_.primitives) {
      if (const Signature* s = signature_of(p)) expected.push_back(signature_text(*s));
    }
    const scenario::RobotSpec* spec = scenario_.robot(robot_);
    return result(DRIVER_REJECTED, "unknown primitive '" + primitive + "' for " + robot_ + " (" +
                                       (spec ? spec->type : std::string("?")) +
                                       "); expected one of: " + text::join(expected, ", "));
  }
  const std::string usage = "expected " + signature_text(*sig);
  // Bind arguments: by name, or by position when unnamed.
  std::vector<const Arg*> bound(sig->params.size(), nullptr);
  size_t position = 0;
  for (const Arg& arg : args) {
    if (arg.kind() == ARG_NONE) continue;
    if (arg.name().empty()) {
      while (position < bound.size() && bound[position] != nullptr) ++position;
      if (position >= bound.size()) return result(DRIVER_REJECTED, "too many arguments for " + primitive + "; " + usage);
      bound[position++] = &arg;
      continue;
    }
    bool known = false;
    for (size_t i = 0; i < sig->params.size(); ++i) {
      if (arg.name() == sig->params[i].first) {
        bound[i] = &arg;
        known = true;
      }
    }
    if (!known) return result(DRIVER_REJECTED, "unexpected argument '" + arg.name() + "' for " + primitive + "; " + usage);
  }
  std::vector<Target> values;
  for (size_t i = 0; i < sig->params.size(); ++i) {
    const auto& [param_name, param] = sig->params[i];
    const Arg* arg = bound[i];
    if (arg == nullptr) return result(DRIVER_REJECTED, std::string("missing argument '") + param_name + "'; " + usage);
    Target t;
    if (param == Param::kNumber) {
      if (arg->kind() != ARG_NUMBER || !std::isfinite(arg->number())) {
        return result(DRIVER_REJECTED, std::string("argument '") + param_name + "' must be a finite number; " + usage);
      }
      t.number = arg->number();
    } else if (arg->kind() == ARG_POINT && param == Param::kTarget) {
      t.is_point = true;
      t.x = arg->x();
      t.y = arg->y();
      if (!std::isfinite(t.x) || !std::isfinite(t.y)) {
        return result(DRIVER_REJECTED, std::string("argument '") + param_name + "' is not a finite point; " + usage);
      }
    } else if (arg->kind() == ARG_STRING && !text::trim(arg->text()).empty()) {
      auto point = param == Param::kTarget ? parse_point_text(arg->text()) : std::nullopt;
      if (point) {
        t = *point;
      } else {
        t.name = resolve_name(arg->text());
      }
    } else {
      return result(DRIVER_REJECTED, std::string("argument '") + param_name + "' has the wrong kind; " + usage);
    }
    values.push_back(t);
  }
  if (primitive == "walk_to") return move(values[0], "walking");
  if (primitive == "go_to") return move(values[0], "driving");
  if (primitive == "sit") return posture("sitting");
  if (primitive == "stand") return posture("standing");
  if (primitive == "carry_to") return carry(values[0].name, values[1]);
  if (primitive == "drop_off") return drop_off(values[0].name, values[1]);
  if (primitive == "search") return search(values[0].name);
  if (primitive == "find") return find(values[0].name);
  if (primitive == "pick") return pick(values[0].name);
  if (primitive == "take") return take(values[0].name, values[1].name);
  if (primitive == "place_on") return place(values[0].name, values[1].name);
  if (primitive == "reach") return reach(values[0]);
  if (primitive == "push") return push(values[0].name, values[1]);
  if (primitive == "take_off") return posture("flying");
  if (primitive == "land") return posture("landed");
  if (primitive == "fly_to") return fly_to(values[0]);
  if (primitive == "hover") return hover(values[0].number);
  if (primitive == "look") return find(values[0].name);
  if (primitive == "describe") return describe();
  if (primitive == "take_slot") return take_slot(values[0].name, values[1].number, values[2].number);
  if (primitive == "formation_go_to") return formation_move(values[0], "", goal_id);
  if (primitive == "formation_carry_to") return formation_move(values[1], values[0].name, goal_id);
  if (primitive == "push_into") return push_into(values[0].name, values[1].name);
  if (primitive == "follow_in_formation") {
    return follow(values[0].name, values[1].number, values[2].number, values[3].number);
  }
  return result(DRIVER_REJECTED, "primitive '" + primitive + "' is not implemented");
}

std::string Driver::resolve_name(const std::string& raw) const {
  const std::string name = text::trim(raw);
  auto world = state();
  if (world) {
    if (find_entity(*world, name) != nullptr) return name;
    for (const EntityState& e : world->entities()) {
      if (normalise(e.name()) == normalise(name)) return e.name();
    }
  }
  const std::string wanted = normalise(name);
  if (wanted == "floor") return "floor";
  auto matches = [&](const std::vector<std::string>& aliases) {
    return std::any_of(aliases.begin(), aliases.end(), [&](const std::string& a) { return normalise(a) == wanted; });
  };
  for (const auto& r : scenario_.robots) {
    if (matches(r.aliases)) return r.name;
  }
  for (const auto& o : scenario_.objects) {
    if (matches(o.aliases)) return o.name;
  }
  for (const auto& p : scenario_.places) {
    if (matches(p.aliases)) return p.name;
  }
  return name;
}

std::chrono::milliseconds Driver::timeout_for(double sim_seconds) const {
  double scale = 1.0;
  if (auto world = state(); world && world->time_scale() > 0.0) scale = world->time_scale();
  const double wall = sim_seconds / scale;
  return std::chrono::milliseconds(static_cast<int64_t>(std::max(30.0, 3.0 * wall + 15.0) * 1000.0));
}

Expected<WorldReply> Driver::world(WorldCommand command, std::chrono::milliseconds timeout) {
  if (cancel_requested()) return make_error(ErrorCode::kCancelled, "cancelled");
  command.robot(robot_);
  return port_.call(command, timeout);
}

DriverResult Driver::outcome_of(const Expected<WorldReply>& reply, const std::string& doing) {
  if (cancel_requested()) return cancelled_result();
  if (!reply) {
    return result(reply.error().code == ErrorCode::kTimeout ? DRIVER_TIMEOUT : DRIVER_FAILED,
                  "the world simulation did not answer while " + doing + ": " + reply.error().message, pose_values());
  }
  if (!reply->ok()) return result(DRIVER_FAILED, reply->error(), pose_values());
  return result(DRIVER_OK, "", pose_values());
}

DriverResult Driver::move(const Target& target, const std::string& verb) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* self = find_entity(*world_state, robot_);
  if (self == nullptr) return result(DRIVER_FAILED, robot_ + " is not in the world state");
  double x = target.x;
  double y = target.y;
  double stop = 0.0;
  if (!target.is_point) {
    if (target.name == robot_) return result(DRIVER_REJECTED, robot_ + " cannot go to itself");
    const EntityState* entity = find_entity(*world_state, target.name);
    if (entity == nullptr) {
      return result(DRIVER_REJECTED, "unknown target '" + target.name + "': not a robot, object or place of the world");
    }
    x = entity->x();
    y = entity->y();
    stop = caps_.approach_distance_m;
  }
  const double start_remaining = std::max(1e-6, std::hypot(x - self->x(), y - self->y()) - stop);
  const std::string label = verb + " to " + target.text() + (target.is_point ? "" : " " + point_text(x, y));
  set_progress([this, x, y, stop, start_remaining, label] {
    auto now = state();
    const EntityState* me = now ? find_entity(*now, robot_) : nullptr;
    if (me == nullptr) return std::make_pair(0.0, label);
    const double remaining = std::max(0.0, std::hypot(x - me->x(), y - me->y()) - stop);
    return std::make_pair(1.0 - remaining / start_remaining, label + ": " + fmt(remaining) + " m to go");
  });
  WorldCommand command;
  command.op(WORLD_MOVE_TO);
  command.x(x);
  command.y(y);
  command.stop_distance(stop);
  DriverResult out = outcome_of(world(command, timeout_for(start_remaining / caps_.speed_mps)), label);
  if (out.code() == DRIVER_OK) out.message("arrived at " + target.text());
  return out;
}

DriverResult Driver::posture(const std::string& wanted) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* self = find_entity(*world_state, robot_);
  if (self == nullptr) return result(DRIVER_FAILED, robot_ + " is not in the world state");
  if (self->posture() == wanted) return result(DRIVER_OK, "already " + wanted, pose_values());
  const double duration = wanted == "sitting"   ? caps_.sit_time_s
                          : wanted == "standing" ? caps_.stand_time_s
                          : wanted == "flying"   ? caps_.take_off_time_s
                                                 : caps_.land_time_s;
  const double start = world_state->sim_time();
  const std::string label = wanted == "sitting"   ? "sitting down"
                            : wanted == "standing" ? "standing up"
                            : wanted == "flying"   ? "taking off"
                                                   : "landing";
  set_timed_progress(start, duration, label, 0.0);
  WorldCommand command;
  command.op(WORLD_SET_POSTURE);
  command.posture(wanted);
  DriverResult out = outcome_of(world(command, timeout_for(duration)), label);
  if (out.code() == DRIVER_OK) out.message(wanted);
  return out;
}

DriverResult Driver::carry(const std::string& object, const Target& target) {
  auto before = state();
  if (!before) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* item = find_entity(*before, object);
  if (item == nullptr || item->kind() != "object") {
    return result(DRIVER_REJECTED, "unknown object '" + object + "'");
  }
  if (item->support() != robot_) {
    return result(DRIVER_FAILED, object + " is not on my carrier (it is " + where_is(*item) + ")", pose_values());
  }
  DriverResult moved = move(target, "carrying " + object);
  if (moved.code() != DRIVER_OK) return moved;
  // The arrival reply follows the state of the same step; wait for one more to be sure.
  const double t0 = state() ? state()->sim_time() : 0.0;
  auto after = port_.wait_newer(t0, 1000ms);
  if (!after) after = state();
  const EntityState* now = after ? find_entity(*after, object) : nullptr;
  if (now == nullptr || now->support() != robot_) {
    return result(DRIVER_FAILED,
                  object + " is no longer on my carrier" + (now ? " (it is " + where_is(*now) + ")" : std::string()),
                  pose_values());
  }
  return result(DRIVER_OK, "carried " + object + " to " + target.text(), pose_values());
}

DriverResult Driver::drop_off(const std::string& object, const Target& target) {
  DriverResult carried = carry(object, target);
  if (carried.code() != DRIVER_OK) return carried;
  WorldCommand command;
  command.op(WORLD_PLACE_ON);
  command.object(object);
  command.target("floor");
  DriverResult out = outcome_of(world(command, timeout_for(1.0)), "leaving " + object);
  if (out.code() == DRIVER_OK) out.message("left " + object + " at " + target.text());
  return out;
}

DriverResult Driver::find(const std::string& object) {
  if (caps_.camera_range_m <= 0.0) return result(DRIVER_FAILED, robot_ + " has no camera");
  set_progress([] { return std::make_pair(0.5, std::string("looking around")); });
  WorldCommand command;
  command.op(WORLD_LOOK);
  auto reply = world(command, 10s);
  DriverResult out = outcome_of(reply, "looking");
  if (out.code() != DRIVER_OK) return out;
  for (const EntityState& seen : reply->seen()) {
    if (seen.name() != object) continue;
    std::vector<Arg> values{point_arg("position", seen.x(), seen.y()), string_arg("support", seen.support())};
    return result(DRIVER_OK, object + " seen " + where_is(seen), std::move(values));
  }
  return result(DRIVER_FAILED, object + " not seen (camera range " + fmt(caps_.camera_range_m) + " m)", pose_values());
}

DriverResult Driver::pick(const std::string& object) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  if (const EntityState* item = find_entity(*world_state, object); item && item->support() == "held:" + robot_) {
    return result(DRIVER_OK, "already holding " + object, pose_values());
  }
  const double start = world_state->sim_time();
  const double duration = caps_.pick_time_s;
  set_progress([this, start, duration, object] {
    auto now = state();
    const double elapsed = now ? now->sim_time() - start : 0.0;
    return std::make_pair(duration > 0.0 ? elapsed / duration : 0.0, "picking " + object);
  });
  WorldCommand command;
  command.op(WORLD_PICK);
  command.object(object);
  DriverResult out = outcome_of(world(command, timeout_for(duration)), "picking " + object);
  if (out.code() == DRIVER_OK) out.message("picked " + object);
  return out;
}

DriverResult Driver::take(const std::string& object, const std::string& from) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* item = find_entity(*world_state, object);
  if (item != nullptr && item->support() != from && item->support() != "held:" + robot_) {
    return result(DRIVER_REJECTED, object + " is not on " + from + " (it is on " +
                                       (item->support().empty() ? std::string("the floor") : item->support()) + ")");
  }
  return pick(object);  // the world takes it from wherever it lies, if the arm reaches it
}

DriverResult Driver::place(const std::string& object, const std::string& target) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  if (const EntityState* item = find_entity(*world_state, object); item && item->support() == target) {
    return result(DRIVER_OK, object + " is already on " + target, pose_values());
  }
  const double start = world_state->sim_time();
  const double duration = caps_.place_time_s;
  const std::string label = "placing " + object + " on " + target;
  set_timed_progress(start, duration, label, 0.0);
  WorldCommand command;
  command.op(WORLD_PLACE_ON);
  command.object(object);
  command.target(target);
  DriverResult out = outcome_of(world(command, timeout_for(duration)), label);
  if (out.code() == DRIVER_OK) out.message("placed " + object + " on " + target);
  return out;
}

// ---------------------------------------------------------------------------
// Drones, arms that reach and push, formation members

Expected<std::pair<double, double>> Driver::locate(const Target& target) const {
  if (target.is_point) return std::make_pair(target.x, target.y);
  auto world_state = state();
  if (!world_state) return make_error(ErrorCode::kUnavailable, "no world state received yet");
  const EntityState* entity = find_entity(*world_state, target.name);
  if (entity == nullptr) {
    return make_error(ErrorCode::kNotFound,
                      "unknown target '" + target.name + "': not a robot, object or place of the world");
  }
  return std::make_pair(entity->x(), entity->y());
}

Expected<std::pair<double, double>> Driver::slot_of(const std::string& leader, double dx, double dy) const {
  auto world_state = state();
  if (!world_state) return make_error(ErrorCode::kUnavailable, "no world state received yet");
  if (leader == robot_) return make_error(ErrorCode::kInvalidArgument, robot_ + " cannot be its own leader");
  const EntityState* lead = find_entity(*world_state, leader);
  if (lead == nullptr || lead->kind() != "robot") {
    return make_error(ErrorCode::kNotFound, "unknown leader '" + leader + "': not a robot of the world");
  }
  const double c = std::cos(lead->theta());
  const double s = std::sin(lead->theta());
  return std::make_pair(lead->x() + c * dx - s * dy, lead->y() + s * dx + c * dy);
}

bool Driver::wait_sim(double seconds) {
  auto now = state();
  if (!now) return false;
  const double until = now->sim_time() + std::max(0.0, seconds);
  double last = now->sim_time();
  while (last < until) {
    if (cancel_requested()) return false;
    auto next = port_.wait_newer(last, 2000ms);
    if (!next) return false;  // the world stalled
    last = next->sim_time();
  }
  return !cancel_requested();
}

DriverResult Driver::fly_to(const Target& target) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* self = find_entity(*world_state, robot_);
  if (self == nullptr) return result(DRIVER_FAILED, robot_ + " is not in the world state");
  if (self->posture() != "flying") {  // a flight starts with a take-off
    DriverResult up = posture("flying");
    if (up.code() != DRIVER_OK) return up;
  }
  return move(target, "flying");
}

// A lawnmower pattern over the area's shape (lanes along x, `search_lane_spacing_m`
// apart), or a pass over its position when it has no size. What the camera sees
// on the way is reported by the watcher, not by this primitive.
DriverResult Driver::search(const std::string& area) {
  if (caps_.camera_range_m <= 0.0) return result(DRIVER_FAILED, robot_ + " has no camera to search with");
  const scenario::PlaceSpec* place = nullptr;
  for (const scenario::PlaceSpec& p : scenario_.places)
    if (p.name == area) place = &p;
  if (place == nullptr) return result(DRIVER_REJECTED, "unknown area '" + area + "': not a place of the world");
  std::vector<std::pair<double, double>> waypoints;
  const double cx = place->position[0];
  const double cy = place->position[1];
  if (!place->size) {
    waypoints.emplace_back(cx, cy);
  } else {
    const double half_x = (*place->size)[0] / 2.0;
    const double half_y = (*place->size)[1] / 2.0;
    const double spacing = std::max(0.1, caps_.search_lane_spacing_m);
    const int lanes = std::max(1, static_cast<int>(std::ceil((*place->size)[1] / spacing)));
    for (int lane = 0; lane < lanes; ++lane) {
      const double y = lanes == 1 ? cy : cy - half_y + (2.0 * half_y) * lane / (lanes - 1);
      const bool forward = lane % 2 == 0;
      waypoints.emplace_back(forward ? cx - half_x : cx + half_x, y);
      waypoints.emplace_back(forward ? cx + half_x : cx - half_x, y);
    }
  }
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    Target point;
    point.is_point = true;
    point.x = waypoints[k].first;
    point.y = waypoints[k].second;
    DriverResult leg = fly_to(point);
    if (leg.code() != DRIVER_OK) {
      if (leg.code() == DRIVER_CANCELLED) return leg;
      leg.message("search of " + area + " stopped at waypoint " + std::to_string(k + 1) + " of " +
                  std::to_string(waypoints.size()) + ": " + leg.message());
      return leg;
    }
  }
  return result(DRIVER_OK, "searched " + area + " (" + std::to_string(waypoints.size()) + " waypoints)", pose_values());
}

DriverResult Driver::hover(double seconds) {
  if (!(seconds >= 0.0) || seconds > 3600.0) return result(DRIVER_REJECTED, "hover seconds must be in [0, 3600]");
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* self = find_entity(*world_state, robot_);
  if (self == nullptr) return result(DRIVER_FAILED, robot_ + " is not in the world state");
  if (self->posture() != "flying") return result(DRIVER_FAILED, robot_ + " is not flying; it must take off to hover");
  const double start = world_state->sim_time();
  set_progress([this, start, seconds] {
    auto now = state();
    const double elapsed = now ? now->sim_time() - start : 0.0;
    return std::make_pair(seconds > 0.0 ? elapsed / seconds : 1.0, std::string("hovering"));
  });
  if (!wait_sim(seconds)) {
    if (cancel_requested()) return cancelled_result();
    return result(DRIVER_TIMEOUT, "the world simulation stopped advancing while hovering", pose_values());
  }
  return result(DRIVER_OK, "hovered " + fmt(seconds) + " s", pose_values());
}

DriverResult Driver::describe() {
  if (caps_.camera_range_m <= 0.0) return result(DRIVER_FAILED, robot_ + " has no camera");
  set_progress([] { return std::make_pair(0.5, std::string("looking around")); });
  WorldCommand command;
  command.op(WORLD_LOOK);
  auto reply = world(command, 10s);
  DriverResult out = outcome_of(reply, "looking");
  if (out.code() != DRIVER_OK) return out;
  std::vector<std::string> parts;
  for (const EntityState& seen : reply->seen()) {
    if (seen.kind() == "object") parts.push_back(seen.name() + " " + where_is(seen));
    else if (seen.kind() == "robot") parts.push_back("robot " + seen.name() + " at " + point_text(seen.x(), seen.y()));
    else parts.push_back("place " + seen.name() + " at " + point_text(seen.x(), seen.y()));
  }
  const std::string description = parts.empty() ? std::string("nothing within ") + fmt(caps_.camera_range_m) + " m"
                                                : text::join(parts, "; ");
  return result(DRIVER_OK, "I see: " + description,
                {string_arg("description", description), number_arg("count", static_cast<double>(parts.size()))});
}

DriverResult Driver::reach(const Target& target) {
  if (!caps_.has_arm) return result(DRIVER_FAILED, robot_ + " has no arm");
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* self = find_entity(*world_state, robot_);
  if (self == nullptr) return result(DRIVER_FAILED, robot_ + " is not in the world state");
  auto point = locate(target);
  if (!point) return result(DRIVER_REJECTED, point.error().message);
  const double distance = std::hypot(point->first - self->x(), point->second - self->y());
  if (distance > caps_.arm_reach_m + 1e-6) {
    return result(DRIVER_FAILED, target.text() + " is " + fmt(distance) + " m away; " + robot_ + "'s arm reaches " +
                                     fmt(caps_.arm_reach_m) + " m",
                  pose_values());
  }
  const double start = world_state->sim_time();
  const double duration = caps_.reach_time_s;
  const std::string label = "reaching to " + target.text();
  set_timed_progress(start, duration, label, 1.0);
  if (!wait_sim(duration)) {
    if (cancel_requested()) return cancelled_result();
    return result(DRIVER_TIMEOUT, "the world simulation stopped advancing while " + label, pose_values());
  }
  return result(DRIVER_OK, "reached " + target.text(), {point_arg("tool", point->first, point->second)});
}

DriverResult Driver::push(const std::string& object, const Target& target) {
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  const EntityState* item = find_entity(*world_state, object);
  if (item == nullptr || item->kind() != "object") return result(DRIVER_REJECTED, "unknown object '" + object + "'");
  auto point = locate(target);
  if (!point) return result(DRIVER_REJECTED, point.error().message);
  const auto [x, y] = *point;
  const double start_distance = std::max(1e-6, std::hypot(x - item->x(), y - item->y()));
  const std::string label = "pushing " + object + " to " + target.text();
  set_progress([this, object, x, y, start_distance, label] {
    auto now = state();
    const EntityState* it = now ? find_entity(*now, object) : nullptr;
    if (it == nullptr) return std::make_pair(0.0, label);
    const double remaining = std::hypot(x - it->x(), y - it->y());
    return std::make_pair(1.0 - remaining / start_distance, label + ": " + fmt(remaining) + " m to go");
  });
  WorldCommand command;
  command.op(WORLD_MOVE_TO);  // with an object: a push
  command.object(object);
  command.x(x);
  command.y(y);
  DriverResult out = outcome_of(world(command, timeout_for(start_distance / caps_.push_speed_mps)), label);
  if (out.code() == DRIVER_OK) {
    out.message("pushed " + object + " to " + target.text());
    out.values({point_arg("position", x, y)});
  }
  return out;
}

DriverResult Driver::take_slot(const std::string& leader, double dx, double dy) {
  auto slot = slot_of(leader, dx, dy);
  if (!slot) return result(DRIVER_REJECTED, slot.error().message);
  Target point;
  point.is_point = true;
  point.x = slot->first;
  point.y = slot->second;
  DriverResult out = move(point, "taking the formation slot");
  if (out.code() == DRIVER_OK) out.message("in slot (" + fmt(dx) + ", " + fmt(dy) + ") of " + leader + " at " + point.text());
  return out;
}

DriverResult Driver::follow(const std::string& leader, double dx, double dy, double seconds) {
  if (!(seconds >= 0.0) || seconds > 3600.0) return result(DRIVER_REJECTED, "seconds must be in [0, 3600]");
  auto world_state = state();
  if (!world_state) return result(DRIVER_FAILED, "no world state received yet");
  if (auto slot = slot_of(leader, dx, dy); !slot) return result(DRIVER_REJECTED, slot.error().message);
  const double start = world_state->sim_time();
  const std::string label = "following " + leader + " at (" + fmt(dx) + ", " + fmt(dy) + ")";
  set_progress([this, start, seconds, label] {
    auto now = state();
    const double elapsed = now ? now->sim_time() - start : 0.0;
    return std::make_pair(seconds > 0.0 ? elapsed / seconds : 1.0, label);
  });
  constexpr double kSlotTolerance = 0.05;
  double last = start;
  while (last - start < seconds) {
    if (cancel_requested()) return cancelled_result();
    auto now = state();
    const EntityState* self = now ? find_entity(*now, robot_) : nullptr;
    auto slot = slot_of(leader, dx, dy);
    if (self == nullptr || !slot) return result(DRIVER_FAILED, "lost the leader " + leader, pose_values());
    if (std::hypot(slot->first - self->x(), slot->second - self->y()) > kSlotTolerance) {
      // Chase the slot where it is now; the next round aims at where it has moved to.
      WorldCommand command;
      command.op(WORLD_MOVE_TO);
      command.x(slot->first);
      command.y(slot->second);
      command.stop_distance(0.0);
      const double gap = std::hypot(slot->first - self->x(), slot->second - self->y());
      auto reply = world(command, timeout_for(gap / caps_.speed_mps));
      if (cancel_requested()) return cancelled_result();
      if (!reply) {
        return result(DRIVER_TIMEOUT, "the world simulation did not answer while " + label + ": " + reply.error().message,
                      pose_values());
      }
      if (!reply->ok()) return result(DRIVER_FAILED, reply->error(), pose_values());
    }
    auto next = port_.wait_newer(state() ? state()->sim_time() : last, 2000ms);
    if (!next) return result(DRIVER_TIMEOUT, "the world simulation stopped advancing while " + label, pose_values());
    last = next->sim_time();
  }
  return result(DRIVER_OK, "followed " + leader + " for " + fmt(seconds) + " s", pose_values());
}

}  // namespace comuros::driver_sim
