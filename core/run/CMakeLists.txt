# The driver: settling, the loop of events, steps and outputs, the observers and footage,
# the summary, sweeps over seeds and parameters, and the calibration searches. No Kokkos.
set(sources calibrate.cpp checkpoint.cpp footage_observer.cpp ignition_schedule.cpp interruption.cpp observers.cpp run.cpp
            run_outputs.cpp run_summary.cpp summary_record.cpp sweep.cpp)
millfire_library(millfire_run ${sources})
target_link_libraries(millfire_run PUBLIC millfire_engine millfire_measure millfire_io millfire_model
                      PRIVATE tomlplusplus::tomlplusplus)
if(TARGET millfire_render)
  target_link_libraries(millfire_run PUBLIC millfire_render)
  target_compile_definitions(millfire_run PRIVATE MILLFIRE_WITH_RENDER=1)
endif()
# Numbers, not a quoted string: nvcc_wrapper passes a string definition on mangled.
target_compile_definitions(millfire_run PRIVATE MILLFIRE_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
                           MILLFIRE_VERSION_MINOR=${PROJECT_VERSION_MINOR} MILLFIRE_VERSION_PATCH=${PROJECT_VERSION_PATCH})
millfire_host_sources(millfire_run ${sources})
