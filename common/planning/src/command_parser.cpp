#include "comuros/planning/command_parser.h"

#include <algorithm>
#include <set>

namespace comuros::planning {

namespace {

struct VerbPhrase {
  std::vector<std::string> words;
  Verb verb;
};

const std::vector<VerbPhrase>& verb_phrases() {
  static const std::vector<VerbPhrase> phrases = [] {
    std::vector<VerbPhrase> v = {
        {{"go", "back", "to"}, Verb::kGo},    {{"come", "back", "to"}, Verb::kGo}, {{"walk", "back", "to"}, Verb::kGo},
        {{"go", "to"}, Verb::kGo},            {{"walk", "to"}, Verb::kGo},         {{"move", "to"}, Verb::kGo},
        {{"navigate", "to"}, Verb::kGo},      {{"drive", "to"}, Verb::kGo},        {{"head", "to"}, Verb::kGo},
        {{"return", "to"}, Verb::kGo},        {{"come", "to"}, Verb::kGo},         {{"travel", "to"}, Verb::kGo},
        {{"goto"}, Verb::kGo},                {{"approach"}, Verb::kGo},           {{"go"}, Verb::kGo},
        {{"walk"}, Verb::kGo},                {{"move"}, Verb::kGo},               {{"return"}, Verb::kGo},
        {{"carry"}, Verb::kCarry},            {{"bring"}, Verb::kCarry},           {{"transport"}, Verb::kCarry},
        {{"deliver"}, Verb::kCarry},          {{"take"}, Verb::kTake},            {{"unload"}, Verb::kTake},
        {{"pick", "up"}, Verb::kPick},       {{"pick"}, Verb::kPick},
        {{"grab"}, Verb::kPick},              {{"grasp"}, Verb::kPick},            {{"lift"}, Verb::kPick},
        {{"place"}, Verb::kPlace},            {{"put"}, Verb::kPlace},             {{"drop"}, Verb::kPlace},
        {{"load"}, Verb::kPlace},             {{"sit", "down"}, Verb::kSit},       {{"sit"}, Verb::kSit},
        {{"lie", "down"}, Verb::kSit},        {{"stand", "up"}, Verb::kStand},     {{"get", "up"}, Verb::kStand},
        {{"stand"}, Verb::kStand},            {{"look", "for"}, Verb::kFind},      {{"search", "for"}, Verb::kFind},
        {{"find"}, Verb::kFind},              {{"locate"}, Verb::kFind},           {{"stop"}, Verb::kStop},
        {{"push"}, Verb::kPush},              {{"halt"}, Verb::kStop},              {{"freeze"}, Verb::kStop},
        {{"give"}, Verb::kGive},              {{"hand", "over"}, Verb::kGive},     {{"hand"}, Verb::kGive},
        {{"leave"}, Verb::kGive},             {{"drop", "off"}, Verb::kGive},
        {{"search"}, Verb::kSearch},          {{"survey"}, Verb::kSearch},         {{"scan"}, Verb::kSearch},
        {{"sweep"}, Verb::kSearch},
    };
    std::stable_sort(v.begin(), v.end(), [](const VerbPhrase& a, const VerbPhrase& b) {
      return a.words.size() > b.words.size();
    });
    return v;
  }();
  return phrases;
}

// Words that carry no meaning for argument extraction.
bool is_filler(const std::string& w) {
  static const std::set<std::string> fillers = {
      "the", "a", "an", "to", "on", "onto", "into", "in", "at", "of", "your", "my", "its", "their", "back", "that",
      "which", "is", "are", "already", "kept", "placed", "lying", "please", "now", "up", "down", "this", "from",
      "with", "carrier", "top", "and", "then", "hey", "ok", "okay", "can", "could", "would", "will", "should", "must",
      "also", "next", "first", "finally", "again", "resume", "continue", "just", "location", "position", "there",
      "here", "me", "for", "us", "robot", "go", "i", "want", "need", "it", "them", "object", "over", "near", "by"};
  return fillers.count(w) > 0;
}

bool is_pronoun(const std::string& w) { return w == "it" || w == "them" || w == "this" || w == "that"; }

struct Span {
  std::size_t first = 0, last = 0;  // token range
};

struct Context {
  const std::vector<Token>& tokens;
  const std::vector<Mention>& mentions;
  std::vector<int> mention_at;  // token -> mention index or -1
};

std::string words_of(const Context& c, Span s, bool skip_fillers) {
  std::string out;
  for (std::size_t i = s.first; i < s.last; ++i) {
    const auto& t = c.tokens[i];
    if (t.word.empty() || (skip_fillers && is_filler(t.word))) continue;
    if (!out.empty()) out += " ";
    out += t.word;
  }
  return out;
}

// Finds the first verb phrase outside mentions in the span.
bool find_verb(const Context& c, Span s, Verb& verb, Span& where) {
  for (std::size_t i = s.first; i < s.last; ++i) {
    if (c.mention_at[i] >= 0) continue;
    for (const auto& vp : verb_phrases()) {
      if (i + vp.words.size() > s.last) continue;
      bool ok = true;
      for (std::size_t k = 0; k < vp.words.size() && ok; ++k)
        ok = c.mention_at[i + k] < 0 && c.tokens[i + k].word == vp.words[k];
      if (ok) {
        verb = vp.verb;
        where = {i, i + vp.words.size()};
        return true;
      }
    }
  }
  return false;
}

// First mention of one of `kinds` in the span.
const Mention* first_mention(const Context& c, Span s, std::initializer_list<EntityKind> kinds) {
  for (const auto& m : c.mentions) {
    if (m.first < s.first || m.last > s.last) continue;
    for (auto k : kinds)
      if (m.kind == k) return &m;
  }
  return nullptr;
}

bool has_pronoun(const Context& c, Span s) {
  for (std::size_t i = s.first; i < s.last; ++i)
    if (c.mention_at[i] < 0 && is_pronoun(c.tokens[i].word)) return true;
  return false;
}

// Position of the last (or first) preposition word outside mentions.
std::optional<std::size_t> find_word(const Context& c, Span s, const std::set<std::string>& words, bool last) {
  std::optional<std::size_t> found;
  for (std::size_t i = s.first; i < s.last; ++i) {
    if (c.mention_at[i] >= 0 || words.count(c.tokens[i].word) == 0) continue;
    found = i;
    if (!last) break;
  }
  return found;
}

const char* kind_name(EntityKind k) {
  switch (k) {
    case EntityKind::kRobot: return "a robot";
    case EntityKind::kObject: return "an object";
    case EntityKind::kPlace: return "a place";
    case EntityKind::kPoint: return "a point";
    case EntityKind::kSelf: return "the robot itself";
  }
  return "something";
}

// Resolves the object of a clause; sets `problem` when it cannot.
std::string resolve_object(const Context& c, Span s, const std::string& last_object, const char* verb,
                           std::string& problem) {
  if (const auto* m = first_mention(c, s, {EntityKind::kObject})) return m->name;
  if (has_pronoun(c, s) && !last_object.empty()) return last_object;
  std::string rest = words_of(c, s, true);
  if (const auto* other = first_mention(c, s, {EntityKind::kRobot, EntityKind::kPlace, EntityKind::kPoint})) {
    problem = "'" + other->name + "' is " + kind_name(other->kind) + ", not an object to " + verb;
  } else if (!rest.empty()) {
    problem = "unknown object '" + rest + "'";
  } else {
    problem = std::string("'") + verb + "' needs an object";
  }
  return "";
}

std::string resolve_target(const Context& c, Span s, const std::string& actor, const char* verb,
                           std::string& problem) {
  const Mention* m = first_mention(c, s, {EntityKind::kRobot, EntityKind::kObject, EntityKind::kPlace,
                                          EntityKind::kPoint, EntityKind::kSelf});
  if (m != nullptr && m->kind == EntityKind::kSelf) {
    if (!actor.empty()) return actor;
    problem = std::string("'") + verb + "' refers to 'you' but no robot is addressed";
    return "";
  }
  if (m != nullptr) return m->name;
  std::string rest = words_of(c, s, true);
  problem = rest.empty() ? std::string("'") + verb + "' needs a destination" : "unknown target '" + rest + "'";
  return "";
}

// "each survivor", "every survivor found": the kind word after each/every, singular.
std::string each_kind_in(const Context& c, Span s) {
  for (std::size_t i = s.first; i + 1 < s.last; ++i) {
    if (c.mention_at[i] >= 0 || (c.tokens[i].word != "each" && c.tokens[i].word != "every")) continue;
    std::string kind = c.tokens[i + 1].word;
    if (kind.size() > 3 && kind.back() == 's') kind.pop_back();
    return kind;
  }
  return "";
}

// The words of the first object mention in the span ("first aid kit").
std::string mention_words(const Context& c, Span s) {
  const Mention* m = first_mention(c, s, {EntityKind::kObject});
  if (m == nullptr) return "";
  std::string out;
  for (std::size_t i = m->first; i < m->last; ++i)
    if (!c.tokens[i].word.empty()) out += (out.empty() ? "" : " ") + c.tokens[i].word;
  return out;
}

}  // namespace

std::string understood_verbs() {
  return "go to, walk to, carry ... to, pick, take ... from, place ... on, give ... to, search, sit, stand, find, stop";
}

std::vector<ParsedGoal> parse_command(std::string_view text, const Lexicon& lexicon, const std::string& default_robot) {
  std::vector<Token> tokens = tokenize(text);
  std::vector<Mention> mentions = lexicon.mentions(tokens);
  Context c{tokens, mentions, std::vector<int>(tokens.size(), -1)};
  for (std::size_t m = 0; m < mentions.size(); ++m)
    for (std::size_t i = mentions[m].first; i < mentions[m].last; ++i) c.mention_at[i] = static_cast<int>(m);

  // 1. Clause spans.
  std::vector<Span> spans;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= tokens.size(); ++i) {
    bool cut = i == tokens.size() || tokens[i].separator ||
               (c.mention_at[i] < 0 && (tokens[i].word == "and" || tokens[i].word == "then"));
    if (!cut) continue;
    if (i > start) spans.push_back({start, i});
    start = i + 1;
  }
  // 2. A span that only names a robot ("waffle, go to ...") joins the next span.
  std::vector<Span> merged;
  for (std::size_t k = 0; k < spans.size(); ++k) {
    Verb v;
    Span where;
    bool only_robot = k + 1 < spans.size() && !find_verb(c, spans[k], v, where) &&
                      first_mention(c, spans[k], {EntityKind::kRobot}) != nullptr;
    for (std::size_t i = spans[k].first; only_robot && i < spans[k].last; ++i)
      if (c.mention_at[i] < 0 && !tokens[i].word.empty() && !is_filler(tokens[i].word)) only_robot = false;
    if (only_robot) {
      spans[k + 1].first = spans[k].first;
      continue;
    }
    merged.push_back(spans[k]);
  }

