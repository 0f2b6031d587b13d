// A robot's perception configuration: ground truth or camera, the camera spec,
// the detector's colour thresholds and area limits, and optional noise and
// occluders. Read from the robot type's properties (camera_range_m, camera_view,
// camera_fov_deg, camera_resolution, camera_height_m, camera_pitch_deg) and the
// robot's optional `camera` and `perception` blocks in scenario.json:
//
//   "burger": {"type": "diff_drive", "watch": true,
//              "perception": "camera" | "truth" | {"mode": "camera", "colors": {...}, "min_area_px": 25, ...},
//              "camera": {"view": "forward", "fov_deg": 90, "resolution": [480, 360], ...}}
//
// Without either block a robot keeps ground-truth perception.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "comuros/expected.h"
#include "comuros/perception/camera.h"
#include "comuros/perception/palette.h"
#include "comuros/scenario/scenario.h"

namespace comuros::perception {

enum class Mode { kTruth, kCamera };

struct ColorThreshold {
  std::string color;
  std::vector<HsvRange> ranges;
};

struct DetectorConfig {
  std::vector<ColorThreshold> colors;  // palette defaults, overridden per colour
  double min_area_px = 25.0;           // smaller blobs are noise or too little of an object
  double max_area_px = 0.0;            // 0: a quarter of the frame
  int open_px = 3;                     // morphological opening against pixel noise (0: none)
  const ColorThreshold* threshold(const std::string& color) const;
};

// Image-space disturbances, for tests and the "noise" config: Gaussian pixel noise
// and grey rectangles over the lens (fractions of the frame: x, y, width, height).
struct NoiseConfig {
  double sigma = 0.0;
  unsigned seed = 1;
  std::vector<cv::Rect2d> occluders;
};

struct PerceptionConfig {
  Mode mode = Mode::kTruth;
  CameraSpec camera;
  DetectorConfig detector;
  NoiseConfig noise;
  double object_size_m = 0.12;  // objects are cubes of this edge (renderer and detector agree)
  // Checks the detector cannot judge alone (did the ball land in the box?) also ask a
  // vision-language model through the gateway's vision route, with the frame.
  bool vlm_check = false;
};

// `entry` is the robot's object under "robots" in scenario.json (null when not
// available); `where` names it in errors, e.g. "scenarios/x/scenario.json: robots.burger".
Expected<PerceptionConfig> read_config(const scenario::RobotSpec& robot, const nlohmann::json& entry,
                                       const std::string& where);

}  // namespace comuros::perception
