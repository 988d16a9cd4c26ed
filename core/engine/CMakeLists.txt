# The simulation on a backend chosen at run time: the only host library that compiles
# against Kokkos. Its interface (simulation.hpp) is Kokkos-free, so Kokkos and the kernels
# reach its users only at link time.
set(host_sources divergence.cpp frame_terms.cpp stirred_gas.cpp thread_governor.cpp)
set(device_sources backend_probe.cpp contact_calibration.cpp kokkos_session.cpp openmp_environment.cpp
                   simulation.cpp simulation_on_serial.cpp simulation_on_openmp.cpp simulation_on_cuda.cpp)
millfire_library(millfire_engine ${host_sources} ${device_sources})
target_link_libraries(millfire_engine PUBLIC millfire_model PRIVATE millfire_kernels Kokkos::kokkos)
millfire_host_sources(millfire_engine ${host_sources})
# A PRIVATE dependency of a static library reaches the final link as a library only, without
# its link options (Kokkos' -fopenmp among them): hand those on explicitly.
get_target_property(kokkos_link_options Kokkos::kokkoscore INTERFACE_LINK_OPTIONS)
if(kokkos_link_options)
  target_link_options(millfire_engine INTERFACE ${kokkos_link_options})
endif()
