#include "report/impact_table.hpp"

#include <fmt/format.h>

#include <cmath>

#include "measure/impact_classes.hpp"
#include "measure/impact_partner.hpp"
#include "measure/measurements.hpp"
#include "report/csv_table.hpp"

namespace millfire {

std::vector<ImpactEvent> recorded_impacts(const RunDirectory& run) {
  const CsvTable& t = run.impacts;
  const auto time_in = t.numbers("time_in_s"), time_out = t.numbers("time_out_s"), ball = t.numbers("ball");
  const auto speed_in = t.numbers("normal_speed_in_m_per_s"), speed_out = t.numbers("normal_speed_out_m_per_s");
  const auto dissipated = t.numbers("dissipated_J"), powder = t.numbers("powder_dissipated_J"),
             tangential = t.numbers("tangential_dissipated_J"), trapped = t.numbers("trapped_grains");
  const auto partner = t.text("partner");
  auto at = [](const std::vector<double>& column, size_t i) { return i < column.size() ? column[i] : NAN; };
  std::vector<ImpactEvent> events;
  for (size_t i = 0; i < partner.size(); ++i) {
    ImpactEvent e;
    if (!read_impact_partner(partner[i], e) || !std::isfinite(at(ball, i))) continue;
    e.ball = static_cast<int>(at(ball, i));
    e.time_in = at(time_in, i), e.time_out = at(time_out, i);
    e.normal_speed_in = at(speed_in, i), e.normal_speed_out = at(speed_out, i);
    e.dissipated = at(dissipated, i), e.powder_dissipated = at(powder, i);
    e.tangential_dissipated = at(tangential, i);
    e.trapped_grains = std::isfinite(at(trapped, i)) ? static_cast<int>(at(trapped, i)) : -1;
    events.push_back(e);
  }
  return events;
}

PageTable impact_class_table(const RunDirectory& run) {
  const std::vector<ImpactEvent> events = recorded_impacts(run);
  const double from = json_number(run.summary_json, "impacts_from_s");
  const double start = std::isfinite(from) ? from : run.config.output.steady_state_start;
  const double threshold = run.config.output.impact_speed_threshold;
  const ImpactStatistics all = impact_statistics(events, start, threshold);
  PageTable table;
  table.title = "Ball impacts by class";
  table.note = fmt::format(
      "The impacts counted from {:.3f} s at {:g} m/s or faster, by what their geometry and energies show "
      "(docs/report.md, \"Impact classes\"): crossing, the ball came from the other base, head on; repeat, the "
      "base it last hit caught it again; side, on the cylinder's side; cushioned, its contacts with grains took "
      "at least {:g} % of the wall contact's energy.",
      start, threshold, 100 * cushion_fraction);
  table.header = {"class",
                  "impacts",
                  "mean speed (m/s)",
                  "speed sd (m/s)",
                  "mean restitution",
                  "mean dissipated (J)",
                  "mean trapped grains"};
  auto number = [](double x, const char* format) { return std::isfinite(x) ? fmt::format(format, x) : "-"; };
  auto row = [&](const std::string& name, long n, double speed, double spread, double restitution, double energy,
                 double trapped) {
    table.rows.push_back({name, std::to_string(n), number(speed, "{:.3f}"), number(spread, "{:.3f}"),
                          number(restitution, "{:.3f}"), number(energy, "{:.4g}"), number(trapped, "{:.3g}")});
  };
  for (int c = 0; c < impact_class_count; ++c) {
    const ImpactClassFigures& f = all.classes[c];
    if (c == static_cast<int>(ImpactClass::between_balls) && run.config.balls.size() < 2) continue;
    row(impact_class_name(static_cast<ImpactClass>(c)), f.impacts, f.mean_speed, f.speed_spread, f.mean_restitution,
        f.mean_dissipated, f.mean_trapped_grains);
  }
  if (all.impacts)
    row("all on the vial", all.impacts, all.mean_speed, all.speed_spread, all.mean_restitution, all.mean_dissipated,
        all.mean_trapped_grains);
  else
    row("all on the vial", 0, NAN, NAN, NAN, NAN, NAN);
  return table;
}

}  // namespace millfire
