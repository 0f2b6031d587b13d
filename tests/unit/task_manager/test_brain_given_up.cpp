// Goals the task manager gave up on (the user was told it cannot do them, or
// that it stops retrying them) are marked "given_up" in the planning context of
// later rounds, so that a replan for something else does not bring them back;
// the round that retries them does not mark them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "brain_fixture.h"

namespace comuros::task_manager {
namespace {

using nlohmann::json;

// The goal `id` of a planning request's context, or null.
json context_goal(const LlmRequest& request, const std::string& id) {
  const json context = json::parse(request.context_json());
  for (const json& goal : context["goals"]) {
    if (goal["id"] == id) return goal;
  }
  return nullptr;
}

bool given_up(const LlmRequest& request, const std::string& id) {
  const json goal = context_goal(request, id);
  return goal.is_object() && goal.value("given_up", false);
}

ClassifiedEvent relevant_event(const std::string& id, const std::string& text) {
  ClassifiedEvent event;
  event.id(id);
  event.source("burger");
  event.text(text);
  event.relevant(true);
  return event;
}

TEST_F(Fixture, AGoalInfeasibleWhenCommandedIsGivenUpInLaterRounds) {
  ports.replies.push_back(plan_json("new1", "infeasible", {}, "no robot can fly", "fly to the moon"));
  say("c1", "fly to the moon");
  ASSERT_TRUE(ports.said("Infeasible: fly to the moon")) << ports.chat_dump();
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c2", "waffle go to the bottle");
  ASSERT_EQ(ports.requests.size(), 2u) << ports.chat_dump();
  EXPECT_TRUE(given_up(ports.requests[1], "g1")) << ports.requests[1].context_json();
  ports.replies.push_back(R"({"goals": [], "steps": [], "message": "no change"})");
  brain->on_event(relevant_event("e1", "the bottle moved"));
  ASSERT_EQ(ports.requests.size(), 3u) << ports.chat_dump();
  EXPECT_TRUE(given_up(ports.requests[2], "g1"));
  EXPECT_FALSE(given_up(ports.requests[2], "g2")) << "an unfinished goal in progress is replanned";
}

TEST_F(Fixture, AGoalThatFailedTooOftenIsGivenUpButNotInItsLastRetry) {
  BrainOptions options;
  options.failure_settle = std::chrono::milliseconds(0);  // each failure is replanned at once
  start(options);
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c1", "waffle go to the bottle");
  for (int retry = 1; retry <= options.max_failure_replans; ++retry) {
    ports.replies.push_back(plan_json("g1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "g1")}));
    status("t" + std::to_string(retry), "waffle", TASK_FAILED, "go_to(bottle) failed: blocked");
    ASSERT_EQ(ports.requests.size(), static_cast<size_t>(retry) + 1) << ports.chat_dump();
    EXPECT_FALSE(given_up(ports.requests.back(), "g1")) << "retry " << retry << ": " << ports.requests.back().context_json();
  }
  status("t" + std::to_string(options.max_failure_replans + 1), "waffle", TASK_FAILED, "go_to(bottle) failed: blocked");
  ASSERT_TRUE(ports.said("I stop retrying it")) << ports.chat_dump();
  const size_t asked = ports.requests.size();
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"burger"}, "go to home", {}, "new1")}));
  say("c2", "burger go home");
  ASSERT_EQ(ports.requests.size(), asked + 1) << ports.chat_dump();
  EXPECT_TRUE(given_up(ports.requests.back(), "g1")) << ports.requests.back().context_json();
  status("t4", "burger", TASK_IN_PROGRESS);
  ports.replies.push_back(R"({"goals": [], "steps": [], "message": "no change"})");
  brain->on_event(relevant_event("e1", "the bottle moved"));  // g2 is active: a replan
  ASSERT_EQ(ports.requests.size(), asked + 2) << ports.chat_dump();
  EXPECT_TRUE(given_up(ports.requests.back(), "g1")) << ports.requests.back().context_json();
  EXPECT_FALSE(given_up(ports.requests.back(), "g2"));
  // The user's new command for it is a new goal, planned as usual.
  ports.replies.push_back(plan_json("new1", "independent", {step_json("s1", "task", {"waffle"}, "go to bottle", {}, "new1")}));
  say("c3", "waffle go to the bottle");
  EXPECT_EQ(ports.assigned("waffle").back(), "t5:go to bottle") << ports.chat_dump();
}

}  // namespace
}  // namespace comuros::task_manager
