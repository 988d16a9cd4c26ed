#include "camera_view.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace millfire::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFramingMargin = 1.1;  // 10 % of free frame around the vial's swept box
// The SPEX figure-eight adds a vertical (and sideways) motion of about a
// fifth of the axial stroke (docs/model.md section 2: 5 mm against 25 mm).
constexpr double kCrossStrokeFraction = 0.25;

}  // namespace

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d forward = (target - eye).normalized();
  const Eigen::Vector3d right = forward.cross(up).normalized();
  const Eigen::Vector3d image_up = right.cross(forward);
  Eigen::Matrix3d rotation;
  rotation.row(0) = right.transpose();
  rotation.row(1) = image_up.transpose();
  rotation.row(2) = -forward.transpose();
  Eigen::Isometry3d camera_from_world = Eigen::Isometry3d::Identity();
  camera_from_world.linear() = rotation;
  camera_from_world.translation() = -rotation * eye;
  return camera_from_world;
}

Eigen::Matrix4d perspective(double fov_y_deg, double aspect, double near_m, double far_m) {
  const double f = 1.0 / std::tan(0.5 * fov_y_deg * kPi / 180.0);
  Eigen::Matrix4d clip = Eigen::Matrix4d::Zero();
  clip(0, 0) = f / aspect;
  clip(1, 1) = f;
  clip(2, 2) = (far_m + near_m) / (near_m - far_m);
  clip(2, 3) = 2 * far_m * near_m / (near_m - far_m);
  clip(3, 2) = -1;
  return clip;
}

CameraSpec resolve_preset(const CameraSpec& camera, const Eigen::Isometry3d& vial_pose) {
  if (camera.preset == CameraPreset::none) return camera;
  const Eigen::Vector3d lab_up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d centre = vial_pose.translation();
  Eigen::Vector3d axis = vial_pose.linear().col(0);
  axis -= lab_up * lab_up.dot(axis);  // the axis as seen from above
  axis = axis.norm() > 0.1 ? axis.normalized() : Eigen::Vector3d::UnitX();

  // Half sizes of the box the vial sweeps: along the axis (image horizontal)
  // and across it (image vertical), then the distance that fits both.
  const double radius = camera.vial_radius_m, half_length = camera.vial_half_length_m;
  const double stroke = camera.stroke_amplitude_m;
  const double half_width = kFramingMargin * (half_length + stroke);
  const double half_height = kFramingMargin * (radius + kCrossStrokeFraction * stroke);
  const double tan_y = std::tan(0.5 * camera.fov_deg * kPi / 180.0);
  const double tan_x = tan_y * camera.width_px / camera.height_px;
  // + radius: the near side of the vial is a radius closer than its axis.
  const double distance = radius + std::max({half_width / tan_x, half_height / tan_y, 1e-3});

  CameraSpec resolved = camera;
  resolved.preset = CameraPreset::none;
  resolved.frame = CameraFrame::lab;
  resolved.target_m = centre;
  if (camera.preset == CameraPreset::top) {
    const Eigen::Vector3d forward = -lab_up;
    resolved.position_m = centre + distance * lab_up;
    resolved.up = axis.cross(forward);  // so that image right = the vial axis
  } else {
    const Eigen::Vector3d forward = lab_up.cross(axis);  // horizontal, perpendicular to the axis
    resolved.position_m = centre - distance * forward;
    resolved.up = lab_up;
  }
  return resolved;
}

CameraSpec resolve_preset(const CameraSpec& camera, const std::vector<Eigen::Isometry3d>& cycle_poses) {
  if (camera.preset == CameraPreset::none || cycle_poses.empty()) return camera;
  const Eigen::Vector3d lab_up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  for (const auto& pose : cycle_poses) axis += pose.linear().col(0);
  axis -= lab_up * lab_up.dot(axis);  // the mean axis as seen from above
  axis = axis.norm() > 1e-6 ? axis.normalized() : Eigen::Vector3d::UnitX();
  // The camera's axes: image right, image up, and the direction it looks in.
  Eigen::Vector3d right, up, forward;
  if (camera.preset == CameraPreset::top) {
    forward = -lab_up;
    right = axis;  // image right = the vial axis
  } else {
    forward = lab_up.cross(axis).normalized();  // horizontal, perpendicular to the axis
    right = forward.cross(lab_up).normalized();
  }
  up = right.cross(forward);  // as look_at makes it
  // The vial's box corners at every pose, in those axes.
  const double r = camera.vial_radius_m, h = camera.vial_half_length_m;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e300), high = Eigen::Vector3d::Constant(-1e300);
  for (const auto& pose : cycle_poses)
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d local((corner & 1) ? h : -h, (corner & 2) ? r : -r, (corner & 4) ? r : -r);
      const Eigen::Vector3d p = pose * local;
      const Eigen::Vector3d in_camera(p.dot(right), p.dot(up), p.dot(forward));
      low = low.cwiseMin(in_camera);
      high = high.cwiseMax(in_camera);
    }
  const Eigen::Vector3d middle = 0.5 * (low + high);
  const double half_width = kFramingMargin * 0.5 * (high.x() - low.x());
  const double half_height = kFramingMargin * 0.5 * (high.y() - low.y());
  const double tan_y = std::tan(0.5 * camera.fov_deg * kPi / 180.0);
  const double tan_x = tan_y * camera.width_px / camera.height_px;
  // From the box's middle to its near face, then the distance that fits both extents there.
  const double distance = 0.5 * (high.z() - low.z()) + std::max({half_width / tan_x, half_height / tan_y, 1e-3});

  CameraSpec resolved = camera;
  resolved.preset = CameraPreset::none;
  resolved.frame = CameraFrame::lab;
  resolved.target_m = middle.x() * right + middle.y() * up + middle.z() * forward;
  resolved.position_m = resolved.target_m - distance * forward;
  resolved.up = up;
  return resolved;
}

CameraView camera_view(const CameraSpec& camera, const SceneSnapshot& snapshot) {
  if (camera.preset != CameraPreset::none)
    throw std::logic_error("camera_view: camera " + camera.name + " still has a preset; call resolve_preset first");
  Eigen::Isometry3d camera_from_vial = look_at(camera.position_m, camera.target_m, camera.up);
  if (camera.frame == CameraFrame::lab) camera_from_vial = camera_from_vial * snapshot.vial_pose;

  // Bounding sphere of what is drawn, in the vial frame: the vial and the balls.
  double bound = std::hypot(snapshot.vial_radius_m, snapshot.vial_half_length_m);
  for (std::size_t i = 0; i < snapshot.ball_position.size() && i < snapshot.ball_radius.size(); ++i)
    bound = std::max(bound, snapshot.ball_position[i].cast<double>().norm() + snapshot.ball_radius[i]);
  bound = std::max(bound * 1.5, 1e-3);
  const double centre_depth = -camera_from_vial.translation().z();
  const double near_m = std::max(centre_depth - bound, 1e-4);
  const double far_m = std::max(centre_depth + bound, near_m * 10);

  CameraView view;
  view.camera_from_vial = camera_from_vial.matrix().cast<float>();
  view.clip_from_camera =
      perspective(camera.fov_deg, double(camera.width_px) / camera.height_px, near_m, far_m).cast<float>();
  view.near_m = near_m;
  view.far_m = far_m;
  view.viewport_width_px = camera.width_px;
  view.viewport_height_px = camera.height_px;
  return view;
}

}  // namespace millfire::render
