#include "engine/frame_terms.hpp"

namespace millfire {

FrameTerms frame_terms(const RigidKinematics& k, const Eigen::Vector3d& gravity) {
  const Eigen::Matrix3d Qt = k.orientation.transpose();
  auto vec = [](const Eigen::Vector3d& v) { return Vec3{v.x(), v.y(), v.z()}; };
  FrameTerms f;
  f.origin_acceleration = vec(Qt * k.acceleration);
  f.angular_velocity = vec(Qt * k.angular_velocity);
  f.angular_acceleration = vec(Qt * k.angular_acceleration);
  f.gravity = vec(Qt * gravity);
  return f;
}

}  // namespace millfire
