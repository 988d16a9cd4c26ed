# Benchmarks print tables and write JSON; speed targets live here, never in tests.
find_package(CLI11 REQUIRED)
add_executable(millfire_step_benchmark step_throughput.cpp)
target_link_libraries(millfire_step_benchmark PRIVATE millfire_engine millfire_kernels CLI11::CLI11 fmt::fmt)
target_compile_definitions(millfire_step_benchmark PRIVATE MILLFIRE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
target_compile_options(millfire_step_benchmark PRIVATE ${MILLFIRE_WARNINGS})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt AND TARGET millfire_render)
  add_subdirectory(render)
endif()
