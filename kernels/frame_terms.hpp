#pragma once
// The handful of scalars that the vial's rigid motion hands to the kernels each step
// (docs/model.md section 2), all in vial-frame components:
//   dv/dt = F/m + G - A - dW x r - 2 W x v - W x (W x r)
#include "vec3_data.hpp"

namespace millfire {

struct FrameTerms {
  Vec3 origin_acceleration;   // A
  Vec3 angular_velocity;      // W
  Vec3 angular_acceleration;  // dW
  Vec3 gravity;               // G = Q^T g
  // The kicks take this as a0 + P r + V v, folded once per step (kernels/verlet.hpp).
};

}  // namespace millfire
