// Camera maths: presets framed on the vial, look-at and pinhole projection
// (OpenGL conventions: the camera looks along its -z, y up in the image).
#pragma once

#include <Eigen/Geometry>

#include "footage.hpp"

namespace millfire::render {

// A camera's preset turned into an explicit lab-frame camera for the vial
// pose of the first snapshot. Cameras without a preset come back unchanged.
CameraSpec resolve_preset(const CameraSpec& camera, const Eigen::Isometry3d& vial_pose);
// The same from the vial's poses over one cycle of its motion: the camera is centred on the
// box the vial sweeps, as seen from its direction, and fits it with the framing margin.
CameraSpec resolve_preset(const CameraSpec& camera, const std::vector<Eigen::Isometry3d>& cycle_poses);

// World -> camera transform of a camera at eye looking at target.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

// OpenGL clip-from-camera matrix; fov_y_deg is the vertical field of view.
Eigen::Matrix4d perspective(double fov_y_deg, double aspect, double near_m, double far_m);

struct CameraView {
  Eigen::Matrix4f camera_from_vial;  // particles, ball and vial are all given in the vial frame
  Eigen::Matrix4f clip_from_camera;
  double near_m = 0, far_m = 0;                       // clip planes: nothing drawn is nearer than near_m
  int viewport_width_px = 0, viewport_height_px = 0;  // the framebuffer area clip space maps to
};

// View of the snapshot by a camera whose preset has been resolved; near and
// far planes bracket the vial (and the balls) with margin.
CameraView camera_view(const CameraSpec& camera, const SceneSnapshot& snapshot);

}  // namespace millfire::render
