#pragma once
// The 3-vector of the kernels as data alone, with no Kokkos header: what host code that only
// fills or reads kernel values (the frame terms) needs. Its arithmetic is kernels/vec3.hpp.

namespace millfire {

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

}  // namespace millfire
