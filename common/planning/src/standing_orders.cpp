#include "comuros/planning/standing_orders.h"

#include <algorithm>
#include <set>

#include "comuros/planning/text.h"

namespace comuros::planning {

namespace {

std::vector<std::string> words_of(std::string_view text) {
  std::vector<std::string> words;
  for (const Token& t : tokenize(text))
    if (!t.word.empty()) words.push_back(t.word);
  return words;
}

std::string spaced(std::string name) {
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}

bool contains(const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

std::optional<StandingOrder> standing_order_of(const Clause& clause, const std::string& goal_id) {
  if (clause.verb != Verb::kGive || clause.each_kind.empty() || clause.object_words.empty()) return std::nullopt;
  return StandingOrder{goal_id, clause.robot, clause.each_kind, clause.object_words};
}

bool is_of_kind(const ObjectInfo& object, const std::string& kind) {
  if (object.name == kind || object.name.rfind(kind + "_", 0) == 0) return true;
  for (const auto& alias : object.aliases)
    if (contains(words_of(alias), kind)) return true;
  return false;
}

bool is_named_by(const ObjectInfo& object, const std::string& words) {
  const std::vector<std::string> wanted = words_of(words);
  if (words_of(spaced(object.name)) == wanted) return true;
  for (const auto& alias : object.aliases)
    if (words_of(alias) == wanted) return true;
  return false;
}

std::vector<OrderInstance> due_instances(const World& world, const StandingOrder& order,
                                         std::vector<std::string>& served, std::vector<std::string>& used) {
  // Discovery order: the events of this round first (in their order), then the rest.
  std::vector<const ObjectInfo*> recipients;
  for (const auto& ev : world.events)
    if (ev.has_observation)
      if (const ObjectInfo* o = world.object(ev.obs_object); o != nullptr && is_of_kind(*o, order.kind) &&
                                                              std::find(recipients.begin(), recipients.end(), o) == recipients.end())
        recipients.push_back(o);
  for (const auto& o : world.objects)
    if (is_of_kind(o, order.kind) && std::find(recipients.begin(), recipients.end(), &o) == recipients.end())
      recipients.push_back(&o);

  std::vector<OrderInstance> out;
  for (const ObjectInfo* recipient : recipients) {
    if (contains(served, recipient->name) || is_named_by(*recipient, order.object_words)) continue;
    served.push_back(recipient->name);
    OrderInstance instance;
    instance.target = recipient->name;
    const ObjectInfo* thing = nullptr;
    for (const auto& o : world.objects) {
      if (!is_named_by(o, order.object_words) || contains(used, o.name)) continue;
      const RobotInfo* giver = order.robot.empty() ? nullptr : world.robot(order.robot);
      const bool on_giver = giver != nullptr && (o.on == giver->name || contains(giver->carrying, o.name));
      if (!order.robot.empty() && !on_giver) continue;
      thing = &o;
      break;
    }
    const std::string giver = order.robot.empty() ? "" : order.robot + " ";
    if (thing == nullptr) {
      instance.text = giver + "give " + order.object_words + " to " + recipient->name;
      instance.problem = "there is no " + order.object_words + " left" +
                         (order.robot.empty() ? std::string() : " on " + order.robot) + " for " + recipient->name;
    } else {
      used.push_back(thing->name);
      instance.text = giver + "give " + thing->name + " to " + recipient->name;
    }
    out.push_back(std::move(instance));
  }
  return out;
}

std::optional<std::string> priority_target(std::string_view command, const Lexicon& lexicon) {
  const std::vector<Token> tokens = tokenize(command);
  std::set<std::string> words;
  for (const Token& t : tokens) words.insert(t.word);
  const bool asks_first = words.count("first") > 0 &&
                          (words.count("help") > 0 || words.count("serve") > 0 || words.count("treat") > 0 ||
                           words.count("attend") > 0);
  const bool asks_priority = words.count("prioritise") > 0 || words.count("prioritize") > 0 ||
                             words.count("priority") > 0 || asks_first;
  if (!asks_priority) return std::nullopt;
  for (const Mention& m : lexicon.mentions(tokens))
    if (m.kind == EntityKind::kObject || m.kind == EntityKind::kPlace || m.kind == EntityKind::kPoint) return m.name;
  return std::nullopt;
}

}  // namespace comuros::planning
