// A benchmark dataset on disk: DIR/<set>/<scenario>/tasks.json, where set is
// main, replanning or phrasing. Each tasks.json holds the ground truth of its
// scenario's tasks (ground_truth.h); the scenario is scenario.json in the
// same folder, or the file or folder its "scenario" key names (relative), so
// the phrasing set can reuse the main set's scenarios.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "comuros/evaluation/ground_truth.h"
#include "comuros/expected.h"
#include "comuros/scenario/scenario.h"

namespace comuros::evaluation {

struct DatasetScenario {
  std::string name;                 // the folder name
  std::filesystem::path tasks_file;
  scenario::Scenario scenario;
  std::vector<TruthTask> tasks;
};

struct Dataset {
  std::string set;                  // main | replanning | phrasing
  std::filesystem::path dir;        // DIR/<set>
  std::vector<DatasetScenario> scenarios;  // sorted by name
};

// Errors name the file and the field, e.g.
// "DIR/main/home/tasks.json: tasks[2].plans[0].steps[1].assignees: 'dog' is not a robot of the scenario ...".
Expected<Dataset> load_dataset(const std::filesystem::path& dir, const std::string& set);

}  // namespace comuros::evaluation
