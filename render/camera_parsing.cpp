// parse_cameras: [[camera]] tables -> CameraSpec, every key validated here.
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "footage.hpp"

namespace millfire::render {

namespace {

const char* const kAllowedKeys =
    "name, preset, frame, position_m, target_m, up, fov_deg, width_px, height_px, fps, "
    "exposure_s, gain, ambient, diffuse, colour, motion_blur_subframes";

const std::set<std::string>& allowed_keys() {
  static const std::set<std::string> keys = {
      "name",      "preset", "frame",      "position_m", "target_m", "up",      "fov_deg", "width_px",
      "height_px", "fps",    "exposure_s", "gain",       "ambient",  "diffuse", "colour",  "motion_blur_subframes"};
  return keys;
}

class CameraTable {
 public:
  CameraTable(const toml::table& table, std::size_t index) : table_(table), index_(index) {}

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    std::ostringstream message;
    message << "camera[" << index_ << "]." << key << ": " << why;
    throw std::invalid_argument(message.str());
  }

  bool has(const char* key) const { return table_.contains(key); }

  double number(const char* key, double fallback) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) return fallback;
    if (auto value = node->value<double>(); value && (node->is_floating_point() || node->is_integer())) return *value;
    fail(key, "must be a number");
  }

  long long integer(const char* key, long long fallback) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) return fallback;
    if (!node->is_integer()) fail(key, "must be an integer");
    return *node->value<long long>();
  }

  bool boolean(const char* key, bool fallback) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) return fallback;
    if (!node->is_boolean()) fail(key, "must be true or false");
    return *node->value<bool>();
  }

  std::string text(const char* key, const std::string& fallback) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) return fallback;
    if (!node->is_string()) fail(key, "must be a string");
    return *node->value<std::string>();
  }

  Eigen::Vector3d vector3(const char* key, const Eigen::Vector3d& fallback) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) return fallback;
    const toml::array* array = node->as_array();
    if (array == nullptr || array->size() != 3) fail(key, "must be an array of 3 numbers, e.g. [0, 0, 0.3]");
    Eigen::Vector3d result;
    for (int i = 0; i < 3; ++i) {
      auto value = (*array)[static_cast<std::size_t>(i)].value<double>();
      if (!value || !std::isfinite(*value)) fail(key, "must be an array of 3 finite numbers");
      result[i] = *value;
    }
    return result;
  }

  void check_keys() const {
    for (const auto& [key, node] : table_) {
      (void)node;
      const std::string name(key.str());
      if (allowed_keys().count(name) == 0) fail(name, std::string("unknown key; allowed: ") + kAllowedKeys);
    }
  }

 private:
  const toml::table& table_;
  std::size_t index_;
};

