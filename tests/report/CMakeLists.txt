# The measurements of docs/model.md section 8 (axial histograms, pyrometers, steady flow) and
# `millfire report`. Host code only: no Kokkos session is needed. Not in a CUDA build: the
# code is the same there, its tests run in the host builds, and the device bundle leaves
# them out.
if(Kokkos_ENABLE_CUDA)
  return()
endif()
set(sources
  axial_histogram_test.cpp
  pyrometer_test.cpp
  steady_flow_test.cpp
  ignition_peaks_test.cpp
  report_test.cpp
  impact_window_test.cpp
  summary_figures_test.cpp
  calibration_bands_test.cpp)
add_executable(millfire_report_tests ${sources})
target_link_libraries(millfire_report_tests PRIVATE millfire_report millfire_run GTest::gtest_main)
target_include_directories(millfire_report_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
millfire_host_sources(millfire_report_tests ${sources})
millfire_test_paths(millfire_report_tests)

include(GoogleTest)
gtest_discover_tests(millfire_report_tests DISCOVERY_TIMEOUT 60
  PROPERTIES
    LABELS report
    TIMEOUT 120
    ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false;OMP_WAIT_POLICY=passive")
