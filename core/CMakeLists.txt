# The model: parameters, vial motion, state, the simulation loop, I/O, and the CLI.
file(READ ${PROJECT_SOURCE_DIR}/configs/paper_case.toml MILLFIRE_PAPER_CASE_TOML)
configure_file(default_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_config.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/paper_case.toml)

# Host code: no Kokkos headers. In a CUDA build nvcc_wrapper hands these to the host
# compiler (toml++ does not get through nvcc's front end, and g++ is faster).
set(MILLFIRE_HOST_SOURCES
  atomic_file.cpp
  calibrate.cpp
  config.cpp
  config_override.cpp
  contact_durations.cpp
  footage_observer.cpp
  ignition_schedule.cpp
  initial_placement.cpp
  measurements.cpp
  measure/phase_histograms.cpp
  measure/pyrometers.cpp
  measure/steady_flow.cpp
  measure/stroke_axis.cpp
  observers.cpp
  run.cpp
  run_outputs.cpp
  run_summary.cpp
  report/calibration.cpp
  report/csv_table.cpp
  report/figures.cpp
  report/ignition_peaks.cpp
  report/page.cpp
  report/run_directory.cpp
  render_command.cpp
  report/report.cpp
  stirred_gas.cpp
  sweep.cpp
  vial_motion.cpp
  vtp_writer.cpp)
# Code that includes Kokkos (kernels, the driver, whatever sees the device state).
set(MILLFIRE_DEVICE_SOURCES
  backend_probe.cpp
  contact_calibration.cpp
  frame_terms.cpp
  kokkos_session.cpp
  simulation.cpp)
add_library(millfire_core STATIC ${MILLFIRE_HOST_SOURCES} ${MILLFIRE_DEVICE_SOURCES})
target_include_directories(millfire_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(millfire_core PUBLIC millfire_kernels Kokkos::kokkos Eigen3::Eigen fmt::fmt
                      PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(millfire_core PRIVATE ${MILLFIRE_WARNINGS})
if(Kokkos_ENABLE_CUDA)
  set_source_files_properties(${MILLFIRE_HOST_SOURCES} PROPERTIES COMPILE_OPTIONS "--host-only")
endif()
if(TARGET millfire_render)
  target_link_libraries(millfire_core PUBLIC millfire_render)
  target_compile_definitions(millfire_core PUBLIC MILLFIRE_WITH_RENDER=1)
endif()

add_executable(millfire main.cpp)
target_link_libraries(millfire PRIVATE millfire_core CLI11::CLI11 tomlplusplus::tomlplusplus)
target_compile_options(millfire PRIVATE ${MILLFIRE_WARNINGS})
