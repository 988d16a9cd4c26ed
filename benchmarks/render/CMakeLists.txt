# Needs the renderer (MILLFIRE_ENABLE_RENDER, OSMesa found).
if(NOT TARGET millfire_render)
  return()
endif()
add_executable(millfire_render_benchmark ${CMAKE_CURRENT_SOURCE_DIR}/../render_benchmark.cpp)
target_link_libraries(millfire_render_benchmark PRIVATE millfire_render)
target_compile_options(millfire_render_benchmark PRIVATE ${MILLFIRE_WARNINGS})
