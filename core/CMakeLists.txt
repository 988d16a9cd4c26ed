# The model: parameters, vial motion, state, the simulation loop, I/O, and the CLI.
add_library(millfire_core STATIC
  atomic_file.cpp
  config.cpp
  contact_calibration.cpp
  initial_placement.cpp
  kokkos_session.cpp
  measurements.cpp
  run.cpp
  run_outputs.cpp
  simulation.cpp
  vial_motion.cpp
  vtp_writer.cpp)
target_include_directories(millfire_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(millfire_core PUBLIC millfire_kernels Kokkos::kokkos Eigen3::Eigen fmt::fmt
                      PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(millfire_core PRIVATE ${MILLFIRE_WARNINGS})
if(TARGET millfire_render)
  target_link_libraries(millfire_core PUBLIC millfire_render)
  target_compile_definitions(millfire_core PUBLIC MILLFIRE_WITH_RENDER=1)
endif()

add_executable(millfire main.cpp)
target_link_libraries(millfire PRIVATE millfire_core CLI11::CLI11)
target_compile_options(millfire PRIVATE ${MILLFIRE_WARNINGS})