  // 3. Clauses and goals.
  std::vector<ParsedGoal> goals;
  std::vector<std::size_t> goal_begin;  // byte offset where each goal's text starts
  std::string last_object;
  for (const Span& s : merged) {
    Clause clause;
    clause.text = std::string(text.substr(tokens[s.first].begin, tokens[s.last - 1].end - tokens[s.first].begin));
    Verb verb = Verb::kGo;
    Span vw;
    std::string problem;
    bool has_verb = find_verb(c, s, verb, vw);
    Span before{s.first, has_verb ? vw.first : s.last};
    const Mention* named = first_mention(c, before, {EntityKind::kRobot});
    // Unknown words in front of the verb are an unknown robot name ("drone go home").
    std::string unknown_actor;
    for (std::size_t i = before.first; i < before.last; ++i) {
      if (c.mention_at[i] >= 0 || tokens[i].word.empty() || is_filler(tokens[i].word)) continue;
      if (!unknown_actor.empty()) unknown_actor += " ";
      unknown_actor += tokens[i].word;
    }
    for (std::size_t i = before.first; i < before.last; ++i)
      if (c.mention_at[i] < 0 && (tokens[i].word == "resume" || tokens[i].word == "continue")) clause.resume = true;

    bool new_goal = goals.empty() || (named != nullptr && named->name != goals.back().robot);
    if (new_goal) {
      ParsedGoal g;
      g.robot = named != nullptr ? named->name : "";
      goals.push_back(std::move(g));
      goal_begin.push_back(tokens[s.first].begin);
    }
    ParsedGoal& goal = goals.back();
    clause.robot = named != nullptr ? named->name : (!goal.robot.empty() ? goal.robot : default_robot);
    clause.verb = verb;
    if (!has_verb) {
      std::string words = words_of(c, s, false);
      if (named != nullptr) {
        std::string rest;
        for (std::size_t i = s.first; i < s.last; ++i)
          if (c.mention_at[i] < 0 && !tokens[i].word.empty()) rest += (rest.empty() ? "" : " ") + tokens[i].word;
        words = rest;
      }
      problem = "could not understand '" + words + "'; I understand: " + understood_verbs();
    } else if (!unknown_actor.empty() && named == nullptr) {
      problem = "unknown robot '" + unknown_actor + "'";
    } else {
      Span after{vw.last, s.last};
      switch (verb) {
        case Verb::kGo:
          clause.target = resolve_target(c, after, clause.robot, "go to", problem);
          break;
        case Verb::kCarry: {
          auto to = find_word(c, after, {"to"}, true);
          if (!to) {
            problem = "'carry' needs a destination ('carry <object> to <target>')";
            break;
          }
          clause.object = resolve_object(c, {after.first, *to}, last_object, "carry", problem);
          if (problem.empty()) clause.target = resolve_target(c, {*to + 1, after.last}, clause.robot, "carry", problem);
          break;
        }
        case Verb::kPick:
        case Verb::kTake: {
          // "pick X from Y" takes X off a carrier or a place; "pick X" lifts it off the floor.
          auto from = find_word(c, after, {"from", "off"}, false);
          if (!from && verb == Verb::kTake) {
            problem = "'take' needs where from ('take <object> from <robot or place>')";
            break;
          }
          clause.object = resolve_object(c, from ? Span{after.first, *from} : after, last_object, "pick", problem);
          if (from && problem.empty()) {
            clause.verb = Verb::kTake;
            clause.target = resolve_target(c, {*from + 1, after.last}, clause.robot, "take", problem);
          }
          break;
        }
        case Verb::kPlace: {
          auto prep = find_word(c, after, {"on", "onto", "in", "into", "at"}, false);
          if (!prep) {
            problem = "'place' needs a target ('place <object> on <target>')";
            break;
          }
          clause.object = resolve_object(c, {after.first, *prep}, last_object, "place", problem);
          if (problem.empty())
            clause.target = resolve_target(c, {*prep + 1, after.last}, clause.robot, "place", problem);
          break;
        }
        case Verb::kPush: {
          auto prep = find_word(c, after, {"into", "in", "onto"}, false);
          if (!prep) {
            problem = "'push' needs what catches the object ('push <object> into <robot or team>')";
            break;
          }
          clause.object = resolve_object(c, {after.first, *prep}, last_object, "push", problem);
          if (problem.empty()) clause.target = resolve_target(c, {*prep + 1, after.last}, clause.robot, "push", problem);
          break;
        }
        case Verb::kFind:
          clause.object = resolve_object(c, after, last_object, "find", problem);
          break;
        case Verb::kGive: {
          auto to = find_word(c, after, {"to", "at", "with"}, true);
          if (!to) {
            problem = "'give' needs a recipient ('give <object> to <target>')";
            break;
          }
          clause.object = resolve_object(c, {after.first, *to}, last_object, "give", problem);
          const Span recipient{*to + 1, after.last};
          clause.each_kind = each_kind_in(c, recipient);
          if (!clause.each_kind.empty()) {
            clause.object_words = mention_words(c, {after.first, *to});
          } else if (problem.empty()) {
            clause.target = resolve_target(c, recipient, clause.robot, "give", problem);
          }
          break;
        }
        case Verb::kSearch: {
          // "search the rubble field for survivors": the area is what comes before "for".
          auto for_word = find_word(c, after, {"for"}, false);
          clause.target = resolve_target(c, {after.first, for_word ? *for_word : after.last}, clause.robot, "search", problem);
          break;
        }
        case Verb::kSit:
        case Verb::kStand:
        case Verb::kStop:
          break;
      }
    }
    if (!clause.object.empty()) last_object = clause.object;
    goal.text = std::string(text.substr(goal_begin.back(), tokens[s.last - 1].end - goal_begin.back()));
    if (!problem.empty() && goal.problem.empty()) goal.problem = problem;
    goal.clauses.push_back(std::move(clause));
  }
  return goals;
}

}  // namespace comuros::planning
