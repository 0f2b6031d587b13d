#include "comuros/world/snapshot_file.h"

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

namespace comuros::world {

using nlohmann::json;

Status save_snapshot(const std::filesystem::path& file, const World::Snapshot& snapshot) {
  json entities = json::array();
  for (const Entity& e : snapshot.entities) {
    entities.push_back({{"name", e.name}, {"kind", e.kind}, {"x", e.x}, {"y", e.y}, {"z", e.z}, {"theta", e.theta},
                        {"support", e.support}, {"posture", e.posture}});
  }
  const json doc = {{"world", snapshot.world}, {"sim_time", snapshot.sim_time}, {"entities", entities},
                    {"fired", snapshot.fired}};
  const std::filesystem::path temporary = file.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    out << doc.dump();
    if (!out) {
      return make_error(ErrorCode::kFailed, "cannot write the world snapshot " + temporary.string() +
                                            ": check that its folder exists and is writable");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, file, error);
  if (error) return make_error(ErrorCode::kFailed, "cannot replace the world snapshot " + file.string() + ": " + error.message());
  return {};
}

Expected<std::optional<World::Snapshot>> load_snapshot(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) {
    if (!std::filesystem::exists(file)) return std::optional<World::Snapshot>{};
    return make_error(ErrorCode::kFailed, "cannot read the world snapshot " + file.string());
  }
  const json doc = json::parse(in, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("entities") || !doc["entities"].is_array()) {
    return make_error(ErrorCode::kInvalidArgument, "the world snapshot " + file.string() +
                                                       " is not a snapshot (JSON with 'world', 'entities'); delete it "
                                                       "to start the world from its scenario");
  }
  World::Snapshot snapshot;
  try {
    snapshot.world = doc.value("world", "");
    snapshot.sim_time = doc.value("sim_time", 0.0);
    for (const json& e : doc["entities"]) {
      Entity entity;
      entity.name = e.at("name").get<std::string>();
      entity.kind = e.at("kind").get<std::string>();
      entity.x = e.at("x").get<double>();
      entity.y = e.at("y").get<double>();
      entity.z = e.value("z", 0.0);
      entity.theta = e.value("theta", 0.0);
      entity.support = e.value("support", "");
      entity.posture = e.value("posture", "");
      snapshot.entities.push_back(std::move(entity));
    }
    snapshot.fired = doc.value("fired", std::vector<std::string>{});
  } catch (const json::exception& error) {
    return make_error(ErrorCode::kInvalidArgument, "the world snapshot " + file.string() + " is damaged (" +
                                                       error.what() + "); delete it to start from the scenario");
  }
  return std::optional<World::Snapshot>{std::move(snapshot)};
}

}  // namespace comuros::world
