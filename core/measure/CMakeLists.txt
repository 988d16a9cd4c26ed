# What a run measures, on host copies of its state: the observer interface, the stroke axis,
# the phase histograms, the steady flow, the pyrometers, the impact statistics, the impact
# partners' names, the ignition peaks, the grains' doses at the steady flow's start and the heat's temperatures. No Kokkos.
set(sources dissipation_series.cpp ignition_peaks.cpp impact_classes.cpp impact_partner.cpp impact_spectrum.cpp measurements.cpp phase_histograms.cpp pyrometers.cpp steady_doses.cpp steady_flow.cpp stress_figures.cpp stroke_axis.cpp temperatures.cpp)
millfire_library(millfire_measure ${sources})
target_link_libraries(millfire_measure PUBLIC millfire_io millfire_model)
millfire_host_sources(millfire_measure ${sources})
