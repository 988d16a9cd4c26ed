// SimulationOn compiled for the OpenMP backend, where this build has it.
#include "engine/simulation_on_impl.hpp"

namespace millfire {

#ifdef KOKKOS_ENABLE_OPENMP
template class SimulationOn<Kokkos::OpenMP>;
#endif

}  // namespace millfire
