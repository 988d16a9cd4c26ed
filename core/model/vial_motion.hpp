#pragma once
// The vial's prescribed rigid motion (docs/model.md section 2): its pose and the pose's first
// two derivatives as analytic functions of time, in the lab frame (z up). The simulation
// integrates in the vial frame and needs only the frame terms A, W, dW, G of each step
// (frame_terms.hpp). No Kokkos here: host-only code includes this header.
#include <Eigen/Dense>
#include <memory>
#include <string>

#include "model/parameters.hpp"

namespace millfire {

struct RigidKinematics {                                      // all lab-frame components
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();  // Q: vial frame -> lab
  Eigen::Vector3d position = Eigen::Vector3d::Zero();         // vial centre
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();

  Eigen::Isometry3d pose() const;
  Eigen::Vector3d axis() const { return orientation.col(0); }     // vial x in the lab
  double axial_velocity() const { return axis().dot(velocity); }  // sign change = reversal
  // (The position along the stroke is measure/stroke_axis.hpp's: for spex8000 the centre's
  // projection on its own axis is identically zero.)
};

class VialMotion {
 public:
  virtual ~VialMotion() = default;
  virtual RigidKinematics at(double t) const = 0;
  virtual double period() const = 0;  // s
  virtual std::string name() const = 0;
};

// spex8000 | harmonic | table, as MotionParams says; throws ConfigError on a bad table.
std::unique_ptr<VialMotion> make_vial_motion(const MotionParams& params);
// A vial at rest in its t = 0 pose (settling, tests).
std::unique_ptr<VialMotion> make_resting_motion(const RigidKinematics& pose);

inline const Eigen::Vector3d lab_gravity{0.0, 0.0, -9.81};  // m/s^2

}  // namespace millfire
