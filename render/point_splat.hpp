// Plain points rasterized on the CPU. A software GL spends about 0.4 us of
// set-up and binning on every point whatever its size, so grains a few
// pixels across go faster as squares written straight into a signal and
// depth image (tens of nanoseconds each), which the splat pass then hands to
// GL in one full-screen draw. The squares follow GL's rules for plain
// points (size, pixel centres, depth test GL_LESS, first drawn wins a tie)
// and the plain point shader's shading (shaders.cpp), so either path gives
// the same frame.
#pragma once

#include <cstdint>
#include <vector>

#include "camera_view.hpp"
#include "footage.hpp"
#include "planck_table.hpp"

namespace millfire::render {

// What the grains' signal depends on, besides the grain.
struct PlainPointShading {
  float gain = 1, ambient = 0, diffuse = 0;
  bool colour = false;
};

class PointSplat {
 public:
  explicit PointSplat(const SensorEmissionTable& table);

  // Rasterizes the snapshot's powder for the view (the viewport's size):
  // signal() then holds 8-bit values (1 or 4 channels, rows from the
  // viewport's bottom as GL counts them), depth() window depths, 1 where no
  // grain is.
  void rasterize(const CameraView& view, const SceneSnapshot& snapshot, const PlainPointShading& shading);

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }  // 1 (monochrome) or 4 (RGBA, A unused)
  const std::vector<std::uint8_t>& signal() const { return signal_; }
  const std::vector<float>& depth() const { return depth_; }

 private:
  void rasterize_range(const CameraView& view, const SceneSnapshot& snapshot, const PlainPointShading& shading,
                       std::size_t first, std::size_t last, std::vector<std::uint8_t>& signal,
                       std::vector<float>& depth) const;

  std::vector<float> table_;  // SensorEmissionTable::texels(): RGBA per entry
  int width_ = 0, height_ = 0, channels_ = 1;
  std::vector<std::uint8_t> signal_, second_signal_;
  std::vector<float> depth_, second_depth_;
};

}  // namespace millfire::render
