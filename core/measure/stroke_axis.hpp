#pragma once
// The vial's position along its stroke. RigidKinematics::axial_position() projects the
// centre on the vial's own axis, which is identically zero for spex8000 (the axis is
// tangent to the arm's arc); the paper's Fig. 3 needs the displacement along the mean
// axis, from the centre's mean position over one cycle.
#include <Eigen/Dense>

#include "model/vial_motion.hpp"

namespace millfire {

struct StrokeAxis {
  Eigen::Vector3d mean_position = Eigen::Vector3d::Zero();         // lab, m
  Eigen::Matrix3d mean_orientation = Eigen::Matrix3d::Identity();  // vial frame at the mean pose -> lab
  Eigen::Vector3d axis() const { return mean_orientation.col(0); }
  double stroke_position(const RigidKinematics& vial) const {  // m along the mean axis
    return axis().dot(vial.position - mean_position);
  }
  // A point given in the mean vial frame (a fixed lab spot, as the pyrometers use).
  Eigen::Vector3d lab_point(const Eigen::Vector3d& mean_frame_point) const {
    return mean_position + mean_orientation * mean_frame_point;
  }
};

// Mean pose over one period (samples_per_cycle poses; orientation projected back onto SO(3)).
StrokeAxis stroke_axis(const VialMotion& motion, int samples_per_cycle = 360);

}  // namespace millfire
