# Needs the renderer (MILLFIRE_ENABLE_RENDER, OSMesa's headers found). Not in a CUDA build:
# render/ is host code, the same there, and its tests run in the host builds.
if(NOT TARGET millfire_render OR Kokkos_ENABLE_CUDA)
  return()
endif()
add_executable(millfire_render_tests
  camera_parsing_test.cpp
  egl_backend_test.cpp
  footage_recorder_test.cpp
  png_test_support.cpp
  png_writer_test.cpp
  render_test_support.cpp
  run_footage_test.cpp
  occlusion_cull_test.cpp
  plain_point_test.cpp
  shading_test.cpp
  sphere_projection_test.cpp
  time_stamp_test.cpp
)
target_link_libraries(millfire_render_tests PRIVATE millfire_render PNG::PNG GTest::gtest_main)
target_compile_options(millfire_render_tests PRIVATE ${MILLFIRE_WARNINGS})
# run_footage_test.cpp runs the millfire binary (tests/cli_support.hpp) on configs/.
target_include_directories(millfire_render_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
millfire_test_paths(millfire_render_tests)
include(GoogleTest)
gtest_discover_tests(millfire_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
