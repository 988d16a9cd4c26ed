#pragma once
// The impact-energy spectrum: the counted ball impacts' dissipated energies (impacts.csv's
// dissipated_J) in logarithmic bins, apart for the impacts on the vial and those between
// balls: how many fall in each bin and the energy they hold. impact_spectrum.csv.
#include <string>
#include <vector>

#include "kernels/impact_event.hpp"

namespace millfire {

struct ImpactSpectrumBin {
  double low = 0, high = 0;  // J
  long wall_impacts = 0, ball_impacts = 0;
  double wall_energy = 0, ball_energy = 0;  // J
};

// Five bins a decade from 1e-9 J to 10 J (an impact outside goes to the first or the last);
// the impacts that open at or after `from_time` at `speed_threshold` or faster, with an
// energy (accounted, > 0).
std::vector<ImpactSpectrumBin> impact_spectrum(const std::vector<ImpactEvent>& events, double from_time,
                                               double speed_threshold);
std::string impact_spectrum_csv(const std::vector<ImpactSpectrumBin>& bins);

}  // namespace millfire
