# millfire's host side, one library per concern. Headers are included by their folder
# ("model/config.hpp", "kernels/vec3.hpp"), and the arrows point one way:
#   app -> run -> engine -> kernels        app -> report -> measure -> io -> model
#   run -> measure, io, model               engine -> model
# Only engine/ (and kernels/) compile against Kokkos; tests/layers_test.py checks the arrows.

# A library of host code: no Kokkos headers. In a CUDA build nvcc_wrapper hands its sources
# to the host compiler (toml++ does not get through nvcc's front end, and g++ is faster).
function(millfire_host_sources target)
  target_compile_options(${target} PRIVATE ${MILLFIRE_WARNINGS})
  if(Kokkos_ENABLE_CUDA)
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS "--host-only")
  endif()
endfunction()

function(millfire_library target)
  add_library(${target} STATIC ${ARGN})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/core ${PROJECT_SOURCE_DIR})
  target_compile_features(${target} PUBLIC cxx_std_17)
endfunction()

add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(engine)
add_subdirectory(measure)
add_subdirectory(report)
add_subdirectory(run)
add_subdirectory(app)
