#pragma once
// Which of the two places of a grain-grain pair in the neighbour list owns it (its spring
// and its evaluation: kernels/contact_history.hpp, kernels/frictional_forces.hpp).
#include <Kokkos_Core.hpp>

namespace millfire {

// Whether the place of grain i's row listing grain j owns the pair: the lower index's row
// owns it, or the only row listing it (other: the pair's place in j's row, -1 if none).
KOKKOS_INLINE_FUNCTION bool owns_pair(int i, int j, int other) { return j > i || other < 0; }

}  // namespace millfire
