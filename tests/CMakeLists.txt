# The physics test suite (docs/model.md sections 2-8).
# One executable, several translation units so that the Kokkos templates compile in
# parallel; a custom main initialises Kokkos once for the whole process.
# The files that compile against Kokkos (the kernels on every backend compiled in) and those
# that include no Kokkos header: in a CUDA build nvcc_wrapper hands the latter to the host
# compiler (toml++ does not get through nvcc's front end, and g++ alone is faster).
set(kokkos_sources
  kernel_system.cpp
  contact_collision_test.cpp
  hertz_contact_test.cpp
  friction_contact_test.cpp
  energy_conservation_test.cpp
  energy_balance_test.cpp
  dissipation_test.cpp
  dissipation_engine_test.cpp
  friction_dissipation_test.cpp
  run_pair_completeness_test.cpp
  pinned_reference_test.cpp
  fused_step_test.cpp
  run_divergence_test.cpp
  cohesion_test.cpp
  engine_checkpoint_test.cpp
  moving_frame_test.cpp
  kick_forms_test.cpp
  neighbor_list_test.cpp
  spatial_order_test.cpp
  strongest_hit_test.cpp
  impact_recorder_test.cpp
  stress_events_test.cpp
  backend_equivalence_test.cpp
  config_errors_test.cpp
  reaction_test.cpp
  heat_conduction_test.cpp)
set(host_sources
  test_main.cpp
  grain_sizes_test.cpp
  dose_distribution_test.cpp
  impact_classes_test.cpp
  vial_motion_test.cpp
  impact_spectrum_test.cpp
  run_directory_test.cpp
  run_directory_attacks_test.cpp
  bad_input_test.cpp
  interruption_test.cpp
  run_resume_test.cpp
  binary_archive_test.cpp
  config_fuzz_test.cpp
  config_mutator.cpp
  pinned_reference_io.cpp
  calibrate_test.cpp
  cli_test.cpp
  thread_governor_test.cpp)
add_executable(millfire_tests ${kokkos_sources} ${host_sources})
target_link_libraries(millfire_tests PRIVATE millfire_run millfire_report millfire_kernels GTest::gtest Threads::Threads tomlplusplus::tomlplusplus)
millfire_host_sources(millfire_tests ${host_sources})
# The kernel test files compiled in groups, one translation unit a group (CMake's unity
# build, GROUP mode), where MILLFIRE_TEST_UNITY is on: a group parses Kokkos', GoogleTest's
# and the engine's headers once. The sanitized and CUDA builds turn it on (CI's time is their
# CPU time); the Release build compiles each file alone. A group's files share one anonymous
# namespace, so no two of them define the same name.
option(MILLFIRE_TEST_UNITY "Compile the kernel test files in groups, one translation unit a group" OFF)
if(MILLFIRE_TEST_UNITY)
  set_target_properties(millfire_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
  set_source_files_properties(contact_collision_test.cpp hertz_contact_test.cpp friction_contact_test.cpp
                              cohesion_test.cpp PROPERTIES UNITY_GROUP contacts)
  set_source_files_properties(pinned_reference_test.cpp energy_conservation_test.cpp energy_balance_test.cpp
                              dissipation_test.cpp dissipation_engine_test.cpp friction_dissipation_test.cpp
                              PROPERTIES UNITY_GROUP energies)
  set_source_files_properties(reaction_test.cpp spatial_order_test.cpp neighbor_list_test.cpp
                              run_pair_completeness_test.cpp strongest_hit_test.cpp impact_recorder_test.cpp
                              stress_events_test.cpp heat_conduction_test.cpp
                              PROPERTIES UNITY_GROUP lists_and_events)
  set_source_files_properties(run_divergence_test.cpp engine_checkpoint_test.cpp moving_frame_test.cpp
                              kick_forms_test.cpp backend_equivalence_test.cpp config_errors_test.cpp
                              PROPERTIES UNITY_GROUP runs)
endif()
# The test files' own optimization level (empty: the build type's). The CUDA build compiles
# them at -O1: their host side is most of nvcc's time, and they run the engine's libraries,
# compiled at the build type's level.
set(MILLFIRE_TEST_OPTIMIZATION "" CACHE STRING "Optimization flag of the test files alone, e.g. -O1 (empty: the build type's)")
if(MILLFIRE_TEST_OPTIMIZATION)
  target_compile_options(millfire_tests PRIVATE ${MILLFIRE_TEST_OPTIMIZATION})
endif()
# The CLI binary under test and the source tree (configs/), in a generated header that
# tests/test_paths.hpp includes: on the command line, nvcc_wrapper's path to the host
# compiler would hand their quotes on escaped.
set(test_paths_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(GENERATE OUTPUT ${test_paths_dir}/test_build_paths.hpp
     CONTENT "#pragma once\n#define MILLFIRE_CLI \"$<TARGET_FILE:millfire>\"\n#define MILLFIRE_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\"\n")
function(millfire_test_paths target)
  add_dependencies(${target} millfire)
  target_include_directories(${target} PRIVATE ${test_paths_dir})
endfunction()
millfire_test_paths(millfire_tests)

include(GoogleTest)
# OMP_WAIT_POLICY=passive: on a loaded 2-core machine spinning OpenMP threads make the
# OpenMP runs tens of times slower; results do not depend on it.
gtest_discover_tests(millfire_tests DISCOVERY_TIMEOUT 60
  PROPERTIES
    LABELS physics
    TIMEOUT 300
    ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false;OMP_WAIT_POLICY=passive")

add_subdirectory(report)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt AND TARGET millfire_render)
  add_subdirectory(render)
endif()

# The libraries' arrows point one way and no header is named by a ../ path.
find_package(Python3 COMPONENTS Interpreter)
# A sweep's runs shared by a job array's tasks and by MPI ranks give the sweep's tables.
if(Python3_Interpreter_FOUND)
  add_test(NAME ensemble_sweeps COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/ensemble_test.py
           $<TARGET_FILE:millfire> ${PROJECT_SOURCE_DIR} "${MILLFIRE_MPIEXEC}")
  set_tests_properties(ensemble_sweeps PROPERTIES LABELS ensemble TIMEOUT 900
                       ENVIRONMENT "OMP_PROC_BIND=false;OMP_WAIT_POLICY=passive")
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME library_layers COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(library_layers PROPERTIES LABELS structure)
endif()
# The README's and the docs' results tables are those scripts/benchmark_tables.py makes from
# the benchmarks' JSON in benchmarks/results/.
if(Python3_Interpreter_FOUND)
  add_test(NAME benchmark_tables COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/benchmark_tables_test.py
                                         ${PROJECT_SOURCE_DIR})
  set_tests_properties(benchmark_tables PROPERTIES LABELS structure)
endif()
# The peer race's and the friction comparison's millfire configs are configs millfire
# accepts (a key's range once refused the race's settling criterion, and every millfire run
# of the race failed).
add_test(NAME peer_benchmark_configs COMMAND bash ${PROJECT_SOURCE_DIR}/benchmarks/peer/run_peer_benchmark.sh --check
                                             --millfire $<TARGET_FILE:millfire>)
set_tests_properties(peer_benchmark_configs PROPERTIES LABELS structure)
if(Python3_Interpreter_FOUND)
  add_test(NAME friction_comparison_configs
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/benchmarks/peer/run_friction_comparison.py --check
                   --millfire $<TARGET_FILE:millfire>)
  set_tests_properties(friction_comparison_configs PROPERTIES LABELS structure)
endif()
