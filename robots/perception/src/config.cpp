#include "comuros/perception/config.h"

#include <set>

namespace comuros::perception {

namespace {

using nlohmann::json;

Error invalid(const std::string& where, const std::string& what) {
  return make_error(ErrorCode::kInvalidArgument, where + ": " + what);
}

// Unknown keys are refused: a misspelt option would otherwise be silently ignored.
Status only_keys(const json& node, const std::string& where, const std::set<std::string>& known) {
  for (const auto& [key, unused] : node.items()) {
    if (known.count(key) == 0) {
      std::string names;
      for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
      return invalid(where + "." + key, "unknown field (known: " + names + ")");
    }
  }
  return {};
}

Expected<double> number(const json& node, const std::string& where, const char* key, double fallback, double low,
                        double high) {
  if (!node.contains(key)) return fallback;
  if (!node[key].is_number()) return invalid(where + "." + key, "must be a number");
  const double value = node[key].get<double>();
  if (!(value >= low && value <= high)) {
    return invalid(where + "." + key, std::to_string(value) + " is out of range [" + std::to_string(low) + ", " +
                                          std::to_string(high) + "]");
  }
  return value;
}

Expected<View> view_of(const std::string& text, const std::string& where) {
  if (text == "forward") return View::kForward;
  if (text == "top_down" || text == "top-down") return View::kTopDown;
  return invalid(where, "'" + text + "': use forward or top_down");
}

Expected<std::pair<int, int>> resolution_of(const json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 2 || !value[0].is_number_integer() || !value[1].is_number_integer()) {
    return invalid(where, "must be [width, height] in pixels");
  }
  const int w = value[0].get<int>();
  const int h = value[1].get<int>();
  if (w < 32 || h < 32 || w > 4096 || h > 4096) return invalid(where, "width and height must be in [32, 4096]");
  return std::make_pair(w, h);
}

// The camera as the robot type describes it.
Expected<CameraSpec> type_camera(const scenario::RobotSpec& robot) {
  CameraSpec spec;
  const std::string where = "robots/types/" + robot.type + ".json: properties";
  const json properties = robot.type_definition.value("properties", json::object());
  spec.range_m = robot.property("camera_range_m", 0.0);
  if (robot.flag("can_fly")) {  // a drone looks down from where it flies
    spec.view = View::kTopDown;
    spec.mount_height_m = 0.0;
    spec.forward_offset_m = 0.0;
  }
  if (properties.contains("camera_view")) {
    if (!properties["camera_view"].is_string()) return invalid(where + ".camera_view", "must be forward or top_down");
    auto view = view_of(properties["camera_view"].get<std::string>(), where + ".camera_view");
    if (!view) return view.error();
    spec.view = *view;
  }
  auto fov = number(properties, where, "camera_fov_deg", spec.fov_deg, 10.0, 170.0);
  if (!fov) return fov.error();
  spec.fov_deg = *fov;
  auto height = number(properties, where, "camera_height_m", spec.mount_height_m, 0.0, 10.0);
  if (!height) return height.error();
  spec.mount_height_m = *height;
  auto pitch = number(properties, where, "camera_pitch_deg", spec.pitch_deg, -30.0, 90.0);
  if (!pitch) return pitch.error();
  spec.pitch_deg = *pitch;
  if (properties.contains("camera_resolution")) {
    auto resolution = resolution_of(properties["camera_resolution"], where + ".camera_resolution");
    if (!resolution) return resolution.error();
    spec.width = resolution->first;
    spec.height = resolution->second;
  }
  return spec;
}

Status read_camera(const json& node, const std::string& where, CameraSpec& spec) {
  if (!node.is_object()) return invalid(where, "must be an object, e.g. {\"view\": \"forward\", \"fov_deg\": 90}");
  if (Status s = only_keys(node, where, {"view", "range_m", "fov_deg", "resolution", "mount_height_m", "pitch_deg",
                                         "forward_offset_m", "frame_period_s"});
      !s) {
    return s;
  }
  if (node.contains("view")) {
    if (!node["view"].is_string()) return invalid(where + ".view", "must be forward or top_down");
    auto view = view_of(node["view"].get<std::string>(), where + ".view");
    if (!view) return view.error();
    spec.view = *view;
  }
  struct Field {
    const char* key;
    double* target;
    double low;
    double high;
  };
  for (const Field& field : {Field{"range_m", &spec.range_m, 0.0, 100.0}, Field{"fov_deg", &spec.fov_deg, 10.0, 170.0},
                             Field{"mount_height_m", &spec.mount_height_m, 0.0, 10.0},
                             Field{"pitch_deg", &spec.pitch_deg, -30.0, 90.0},
                             Field{"forward_offset_m", &spec.forward_offset_m, -1.0, 1.0},
                             Field{"frame_period_s", &spec.frame_period_s, 0.01, 10.0}}) {
    auto value = number(node, where, field.key, *field.target, field.low, field.high);
    if (!value) return value.error();
    *field.target = *value;
  }
  if (node.contains("resolution")) {
    auto resolution = resolution_of(node["resolution"], where + ".resolution");
    if (!resolution) return resolution.error();
    spec.width = resolution->first;
    spec.height = resolution->second;
  }
  return {};
}

Expected<std::pair<double, double>> bounds(const json& value, const std::string& where, double max) {
  if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
    return invalid(where, "must be [low, high]");
  }
  const double low = value[0].get<double>();
  const double high = value[1].get<double>();
  if (low < 0.0 || high > max || low > high) {
    return invalid(where, "needs 0 <= low <= high <= " + std::to_string(static_cast<int>(max)));
  }
  return std::make_pair(low, high);
}

