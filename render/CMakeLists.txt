# millfire_render: off-screen camera footage (OSMesa or EGL, libpng, ffmpeg pipe).
# Plain host C++17 (also C++20); no Kokkos, so nvcc_wrapper builds it as host code.

find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
endif()
if(NOT OSMESA_FOUND)
  message(FATAL_ERROR
    "millfire render: OSMesa not found (pkg-config osmesa). Install the Debian package "
    "libosmesa6-dev (apt-get install libosmesa6-dev pkg-config), or configure with "
    "-DMILLFIRE_ENABLE_RENDER=OFF.")
endif()

add_library(millfire_render STATIC
  bitmap_font.cpp
  camera_parsing.cpp
  camera_view.cpp
  egl_context.cpp
  exposure_pass.cpp
  footage_recorder.cpp
  frame_encoder.cpp
  gl_context.cpp
  gl_functions.cpp
  movie_writer.cpp
  occlusion_cull.cpp
  osmesa_context.cpp
  planck_table.cpp
  point_splat.cpp
  png_writer.cpp
  render_target.cpp
  scene_renderer.cpp
  shader_program.cpp
  shaders.cpp
  splat_pass.cpp
  sphere_pass.cpp
  vial_pass.cpp
)
add_library(millfire::render ALIAS millfire_render)
# Users include "render/footage.hpp"; render's own files include each other by bare name.
target_include_directories(millfire_render
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(millfire_render PUBLIC cxx_std_17)
target_link_libraries(millfire_render
  PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus
  PRIVATE PNG::PNG Threads::Threads ${CMAKE_DL_LIBS})
# OSMesa and EGL are opened at run time (osmesa_context.cpp, egl_context.cpp): their
# headers are needed to build, their libraries only where a backend is used.
target_include_directories(millfire_render PRIVATE ${OSMESA_INCLUDE_DIRS})
target_compile_options(millfire_render PRIVATE ${MILLFIRE_WARNINGS})
if(Kokkos_ENABLE_CUDA)
  # Host code: in a CUDA build nvcc_wrapper hands it to the host compiler.
  get_target_property(millfire_render_sources millfire_render SOURCES)
  set_source_files_properties(${millfire_render_sources} PROPERTIES COMPILE_OPTIONS "--host-only")
endif()
