# Files that are whole or absent (atomic writes) and the VTK snapshots. No Kokkos.
set(sources atomic_file.cpp binary_archive.cpp exclusive_file.cpp kill_point.cpp run_marker.cpp sealed_record.cpp
  staged_directory.cpp text_fields.cpp vtp_writer.cpp)
millfire_library(millfire_io ${sources})
find_package(ZLIB REQUIRED)
target_link_libraries(millfire_io PUBLIC millfire_model PRIVATE ZLIB::ZLIB)
millfire_host_sources(millfire_io ${sources})
