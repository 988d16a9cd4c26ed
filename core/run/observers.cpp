#include "run/observers.hpp"

#include "measure/phase_histograms.hpp"
#include "measure/pyrometers.hpp"
#include "measure/steady_doses.hpp"
#include "measure/steady_flow.hpp"
#include "measure/temperatures.hpp"
#include "run/footage_observer.hpp"

namespace millfire {

std::vector<std::unique_ptr<RunObserver>> make_observers(const RunConfig& config, const VialMotion& motion,
                                                         const std::filesystem::path& run_dir, bool render) {
  std::vector<std::unique_ptr<RunObserver>> observers;
  const StrokeAxis stroke = stroke_axis(motion);
  const double period = motion.period(), length = config.vial.length;

  PhaseHistogramParams histograms;  // Fig. 3
  histograms.start_time = config.output.steady_state_start;
  observers.push_back(std::make_unique<PhaseHistograms>(histograms, length, period, stroke));
  observers.push_back(std::make_unique<SteadyFlow>(SteadyFlowParams{}, length, period));
  if (config.output.dissipation_interval > 0 && config.powder.count > 0)
    observers.push_back(std::make_unique<SteadyFlowDoses>(config.output.steady_state_start));
  if (config.reaction.enabled && config.powder.count > 0) {  // Fig. 1
    PyrometerParams pyrometers;
    pyrometers.start_time = config.reaction.ignition_start_time;
    observers.push_back(std::make_unique<Pyrometers>(pyrometers, stroke));
  }
  if (config.thermal.enabled) observers.push_back(std::make_unique<Temperatures>(config.output.thermal_interval));
  if (render)
    if (auto footage = make_footage_observer(config, motion, run_dir))
      observers.push_back(std::move(footage));  // Figs. 2, 5
  return observers;
}

}  // namespace millfire