// {"h": [40, 80] | [[0, 8], [172, 180]], "s": [100, 255], "v": [60, 255]}
Status read_threshold(const json& node, const std::string& where, ColorThreshold& threshold) {
  if (!node.is_object()) return invalid(where, "must be {\"h\": [low, high], \"s\": [low, high], \"v\": [low, high]}");
  if (Status s = only_keys(node, where, {"h", "s", "v"}); !s) return s;
  const HsvRange base = threshold.ranges.empty() ? HsvRange{cv::Scalar(0, 0, 0), cv::Scalar(180, 255, 255)}
                                                 : threshold.ranges.front();
  std::pair<double, double> s{base.low[1], base.high[1]};
  std::pair<double, double> v{base.low[2], base.high[2]};
  if (node.contains("s")) {
    auto read = bounds(node["s"], where + ".s", 255);
    if (!read) return read.error();
    s = *read;
  }
  if (node.contains("v")) {
    auto read = bounds(node["v"], where + ".v", 255);
    if (!read) return read.error();
    v = *read;
  }
  std::vector<std::pair<double, double>> hues;
  if (node.contains("h")) {
    const json& h = node["h"];
    if (h.is_array() && !h.empty() && h[0].is_array()) {
      for (size_t i = 0; i < h.size(); ++i) {
        auto read = bounds(h[i], where + ".h[" + std::to_string(i) + "]", 180);
        if (!read) return read.error();
        hues.push_back(*read);
      }
    } else {
      auto read = bounds(h, where + ".h", 180);
      if (!read) return read.error();
      hues.push_back(*read);
    }
  } else {
    for (const HsvRange& range : threshold.ranges) hues.emplace_back(range.low[0], range.high[0]);
  }
  if (hues.empty()) return invalid(where + ".h", "missing: a colour that is not in the palette needs its hue range");
  threshold.ranges.clear();
  for (const auto& [low, high] : hues) {
    threshold.ranges.push_back({cv::Scalar(low, s.first, v.first), cv::Scalar(high, s.second, v.second)});
  }
  return {};
}

