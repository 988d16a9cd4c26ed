#include "point_splat.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

namespace millfire::render {

namespace {

// Below this many grains one thread does it: a second one costs more to
// start and merge than it saves.
constexpr std::size_t kGrainsForTwoThreads = 20000;

// The key light of shaders.cpp, normalised.
const Eigen::Vector3f kKeyLight = Eigen::Vector3f(-0.5f, 0.7f, 0.5f).normalized();

// GL rasterizers snap window positions to a sub-pixel grid (8 bits in Mesa
// and most GPUs) before testing pixel centres.
constexpr float kSubpixels = 256;

// First and one-past-last pixel whose centre lies in [centre - size/2,
// centre + size/2), the square's edge snapped to the sub-pixel grid.
void covered_pixels(float centre, float size, int pixels, int& first, int& last) {
  const float edge = std::nearbyint((centre - 0.5f - 0.5f * size) * kSubpixels) / kSubpixels;
  first = std::max(0, static_cast<int>(std::ceil(edge)));
  last = std::min(pixels, static_cast<int>(std::ceil(edge + size)));
}

std::uint8_t to_unorm8(float value) { return static_cast<std::uint8_t>(std::clamp(value, 0.0f, 1.0f) * 255 + 0.5f); }

}  // namespace

PointSplat::PointSplat(const SensorEmissionTable& table) : table_(table.texels()) {}

void PointSplat::rasterize(const CameraView& view, const SceneSnapshot& snapshot, const PlainPointShading& shading) {
  width_ = view.viewport_width_px;
  height_ = view.viewport_height_px;
  channels_ = shading.colour ? 4 : 1;
  const std::size_t pixels = static_cast<std::size_t>(width_) * height_;
  const std::size_t grains = snapshot.powder_position.size();
  const auto clear = [&](std::vector<std::uint8_t>& signal, std::vector<float>& depth) {
    signal.assign(pixels * channels_, 0);
    depth.assign(pixels, 1.0f);
  };
  clear(signal_, depth_);
  if (grains < kGrainsForTwoThreads || std::thread::hardware_concurrency() < 2) {
    rasterize_range(view, snapshot, shading, 0, grains, signal_, depth_);
    return;
  }
  // Two halves into two images, then the nearer of each pixel; the first
  // half wins a tie, as the first drawn does in GL.
  const std::size_t middle = grains / 2;
  std::thread second([&] {
    clear(second_signal_, second_depth_);
    rasterize_range(view, snapshot, shading, middle, grains, second_signal_, second_depth_);
  });
  rasterize_range(view, snapshot, shading, 0, middle, signal_, depth_);
  second.join();
  for (std::size_t p = 0; p < pixels; ++p) {
    if (second_depth_[p] < depth_[p]) {
      depth_[p] = second_depth_[p];
      for (int c = 0; c < channels_; ++c) signal_[p * channels_ + c] = second_signal_[p * channels_ + c];
    }
  }
}

void PointSplat::rasterize_range(const CameraView& view, const SceneSnapshot& s, const PlainPointShading& shading,
                                 std::size_t first, std::size_t last, std::vector<std::uint8_t>& signal,
                                 std::vector<float>& depth) const {
  const Eigen::Matrix4f& camera_from_vial = view.camera_from_vial;
  const Eigen::Matrix4f& clip_from_camera = view.clip_from_camera;
  const float focal_px = 0.5f * static_cast<float>(view.viewport_width_px) * clip_from_camera(0, 0);
  const float half_width = 0.5f * static_cast<float>(width_), half_height = 0.5f * static_cast<float>(height_);
  const int entries = SensorEmissionTable::kEntries;
  const float entries_per_kelvin = static_cast<float>(
      (entries - 1) / (SensorEmissionTable::kMaxTemperatureK - SensorEmissionTable::kMinTemperatureK));
  const float min_temperature = static_cast<float>(SensorEmissionTable::kMinTemperatureK);
  const int channels = channels_;

  for (std::size_t i = first; i < last; ++i) {
    const float radius = s.powder_radius[i];
    const Eigen::Vector3f centre = (camera_from_vial * s.powder_position[i].homogeneous()).head<3>();
    const float eye_depth = -centre.z();
    if (eye_depth <= radius * 1.0001f) continue;  // touches the eye plane: not drawn
    const float distance = centre.norm();
    const Eigen::Vector4f clip = clip_from_camera * (centre * (1.0f - radius / distance)).homogeneous();
    // GL drops a point whose centre leaves the clip volume.
    if (!(std::abs(clip.x()) <= clip.w() && std::abs(clip.y()) <= clip.w() && std::abs(clip.z()) <= clip.w())) continue;
    const float x = (clip.x() / clip.w() + 1) * half_width, y = (clip.y() / clip.w() + 1) * half_height;
    const float window_depth = 0.5f * clip.z() / clip.w() + 0.5f;

    const float side_px = 0.8862269f * 2.0f * focal_px * radius / eye_depth;
    const float size = std::max(1.0f, std::floor(side_px + 0.5f));
    int x0, x1, y0, y1;
    covered_pixels(x, size, width_, x0, x1);
    covered_pixels(y, size, height_, y0, y1);
    if (x0 >= x1 || y0 >= y1) continue;

    // The plain point shader's signal: emission (the table, linear between
    // entries, clamped at its ends) plus the disc's mean lighting.
    const float position = std::clamp((s.powder_temperature[i] - min_temperature) * entries_per_kelvin, 0.0f,
                                      static_cast<float>(entries - 1));
    const int below = std::min(static_cast<int>(position), entries - 2);
    const float above_weight = position - static_cast<float>(below);
    const float* lower = &table_[4 * below];
    const float cos_key = std::clamp(kKeyLight.dot(-centre / distance), -1.0f, 1.0f);
    const float g = std::acos(cos_key);
    const float lit =
        shading.ambient * 0.6666667f + shading.diffuse * 0.2122066f * (std::sin(g) + (3.1415927f - g) * cos_key);
    const float coverage = std::min(side_px * side_px, 1.0f);
    std::uint8_t value[4] = {0, 0, 0, 0};
    const auto channel_signal = [&](int component) {
      const float emitted = lower[component] + above_weight * (lower[4 + component] - lower[component]);
      return to_unorm8(coverage * std::min(shading.gain * emitted + lit, 1.0f));
    };
    if (channels == 1) {
      value[0] = channel_signal(3);
    } else {
      for (int c = 0; c < 3; ++c) value[c] = channel_signal(c);
      value[3] = 255;
    }

    for (int py = y0; py < y1; ++py) {
      const std::size_t row = static_cast<std::size_t>(py) * width_;
      for (int px = x0; px < x1; ++px) {
        const std::size_t p = row + px;
        if (!(window_depth < depth[p])) continue;
        depth[p] = window_depth;
        for (int c = 0; c < channels; ++c) signal[p * channels + c] = value[c];
      }
    }
  }
}

}  // namespace millfire::render
