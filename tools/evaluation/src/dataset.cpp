#include "comuros/evaluation/dataset.h"

#include <algorithm>
#include <set>

#include "comuros/json_file.h"

namespace comuros::evaluation {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

Error invalid(const std::string& where, const std::string& what) { return make_error(ErrorCode::kInvalidArgument, where + ": " + what); }

Expected<DatasetScenario> load_scenario_tasks(const fs::path& folder, const std::string& set) {
  DatasetScenario out;
  out.name = folder.filename().string();
  out.tasks_file = folder / "tasks.json";
  const std::string where = out.tasks_file.string();
  auto root = read_json_file(out.tasks_file);
  if (!root) return root.error();
  if (!root->is_object()) return invalid(where, "must be an object {\"tasks\": [...]}");
  fs::path scenario_file = folder / "scenario.json";
  if (root->contains("scenario")) {
    if (!(*root)["scenario"].is_string()) return invalid(where + ": scenario", "must be a path (relative to this file)");
    scenario_file = folder / (*root)["scenario"].get<std::string>();
  }
  auto loaded = scenario::load(scenario_file.string());
  if (!loaded) return invalid(where + ": scenario", loaded.error().message);
  out.scenario = std::move(*loaded);
  std::vector<std::string> robots;
  for (const scenario::RobotSpec& robot : out.scenario.robots) robots.push_back(robot.name);
  if (!root->contains("tasks") || !(*root)["tasks"].is_array() || (*root)["tasks"].empty()) {
    return invalid(where + ": tasks", "missing: a non-empty list of tasks with their ground truth");
  }
  std::set<std::string> ids;
  const json& tasks = (*root)["tasks"];
  for (size_t i = 0; i < tasks.size(); ++i) {
    const std::string at = where + ": tasks[" + std::to_string(i) + "]";
    auto task = read_truth_task(tasks[i], at, robots);
    if (!task) return task.error();
    if (!ids.insert(task->id).second) return invalid(at + ".id", "'" + task->id + "' appears twice");
    if (set == "replanning" && task->event.empty()) {
      return invalid(at + ".event", "missing: a replanning task has setup commands and the disruptive event");
    }
    if (set != "replanning" && !task->event.empty()) return invalid(at + ".event", "only the replanning set has events");
    if (set == "phrasing" && task->commands.size() < 2) return invalid(at + ".phrasings", "a phrasing task lists several phrasings");
    out.tasks.push_back(std::move(*task));
  }
  return out;
}

}  // namespace

Expected<Dataset> load_dataset(const fs::path& dir, const std::string& set) {
  if (set != "main" && set != "replanning" && set != "phrasing") {
    return invalid("--set " + set, "use main, replanning or phrasing");
  }
  Dataset out;
  out.set = set;
  out.dir = dir / set;
  if (!fs::is_directory(out.dir)) {
    return make_error(ErrorCode::kNotFound, out.dir.string() + ": no such folder (a dataset has main/, replanning/ and phrasing/ "
                                                               "with one folder per scenario; e.g. --dataset scenarios/benchmark)");
  }
  std::vector<fs::path> folders;
  for (const fs::directory_entry& entry : fs::directory_iterator(out.dir)) {
    if (entry.is_directory() && fs::exists(entry.path() / "tasks.json")) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) return invalid(out.dir.string(), "no scenario folder with a tasks.json");
  for (const fs::path& folder : folders) {
    auto loaded = load_scenario_tasks(folder, set);
    if (!loaded) return loaded.error();
    out.scenarios.push_back(std::move(*loaded));
  }
  return out;
}

}  // namespace comuros::evaluation
