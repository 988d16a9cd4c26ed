#include "occlusion_cull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace millfire::render {

namespace {

// Margins for float rounding between this pass and GL's: pixels off the
// inner disc and onto the outer square, and the relative depth a hidden
// grain must lie beyond.
constexpr float kInnerMarginPx = 0.05f, kOuterMarginPx = 0.1f, kDepthMargin = 1e-5f;
constexpr std::size_t kGrainsForTwoThreads = 5000;

}  // namespace

void OcclusionCull::project_and_cover(const CameraView& view, const SceneSnapshot& s, Part& part) {
  part.cover_depth.assign(static_cast<std::size_t>(cells_x_) * cells_y_, std::numeric_limits<float>::infinity());
  const Eigen::Matrix4f& camera_from_vial = view.camera_from_vial;
  const Eigen::Matrix4f& clip_from_camera = view.clip_from_camera;
  const float focal_x = 0.5f * static_cast<float>(width_) * std::abs(clip_from_camera(0, 0));
  const float focal_y = 0.5f * static_cast<float>(height_) * std::abs(clip_from_camera(1, 1));
  const float focal_min = std::min(focal_x, focal_y), focal_max = std::max(focal_x, focal_y);
  for (std::size_t i = part.first; i < part.last; ++i) {
    Projected& p = projected_[i];
    const float radius = s.powder_radius[i];
    const Eigen::Vector3f centre = (camera_from_vial * s.powder_position[i].homogeneous()).head<3>();
    p.depth = -centre.z();
    p.near = p.depth - radius;
    p.drawable = p.near > 1e-3f * p.depth;
    if (!p.drawable) continue;
    const Eigen::Vector4f clip = clip_from_camera * centre.homogeneous();
    p.x = (clip.x() / clip.w() + 1) * 0.5f * static_cast<float>(width_);
    p.y = (clip.y() / clip.w() + 1) * 0.5f * static_cast<float>(height_);
    p.inner_px = focal_min * radius / p.depth - kInnerMarginPx;
    // The point shader's bound: a sphere at depth z lies within |x| + r over z - r.
    const float off_x = std::abs(centre.x()), off_y = std::abs(centre.y());
    const float half_extent =
        std::max((off_x + radius) / p.near - off_x / p.depth, (off_y + radius) / p.near - off_y / p.depth);
    p.outer_px = focal_max * half_extent + kOuterMarginPx;

    // Cells whose every pixel centre (px + 0.5, py + 0.5) lies inside the inner disc, row by row.
    if (p.inner_px <= 0) continue;
    const float cell = static_cast<float>(kCellPx), last_centre = cell - 0.5f;
    const int cy0 = std::max(0, static_cast<int>(std::ceil((p.y - p.inner_px - 0.5f) / cell)));
    const int cy1 = std::min(cells_y_ - 1, static_cast<int>(std::floor((p.y + p.inner_px - last_centre) / cell)));
    for (int cy = cy0; cy <= cy1; ++cy) {
      const float top = static_cast<float>(cy) * cell;
      const float dy = std::max(std::abs(top + 0.5f - p.y), std::abs(top + last_centre - p.y));
      const float span_squared = p.inner_px * p.inner_px - dy * dy;
      if (span_squared < 0) continue;
      const float span = std::sqrt(span_squared);
      const int cx0 = std::max(0, static_cast<int>(std::ceil((p.x - span - 0.5f) / cell)));
      const int cx1 = std::min(cells_x_ - 1, static_cast<int>(std::floor((p.x + span - last_centre) / cell)));
      float* row = part.cover_depth.data() + static_cast<std::size_t>(cy) * cells_x_;
      for (int cx = cx0; cx <= cx1; ++cx) row[cx] = std::min(row[cx], p.depth);
    }
  }
}

void OcclusionCull::find_visible(Part& part) const {
  const std::vector<float>& cover = parts_[0].cover_depth;
  part.visible.clear();
  for (std::size_t i = part.first; i < part.last; ++i) {
    const Projected& p = projected_[i];
    if (!p.drawable) {  // at the eye: left to GL
      part.visible.push_back(static_cast<std::uint32_t>(i));
      continue;
    }
    const int px0 = static_cast<int>(std::floor(p.x - p.outer_px)), px1 = static_cast<int>(std::ceil(p.x + p.outer_px));
    const int py0 = static_cast<int>(std::floor(p.y - p.outer_px)), py1 = static_cast<int>(std::ceil(p.y + p.outer_px));
    if (px1 < 0 || py1 < 0 || px0 >= width_ || py0 >= height_) continue;  // outside the viewport
    const float beyond = p.near / (1 + kDepthMargin);
    bool hidden = true;
    const int cx0 = std::max(0, px0) / kCellPx, cx1 = std::min(width_ - 1, px1) / kCellPx;
    for (int cy = std::max(0, py0) / kCellPx; cy <= std::min(height_ - 1, py1) / kCellPx && hidden; ++cy) {
      const float* row = cover.data() + static_cast<std::size_t>(cy) * cells_x_;
      for (int cx = cx0; cx <= cx1 && hidden; ++cx) hidden = row[cx] < beyond;
    }
    if (!hidden) part.visible.push_back(static_cast<std::uint32_t>(i));
  }
}

void OcclusionCull::visible_grains(const CameraView& view, const SceneSnapshot& s,
                                   std::vector<std::uint32_t>& visible) {
  width_ = view.viewport_width_px;
  height_ = view.viewport_height_px;
  cells_x_ = (width_ + kCellPx - 1) / kCellPx;
  cells_y_ = (height_ + kCellPx - 1) / kCellPx;
  const std::size_t grains = s.powder_position.size();
  projected_.resize(grains);
  const bool two_threads = grains >= kGrainsForTwoThreads && std::thread::hardware_concurrency() >= 2;
  const std::size_t middle = two_threads ? grains / 2 : grains;
  parts_[0].first = 0;
  parts_[0].last = middle;
  parts_[1].first = middle;
  parts_[1].last = grains;
  if (!two_threads) {
    project_and_cover(view, s, parts_[0]);
    find_visible(parts_[0]);
    visible.swap(parts_[0].visible);
    return;
  }
  {
    std::thread second([&] { project_and_cover(view, s, parts_[1]); });
    project_and_cover(view, s, parts_[0]);
    second.join();
  }
  std::vector<float>& cover = parts_[0].cover_depth;
  const std::vector<float>& other = parts_[1].cover_depth;
  for (std::size_t p = 0; p < cover.size(); ++p) cover[p] = std::min(cover[p], other[p]);
  {
    std::thread second([&] { find_visible(parts_[1]); });
    find_visible(parts_[0]);
    second.join();
  }
  visible.assign(parts_[0].visible.begin(), parts_[0].visible.end());
  visible.insert(visible.end(), parts_[1].visible.begin(), parts_[1].visible.end());
}

}  // namespace millfire::render
