# The command line: run, sweep, calibrate, report, render, check, backends.
set(sources arguments.cpp main.cpp openmp_environment.cpp render_command.cpp)
add_executable(millfire ${sources})
target_include_directories(millfire PRIVATE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(millfire PRIVATE millfire_run millfire_report CLI11::CLI11 tomlplusplus::tomlplusplus)
millfire_host_sources(millfire ${sources})
# build/core/millfire, where the README and the scripts look for it.
set_target_properties(millfire PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/core)
