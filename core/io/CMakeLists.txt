# Files that are whole or absent (atomic writes) and the VTK snapshots. No Kokkos.
set(sources atomic_file.cpp binary_archive.cpp staged_directory.cpp text_fields.cpp vtp_writer.cpp)
millfire_library(millfire_io ${sources})
target_link_libraries(millfire_io PUBLIC millfire_model)
millfire_host_sources(millfire_io ${sources})
