#pragma once
// The report's table of the ball's impacts by class (measure/impact_classes.hpp), read back
// from the run's impacts.csv: the counted impacts of each class beside all of them.
#include <vector>

#include "kernels/impact_event.hpp"
#include "report/page.hpp"
#include "report/run_directory.hpp"

namespace millfire {

// The impacts of impacts.csv, as the run recorded them (rows whose partner is neither a
// wall nor a ball are skipped; a file without the energy columns reads them as NaN).
std::vector<ImpactEvent> recorded_impacts(const RunDirectory& run);

// Over the impacts the run's means count (from the summary's impacts_from_s, at
// output.impact_speed_threshold_m_per_s or faster).
PageTable impact_class_table(const RunDirectory& run);

}  // namespace millfire
