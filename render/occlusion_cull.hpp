// Grains that cannot show, found on the CPU before a software GL draws the
// impostors. llvmpipe pays for every sphere it sets up, bins and shades,
// seen or not; in a dense bed most are hidden behind the grains in front.
//
// A cover image of the viewport keeps, per cell of kCellPx x kCellPx pixels,
// the nearest eye depth at which some grain surely covers every pixel centre
// of the cell: a grain's disc of
// radius f r / d around its projected centre (d its eye depth) lies inside
// its outline, and every ray through that disc meets the sphere nearer than
// d. A grain whose nearest point lies beyond the cover depth of every cell
// its outline can touch is hidden: GL's depth test would reject each of its
// fragments. Dropping it leaves the frame the same, bit for bit.
#pragma once

#include <cstdint>
#include <vector>

#include "camera_view.hpp"
#include "footage.hpp"

namespace millfire::render {

class OcclusionCull {
 public:
  // 1 px cells: 2 px ones drop a third fewer grains of the test's bed and save 8 % of the
  // overfull vial's frame time (render benchmark).
  static constexpr int kCellPx = 1;

  // The snapshot's powder grains that may show in the view, in their order.
  // Two threads above a few thousand grains; the result does not depend on it.
  void visible_grains(const CameraView& view, const SceneSnapshot& snapshot, std::vector<std::uint32_t>& visible);

 private:
  struct Projected {
    float x, y;      // window position of the centre, pixels
    float depth;     // eye depth of the centre
    float near;      // eye depth of the nearest point
    float inner_px;  // radius of the disc surely inside the outline
    float outer_px;  // half-size of a square surely holding the outline
    bool drawable;   // in front of the eye plane
  };
  struct Part {
    std::size_t first, last;
    std::vector<float> cover_depth;  // per cell; infinity where no grain surely covers it
    std::vector<std::uint32_t> visible;
  };
  void project_and_cover(const CameraView& view, const SceneSnapshot& snapshot, Part& part);
  void find_visible(Part& part) const;

  int width_ = 0, height_ = 0, cells_x_ = 0, cells_y_ = 0;
  std::vector<Projected> projected_;
  Part parts_[2];
};

}  // namespace millfire::render
