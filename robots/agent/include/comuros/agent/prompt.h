// What the agent asks the LLM gateway (route robot_code) and how it reads the answer.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/agent/primitives.h"
#include "comuros/scenario/scenario.h"

namespace comuros::agent {

// The robot as its program writer sees it.
struct RobotProfile {
  std::string name;
  std::string type;
  std::string description;            // the type's description
  std::vector<std::string> aliases;
  std::vector<Primitive> primitives;
  nlohmann::json primitives_json = nlohmann::json::array();  // as declared in the type file
  // The robot's formation team, if any: a team step is written for the team
  // (its name and its type's primitives); every member runs the same program
  // and its driver plays its role (leader or slot) in the formation.
  std::shared_ptr<RobotProfile> team;
  std::string member;  // in a team profile: the member that runs it
};

// Builds the profile of `robot` from a loaded scenario.
Expected<RobotProfile> make_profile(const scenario::Scenario& scenario, const std::string& robot);

// World names for the prompt and context: {"objects", "places", "robots": [{name, aliases}]}.
nlohmann::json world_context(const scenario::Scenario& scenario);

std::string system_prompt(const RobotProfile& robot, const nlohmann::json& world);

// OpenAI-style messages: system prompt, then the task (plus the previous error on a retry).
nlohmann::json build_messages(const RobotProfile& robot, const nlohmann::json& world, const std::string& task,
                              const std::string& previous_error);

// {"robot": {name, type, primitives}, "task", "objects", "places", "robots", "previous_error"}.
nlohmann::json build_context(const RobotProfile& robot, const nlohmann::json& world, const std::string& task,
                             const std::string& previous_error);

// The Lua program in a reply: the first ``` fenced block if there is one
// (a "lua" tag is dropped), else the whole reply; trimmed.
std::string extract_program(const std::string& content);

}  // namespace comuros::agent