bool is_file_name_safe(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

CameraSpec preset_camera(CameraPreset preset, const std::string& name) {
  CameraSpec camera;
  camera.name = name;
  camera.preset = preset;
  return camera;
}

CameraSpec parse_camera(const CameraTable& table, std::size_t index) {
  table.check_keys();
  CameraSpec camera;

  const std::string preset = table.text("preset", "");
  if (preset == "top") {
    camera.preset = CameraPreset::top;
  } else if (preset == "lateral") {
    camera.preset = CameraPreset::lateral;
  } else if (!preset.empty()) {
    table.fail("preset", "unknown preset \"" + preset + "\"; allowed: \"top\", \"lateral\"");
  }
  if (camera.preset != CameraPreset::none) {
    for (const char* key : {"position_m", "target_m", "up", "frame"})
      if (table.has(key)) table.fail(key, "not allowed with preset = \"" + preset + "\"; remove one of them");
  } else if (!table.has("position_m") || !table.has("target_m")) {
    table.fail(table.has("position_m") ? "target_m" : "position_m",
               "missing; give position_m and target_m, or preset = \"top\" | \"lateral\"");
  }

  camera.name = table.text("name", preset.empty() ? "camera" + std::to_string(index) : preset);
  if (!is_file_name_safe(camera.name))
    table.fail("name", "\"" + camera.name + "\" must be non-empty letters, digits, '_' or '-' (it names a folder)");

  const std::string frame = table.text("frame", "lab");
  if (frame == "lab") {
    camera.frame = CameraFrame::lab;
  } else if (frame == "vial") {
    camera.frame = CameraFrame::vial;
  } else {
    table.fail("frame", "unknown frame \"" + frame + "\"; allowed: \"lab\", \"vial\"");
  }

  camera.position_m = table.vector3("position_m", camera.position_m);
  camera.target_m = table.vector3("target_m", camera.target_m);
  camera.up = table.vector3("up", Eigen::Vector3d::UnitZ());
  if (camera.preset == CameraPreset::none) {
    const Eigen::Vector3d view = camera.target_m - camera.position_m;
    if (view.norm() <= 0) table.fail("target_m", "must differ from position_m");
    if (camera.up.norm() <= 0 || view.normalized().cross(camera.up.normalized()).norm() < 1e-6)
      table.fail("up", "must be non-zero and not parallel to target_m - position_m");
  }

  camera.fov_deg = table.number("fov_deg", camera.fov_deg);
  if (!(camera.fov_deg > 0 && camera.fov_deg < 179))
    table.fail("fov_deg", "must be in (0, 179) degrees (got " + std::to_string(camera.fov_deg) + ")");

  const long long width = table.integer("width_px", camera.width_px);
  const long long height = table.integer("height_px", camera.height_px);
  constexpr long long kMaxSize = 8192;
  if (width <= 0 || width > kMaxSize) table.fail("width_px", "must be in 1..8192 (got " + std::to_string(width) + ")");
  if (height <= 0 || height > kMaxSize)
    table.fail("height_px", "must be in 1..8192 (got " + std::to_string(height) + ")");
  camera.width_px = static_cast<int>(width);
  camera.height_px = static_cast<int>(height);

  camera.fps = table.number("fps", camera.fps);
  if (!(camera.fps >= 1 && camera.fps <= 1e7))  // a high-speed camera films at most millions of frames per second
    table.fail("fps", "must be in [1, 1e7] frames per second (got " + std::to_string(camera.fps) + ")");

  camera.exposure_s = table.number("exposure_s", 1.0 / camera.fps);
  if (!(camera.exposure_s >= 1e-9 && camera.exposure_s <= 1.0 / camera.fps * (1 + 1e-9)))
    table.fail("exposure_s", "must be in [1e-9, 1/fps] seconds (got " + std::to_string(camera.exposure_s) + ")");

  camera.gain = table.number("gain", camera.gain);
  if (!(camera.gain >= 0 && camera.gain <= 1e6))
    table.fail("gain", "must be in [0, 1e6] (got " + std::to_string(camera.gain) + ")");

  camera.ambient = table.number("ambient", camera.ambient);
  if (!(camera.ambient >= 0 && camera.ambient <= 1))
    table.fail("ambient", "must be in [0, 1] of full scale (got " + std::to_string(camera.ambient) + ")");

  camera.diffuse = table.number("diffuse", camera.diffuse);
  if (!(camera.diffuse >= 0 && camera.diffuse <= 1))
    table.fail("diffuse", "must be in [0, 1] of full scale (got " + std::to_string(camera.diffuse) + ")");

  camera.colour = table.boolean("colour", camera.colour);

  const long long subframes = table.integer("motion_blur_subframes", camera.motion_blur_subframes);
  if (subframes < 1 || subframes > 256)
    table.fail("motion_blur_subframes", "must be in 1..256 (1 = off; got " + std::to_string(subframes) + ")");
  camera.motion_blur_subframes = static_cast<int>(subframes);
  return camera;
}

}  // namespace

std::vector<CameraSpec> parse_cameras(const toml::array* cameras_or_null, double vial_radius_m,
                                      double vial_half_length_m, double stroke_amplitude_m) {
  std::vector<CameraSpec> cameras;
  if (cameras_or_null == nullptr) {
    cameras.push_back(preset_camera(CameraPreset::top, "top"));
    cameras.push_back(preset_camera(CameraPreset::lateral, "lateral"));
  } else {
    std::set<std::string> names;
    for (std::size_t i = 0; i < cameras_or_null->size(); ++i) {
      const toml::table* table = (*cameras_or_null)[i].as_table();
      if (table == nullptr) {
        throw std::invalid_argument("camera[" + std::to_string(i) +
                                    "]: must be a table, e.g. [[camera]] preset = \"top\"");
      }
      CameraTable camera_table(*table, i);
      CameraSpec camera = parse_camera(camera_table, i);
      if (!names.insert(camera.name).second)
        camera_table.fail("name", "\"" + camera.name + "\" is used by an earlier camera; names must be unique");
      cameras.push_back(camera);
    }
  }
  for (CameraSpec& camera : cameras) {
    camera.vial_radius_m = vial_radius_m;
    camera.vial_half_length_m = vial_half_length_m;
    camera.stroke_amplitude_m = stroke_amplitude_m;
  }
  return cameras;
}

}  // namespace millfire::render
