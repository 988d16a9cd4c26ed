# The model as data: parameters and their defaults, the config file and its schema, the
# vial's motion, the initial placement, the contact durations. No Kokkos.
file(READ ${PROJECT_SOURCE_DIR}/configs/paper_case.toml MILLFIRE_PAPER_CASE_TOML)
configure_file(default_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/model/default_config.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/paper_case.toml)

set(sources config_reader.cpp config_writer.cpp config_reference.cpp config_validation.cpp config_text.cpp
            material_moduli.cpp config_override.cpp contact_durations.cpp grain_sizes.cpp initial_placement.cpp neighbor_reach.cpp
            toml_nesting.cpp vial_motion.cpp)
millfire_library(millfire_model ${sources})
target_include_directories(millfire_model PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(millfire_model PUBLIC Eigen3::Eigen fmt::fmt PRIVATE tomlplusplus::tomlplusplus)
millfire_host_sources(millfire_model ${sources})
