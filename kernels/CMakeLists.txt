# Kokkos kernels only: no I/O, no config parsing.
add_library(millfire_kernels STATIC cell_grid.cpp verlet.cpp)
target_include_directories(millfire_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(millfire_kernels PUBLIC Kokkos::kokkos)
target_compile_options(millfire_kernels PRIVATE ${MILLFIRE_WARNINGS})
