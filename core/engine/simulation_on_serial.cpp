// SimulationOn compiled for the Serial backend, where this build has it.
#include "engine/simulation_on_impl.hpp"

namespace millfire {

#ifdef KOKKOS_ENABLE_SERIAL
template class SimulationOn<Kokkos::Serial>;
#endif

}  // namespace millfire
