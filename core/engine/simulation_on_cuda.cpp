// SimulationOn compiled for the Cuda backend, where this build has it.
#include "engine/simulation_on_impl.hpp"

namespace millfire {

#ifdef KOKKOS_ENABLE_CUDA
template class SimulationOn<Kokkos::Cuda>;
#endif

}  // namespace millfire
