# `millfire report`: reads run directories and writes the page beside the paper's numbers.
# No Kokkos.
set(sources calibration.cpp csv_table.cpp figures.cpp impact_table.cpp page.cpp report.cpp run_directory.cpp)
millfire_library(millfire_report ${sources})
target_link_libraries(millfire_report PUBLIC millfire_measure millfire_io millfire_model PRIVATE tomlplusplus::tomlplusplus)
millfire_host_sources(millfire_report ${sources})
