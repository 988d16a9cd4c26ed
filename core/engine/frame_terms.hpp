#pragma once
// The vial motion's frame terms for the kernels (docs/model.md section 2).
#include "kernels/frame_terms.hpp"
#include "model/vial_motion.hpp"

namespace millfire {

// A, W, dW, G in vial-frame components.
FrameTerms frame_terms(const RigidKinematics& k, const Eigen::Vector3d& gravity = lab_gravity);

}  // namespace millfire