Status read_perception(const json& node, const std::string& where, PerceptionConfig& config) {
  if (Status s = only_keys(node, where, {"mode", "colors", "min_area_px", "max_area_px", "open_px", "object_size_m",
                                         "noise", "vlm_check"});
      !s) {
    return s;
  }
  if (node.contains("mode")) {
    if (!node["mode"].is_string()) return invalid(where + ".mode", "must be camera or truth");
    const std::string mode = node["mode"].get<std::string>();
    if (mode != "camera" && mode != "truth") return invalid(where + ".mode", "'" + mode + "': use camera or truth");
    config.mode = mode == "camera" ? Mode::kCamera : Mode::kTruth;
  } else {
    config.mode = Mode::kCamera;  // a perception block configures the camera path
  }
  if (node.contains("vlm_check")) {
    if (!node["vlm_check"].is_boolean()) return invalid(where + ".vlm_check", "true or false");
    config.vlm_check = node["vlm_check"].get<bool>();
  }
  auto min_area = number(node, where, "min_area_px", config.detector.min_area_px, 1.0, 1e7);
  if (!min_area) return min_area.error();
  config.detector.min_area_px = *min_area;
  auto max_area = number(node, where, "max_area_px", config.detector.max_area_px, 0.0, 1e8);
  if (!max_area) return max_area.error();
  config.detector.max_area_px = *max_area;
  auto open = number(node, where, "open_px", config.detector.open_px, 0.0, 15.0);
  if (!open) return open.error();
  config.detector.open_px = static_cast<int>(*open);
  auto size = number(node, where, "object_size_m", config.object_size_m, 0.01, 2.0);
  if (!size) return size.error();
  config.object_size_m = *size;
  if (node.contains("colors")) {
    const json& colors = node["colors"];
    if (!colors.is_object()) return invalid(where + ".colors", "must be an object keyed by colour name");
    for (const auto& [name, threshold_node] : colors.items()) {
      ColorThreshold* existing = nullptr;
      for (ColorThreshold& t : config.detector.colors) existing = t.color == name ? &t : existing;
      if (existing == nullptr) {
        config.detector.colors.push_back({name, {}});
        existing = &config.detector.colors.back();
      }
      if (Status s = read_threshold(threshold_node, where + ".colors." + name, *existing); !s) return s;
    }
  }
  if (node.contains("noise")) {
    const json& noise = node["noise"];
    const std::string at = where + ".noise";
    if (!noise.is_object()) return invalid(at, "must be {\"sigma\": s, \"seed\": n, \"occluders\": [[x, y, w, h]]}");
    if (Status s = only_keys(noise, at, {"sigma", "seed", "occluders"}); !s) return s;
    auto sigma = number(noise, at, "sigma", 0.0, 0.0, 128.0);
    if (!sigma) return sigma.error();
    config.noise.sigma = *sigma;
    auto seed = number(noise, at, "seed", 1.0, 0.0, 4294967295.0);
    if (!seed) return seed.error();
    config.noise.seed = static_cast<unsigned>(*seed);
    for (const json& rect : noise.value("occluders", json::array())) {
      bool ok = rect.is_array() && rect.size() == 4;
      for (size_t i = 0; ok && i < 4; ++i) ok = rect[i].is_number() && rect[i].get<double>() >= 0.0 && rect[i].get<double>() <= 1.0;
      if (!ok) return invalid(at + ".occluders", "each must be [x, y, width, height] as fractions 0..1 of the frame");
      config.noise.occluders.emplace_back(rect[0].get<double>(), rect[1].get<double>(), rect[2].get<double>(),
                                          rect[3].get<double>());
    }
  }
  return {};
}

}  // namespace

const ColorThreshold* DetectorConfig::threshold(const std::string& color) const {
  for (const ColorThreshold& t : colors) {
    if (t.color == color) return &t;
  }
  return nullptr;
}

Expected<PerceptionConfig> read_config(const scenario::RobotSpec& robot, const json& entry, const std::string& where) {
  PerceptionConfig config;
  auto camera = type_camera(robot);
  if (!camera) return camera.error();
  config.camera = *camera;
  for (const NamedColor& colour : palette()) config.detector.colors.push_back({colour.name, colour.ranges});
  if (entry.is_object() && entry.contains("camera")) {
    if (Status s = read_camera(entry["camera"], where + ".camera", config.camera); !s) return s.error();
    config.mode = Mode::kCamera;
  }
  if (entry.is_object() && entry.contains("perception")) {
    const json& node = entry["perception"];
    if (node.is_string()) {
      const std::string mode = node.get<std::string>();
      if (mode != "camera" && mode != "truth") return invalid(where + ".perception", "'" + mode + "': use camera or truth");
      config.mode = mode == "camera" ? Mode::kCamera : Mode::kTruth;
    } else if (node.is_object()) {
      if (Status s = read_perception(node, where + ".perception", config); !s) return s.error();
    } else {
      return invalid(where + ".perception", "must be \"camera\", \"truth\" or an object {\"mode\": ..., \"colors\": ...}");
    }
  }
  if (config.mode == Mode::kCamera && !(config.camera.range_m > 0.0)) {
    return invalid(where + ".perception",
                   "camera perception, but " + robot.name + " has no camera (camera_range_m of robots/types/" +
                       robot.type + ".json is 0): set camera.range_m or use \"perception\": \"truth\"");
  }
  return config;
}

}  // namespace comuros::perception
