// The calibration table's verdicts (core/report/calibration.hpp) at the edges of each
// target's band: at an edge and just inside it a row passes, just outside it misses, and
// no row's verdict depends on another's. First on the table itself, then through
// `millfire report` on run directories written by the run's own writers (summary_json,
// the steady-flow observer, the run's CSV formats) from inputs built to give each figure.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "measure/impact_partner.hpp"
#include "measure/measurements.hpp"
#include "measure/steady_flow.hpp"
#include "model/config.hpp"
#include "report/calibration.hpp"
#include "report/csv_table.hpp"
#include "report/figures.hpp"
#include "report/report.hpp"
#include "report/run_directory.hpp"
#include "run/run.hpp"

namespace millfire {
namespace {

namespace fs = std::filesystem;

// The bands of docs/model.md section 9 (docs/report.md).
const std::map<std::string, std::pair<double, double>> bands = {
    {"steady_flow", {0.5, 1.5}},  {"restitution", {0.45, 0.55}}, {"impact_speed", {4.2, 5.6}},
    {"time_to_95", {0.04, 0.17}}, {"cycles_to_95", {1, 3}},      {"ignition_peaks", {0.75, 1.0}},
};

double SeedFigures::*member(const std::string& id) {
  if (id == "steady_flow") return &SeedFigures::time_to_steady_flow;
  if (id == "restitution") return &SeedFigures::restitution;
  if (id == "impact_speed") return &SeedFigures::impact_speed;
  if (id == "time_to_95") return &SeedFigures::time_to_95;
  if (id == "cycles_to_95") return &SeedFigures::cycles_to_95;
  return &SeedFigures::ignition_peak_fraction;
}

// Every figure in the middle of its band.
SeedFigures middle() {
  SeedFigures f;
  for (const auto& [id, band] : bands) f.*member(id) = 0.5 * (band.first + band.second);
  return f;
}

struct Edge {
  const char* name;
  double value;
  bool pass;
};
// Each edge, a thousandth of the band's width inside and outside it.
std::vector<Edge> edges(const std::pair<double, double>& band) {
  const double low = band.first, high = band.second, d = 1e-3 * (high - low);
  return {{"at the low edge", low, true},
          {"just inside the low edge", low + d, true},
          {"just below the band", low - d, false},
          {"at the high edge", high, true},
          {"just inside the high edge", high - d, true},
          {"just above the band", high + d, false}};
}

const CalibrationRow& row(const std::vector<CalibrationRow>& rows, const std::string& id) {
  for (const auto& r : rows)
    if (r.id == id) return r;
  throw std::runtime_error("no row " + id);
}

TEST(CalibrationBands, TheTableHasTheDocumentedBands) {
  const auto rows = calibration_table({middle()}, {});
  ASSERT_EQ(rows.size(), bands.size());
  for (const auto& r : rows) {
    ASSERT_EQ(bands.count(r.id), 1u) << r.id;
    EXPECT_EQ(r.band_low, bands.at(r.id).first) << r.id;
    EXPECT_EQ(r.band_high, bands.at(r.id).second) << r.id;
    EXPECT_TRUE(r.pass) << r.id << ": the middle of the band";
  }
}

TEST(CalibrationBands, EachRowPassesAtAndInsideItsEdgesAndMissesJustOutside) {
  for (const auto& [id, band] : bands)
    for (const Edge& e : edges(band)) {
      SeedFigures f = middle();
      f.*member(id) = e.value;
      const auto rows = calibration_table({f}, {});
      for (const auto& r : rows)
        EXPECT_EQ(r.pass, r.id == id ? e.pass : true) << id << " " << e.name << ": row " << r.id;
      const CalibrationRow& r = row(rows, id);
      EXPECT_EQ(r.mean, e.value) << id;
      EXPECT_EQ(r.seeds, 1) << id;
      EXPECT_EQ(r.note.empty(), e.pass) << id << " " << e.name << ": a miss says what was tried";
      // The value shown lies on its verdict's side of the edge.
      const double shown = std::stod(value_cell(r));
      EXPECT_EQ(shown >= band.first && shown <= band.second, e.pass) << id << " " << e.name << ": " << value_cell(r);
    }
}

// The band applies to the mean over the seeds that have a value; a seed without one
// (NaN: not reached) is left out of the mean and counted apart.
TEST(CalibrationBands, TheMeanOverTheSeedsWithAValueDecides) {
  SeedFigures a = middle(), b = middle(), c = middle();
  a.restitution = 0.44;  // outside the band alone
  b.restitution = 0.50;
  c.restitution = 0.53;
  const CalibrationRow r = row(calibration_table({a, b, c}, {}), "restitution");
  EXPECT_TRUE(r.pass);
  EXPECT_NEAR(r.mean, 0.49, 1e-15);
  EXPECT_NEAR(r.sd, std::sqrt((0.05 * 0.05 + 0.01 * 0.01 + 0.04 * 0.04) / 2), 1e-15);
  EXPECT_EQ(r.min, 0.44);
  EXPECT_EQ(r.max, 0.53);
  EXPECT_EQ(r.seeds, 3);
  c.restitution = NAN;
  b.restitution = 0.45;
  const CalibrationRow without = row(calibration_table({a, b, c}, {}), "restitution");
  EXPECT_FALSE(without.pass);  // mean 0.445 of two seeds
  EXPECT_NEAR(without.mean, 0.445, 1e-15);
  EXPECT_EQ(without.seeds, 2);
  EXPECT_EQ(without.seeds_total, 3);
  SeedFigures none = middle();
  none.time_to_95 = NAN;
  const CalibrationRow unreached = row(calibration_table({none}, {}), "time_to_95");
  EXPECT_FALSE(unreached.pass);
  EXPECT_EQ(value_cell(unreached), "not reached (0 of 1 seeds)");
}

// What a run directory is built to give. Negative times and NaN means: not reached.
struct Wanted {
  double steady_flow = -1, restitution = NAN, impact_speed = NAN, time_to_95 = -1, cycles_to_95 = -1;
  int peaks_after = 0, peaks_before = 0;  // ignition bursts T/8 and 3T/8 after a reversal
};

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A run directory of the small test case whose figures are `w`, each from inputs run
// through the function the run computes it with:
//  - steady_flow.json from the steady-flow observer, fed the powder all at one end for 4
//    cycles and spread evenly for 16 more (its period chosen so that cycle 4 falls at the
//    wanted time), or 5 cycles only (no verdict);
//  - the impact means from impact_statistics over impacts around the steady flow's start:
//    before it and below the speed threshold, impacts far from the wanted means;
//  - the reaction figures from 20 grains' ignition times, the 19th (95 %) at the wanted
//    time after the first, the frequency set to give the wanted cycles;
//  - reversals.csv from vial_reversals, reaction.csv with bursts of ignitions at T/8
//    (peaks after a reversal) and 3T/8 (before the next) after the reversals.
void build_run_directory(const fs::path& dir, const Wanted& w) {
  fs::create_directories(dir);
  RunConfig config = load_config_file(test::source_file("configs/small_test.toml"));
  config.powder.count = 20;
  if (w.time_to_95 > 0) config.motion.frequency = w.cycles_to_95 / w.time_to_95;
  const auto motion = make_vial_motion(config.motion);
  const double T = motion->period();

  // Steady flow.
  const double L = config.vial.length;
  const int K = w.steady_flow >= 0 ? 20 : 5, settled_from = 4;
  SteadyFlow flow(SteadyFlowParams{}, L, w.steady_flow >= 0 ? w.steady_flow / (settled_from + 0.25) : T);
  HostState state;
  for (int k = 0; k < K; ++k) {
    state.powder_position.clear();
    for (int b = 0; b < 12; ++b)
      state.powder_position.insert(state.powder_position.end(),
                                   {k < settled_from ? -0.475 * L : -0.5 * L + (b + 0.5) * L / 12, 0, 0});
    state.time = flow.next_time();
    flow.observe(state, motion->at(state.time));
  }
  flow.finish(dir);

  RunSummary s;
  s.particles = config.powder.count;
  const SteadyFlowAnalysis a = flow.analysis();
  s.steady_flow_time = a.time;
  s.steady_flow_judged = a.judged;
  s.impacts_from = s.steady_flow_time >= 0 ? s.steady_flow_time : config.output.steady_state_start;

  // Impacts: two in the window with the wanted means, one before it, one too slow.
  const double threshold = config.output.impact_speed_threshold, from = s.impacts_from;
  std::vector<ImpactEvent> events;
  auto impact = [&](double t, double speed, double restitution, Wall wall) {
    ImpactEvent e;
    e.time_in = t;
    e.time_out = t + 5e-5;
    e.normal_speed_in = speed;
    e.normal_speed_out = restitution * speed;
    e.wall = static_cast<int>(wall);
    events.push_back(e);
  };
  if (from > 0) impact(0.5 * from, 9.5, 0.95, Wall::base_minus_x);
  if (std::isfinite(w.impact_speed)) {
    impact(from + 0.01, w.impact_speed - 0.25, w.restitution - 0.02, Wall::base_plus_x);
    impact(from + 0.03, w.impact_speed + 0.25, w.restitution + 0.02, Wall::side);
    impact(from + 0.04, 2 * w.impact_speed, 0.9, Wall::side);  // made one between two balls: not the vial's
    events.back().wall = -1;
    events.back().other_ball = 1;
  }
  impact(from + 0.02, 0.5 * threshold, 0.1, Wall::base_minus_x);
  s.impacts = impact_statistics(events, from, threshold);
  std::string impacts =
      "time_in_s,time_out_s,ball,partner,normal_speed_in_m_per_s,normal_speed_out_m_per_s,restitution\n";
  for (const auto& e : events)
    impacts +=
        fmt::format("{:.7f},{:.7f},{},{},{:.6g},{:.6g},{:.6g}\n", e.time_in, e.time_out, e.ball, impact_partner_name(e),
                    e.normal_speed_in, e.normal_speed_out, e.normal_speed_out / e.normal_speed_in);
  write(dir / "impacts.csv", impacts);

  // Reaction: 20 grains from t0; the 19th at t0 + time_to_95, or only 10 ever.
  const double t0 = config.reaction.ignition_start_time;
  std::vector<double> ignition(20, -1.0);
  for (int k = 0; k < (w.time_to_95 > 0 ? 20 : 10); ++k)
    ignition[k] = k < 18 ? t0 + k * (w.time_to_95 > 0 ? w.time_to_95 : 0.05) / 19 : t0 + w.time_to_95 + 0.01 * (k - 18);
  s.reaction = reaction_figures(ignition, config.motion.frequency);

  const int bursts = w.peaks_after + w.peaks_before;
  s.end_time = t0 + (bursts + 2) * T / 2;
  config.run.end_time = s.end_time;
  s.reversals = vial_reversals(*motion, s.reaction.first_ignition, s.end_time, 1e-4);
  std::string reversals = "reversal_time_s\n";
  for (double r : s.reversals) reversals += fmt::format("{:.7f}\n", r);
  write(dir / "reversals.csv", reversals);
  std::vector<double> centres;
  for (int j = 0; j < bursts; ++j) centres.push_back(s.reversals.at(j) + (j < w.peaks_after ? T / 8 : 3 * T / 8));
  std::string reaction =
      "time_s,reacting,new_ignitions,mean_temperature_K,vial_stroke_position_m,"
      "vial_axial_velocity_m_per_s\n";
  const double dt = config.run.time_step, every = config.output.reaction_interval;
  const long step = std::lround(every / dt), first = std::lround(t0 / dt) - step, last = std::lround(s.end_time / dt);
  long reacting = 0;
  for (long k = first; k <= last; k += step) {
    const double t = k * dt;
    double fresh = 0;
    for (double c : centres) fresh += 40 * std::exp(-std::pow((t - c) / 1.5e-3, 2));
    reacting += std::lround(fresh);
    const RigidKinematics vial = motion->at(t);
    reaction += fmt::format("{:.7f},{},{},{:.6g},{:.7g},{:.7g}\n", t, reacting, std::lround(fresh),
                            298 + 1e-3 * reacting, vial.position.x(), vial.axial_velocity());
  }
  write(dir / "reaction.csv", reaction);

  write(dir / "config.resolved.toml", resolved_config_toml(config));
  write(dir / "summary.json", summary_json(config, s));
}

// The report's verdict and value per row of report.md's table.
struct Verdict {
  std::string value;
  bool pass = false;
};
std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}
std::map<std::string, Verdict> report_verdicts(const fs::path& dir) {
  const std::string md = read_text(dir / "report.md");
  std::map<std::string, Verdict> out;
  for (const auto& r : calibration_table({}, {})) {
    const size_t at = md.find("| " + r.target + " |");
    if (at == std::string::npos) continue;
    std::vector<std::string> cells;  // "| target | paper | band | value | result |"
    std::stringstream line(md.substr(at + 1, md.find('\n', at) - at - 1));
    for (std::string cell; std::getline(line, cell, '|');) cells.push_back(trimmed(cell));
    if (cells.size() != 5) continue;
    out[r.id] = {cells[3], cells[4] == "pass"};
  }
  return out;
}

std::map<std::string, Verdict> run_report_on(const fs::path& dir, const Wanted& w) {
  build_run_directory(dir, w);
  ReportOptions options;
  options.print_table = false;
  options.gnuplot = "/nonexistent/gnuplot";  // the page and its table without figures
  EXPECT_EQ(run_report(dir, options), 1);
  return report_verdicts(dir);
}

// Each case puts every figure at the same place relative to its band, a thousandth of its
// width from an edge; the ignition peaks' fraction goes in whole peaks (3 of 4 at the low
// edge, 4 of 5 and 6 of 7 inside, 5 of 7 below) and cannot exceed its high edge, 1.
TEST(CalibrationBands, TheReportGivesEachRowsVerdictAtItsEdgesFromTheRunsFiles) {
  struct Case {
    const char* name;
    double where;  // fraction of each band's width from its low edge
    bool pass;
    int peaks_after, peaks_before;
    bool peaks_pass;
  };
  const Case cases[] = {
      {"at the low edges", 0, true, 3, 1, true},
      {"just inside the low edges", 1e-3, true, 4, 1, true},
      {"just below the bands", -1e-3, false, 5, 2, false},
      {"at the high edges", 1, true, 4, 0, true},
      {"just inside the high edges", 1 - 1e-3, true, 6, 1, true},
      {"just above the bands", 1 + 1e-3, false, 2, 2, false},
  };
  test::ScratchDir scratch;
  int n = 0;
  for (const Case& c : cases) {
    auto value = [&](const char* id) {
      const auto& band = bands.at(id);
      return band.first + c.where * (band.second - band.first);
    };
    Wanted w;
    w.steady_flow = value("steady_flow");
    w.restitution = value("restitution");
    w.impact_speed = value("impact_speed");
    w.time_to_95 = value("time_to_95");
    w.cycles_to_95 = value("cycles_to_95");
    w.peaks_after = c.peaks_after;
    w.peaks_before = c.peaks_before;
    const auto verdicts = run_report_on(scratch.path() / fmt::format("run{}", n++), w);
    ASSERT_EQ(verdicts.size(), bands.size()) << c.name;
    for (const auto& [id, v] : verdicts)
      EXPECT_EQ(v.pass, id == "ignition_peaks" ? c.peaks_pass : c.pass) << c.name << ": " << id << " = " << v.value;
    const double fraction = static_cast<double>(c.peaks_after) / (c.peaks_after + c.peaks_before);
    EXPECT_EQ(verdicts.at("ignition_peaks").value, fmt::format("{:.3g} (1 of 1 seeds)", fraction)) << c.name;
    // Each value as the run's files give it, shown on its verdict's side of the edge.
    for (const auto& [id, want] : std::map<std::string, double>{{"steady_flow", w.steady_flow},
                                                                {"restitution", w.restitution},
                                                                {"impact_speed", w.impact_speed},
                                                                {"time_to_95", w.time_to_95},
                                                                {"cycles_to_95", w.cycles_to_95}}) {
      const double shown = std::stod(verdicts.at(id).value);
      EXPECT_NEAR(shown, want, 5e-3 * want) << c.name << ": " << id;
      EXPECT_EQ(shown >= bands.at(id).first && shown <= bands.at(id).second, c.pass)
          << c.name << ": " << id << " shown as " << verdicts.at(id).value;
    }
  }
}

// Just outside a band, three digits would show its edge: the table shows as many more as
// it takes to tell the mean from the edge.
TEST(CalibrationBands, AMeanJustOutsideIsNotShownAsTheEdge) {
  Wanted w;
  w.steady_flow = 1.5004;
  w.restitution = 0.4499;
  w.impact_speed = 4.1986;
  w.time_to_95 = 0.17013;
  w.cycles_to_95 = 0.9996;
  w.peaks_after = 5;
  w.peaks_before = 2;
  test::ScratchDir scratch;
  const auto verdicts = run_report_on(scratch.path() / "run", w);
  const std::map<std::string, std::string> want = {
      {"steady_flow", "1.5004 s (1 of 1 seeds)"},   {"restitution", "0.4499 (1 of 1 seeds)"},
      {"impact_speed", "4.199 m/s (1 of 1 seeds)"}, {"time_to_95", "0.1701 s (1 of 1 seeds)"},
      {"cycles_to_95", "0.9996 (1 of 1 seeds)"},    {"ignition_peaks", "0.714 (1 of 1 seeds)"}};
  for (const auto& [id, text] : want) {
    EXPECT_FALSE(verdicts.at(id).pass) << id;
    EXPECT_EQ(verdicts.at(id).value, text) << id;
  }
}

// A run that reached nothing: every row "not reached", every row a miss.
TEST(CalibrationBands, ARunThatReachedNothingMissesEveryRow) {
  test::ScratchDir scratch;
  const auto verdicts = run_report_on(scratch.path() / "run", Wanted{});
  ASSERT_EQ(verdicts.size(), bands.size());
  for (const auto& [id, v] : verdicts) {
    EXPECT_FALSE(v.pass) << id;
    EXPECT_EQ(v.value, "not reached (0 of 1 seeds)") << id;
  }
}

// The impact figures draw the impacts the summary's means count: the same window, the
// same threshold, read back from impacts.csv, and none between two balls.
TEST(CalibrationBands, TheImpactFiguresCountTheSummarysImpacts) {
  test::ScratchDir scratch;
  Wanted w;
  w.steady_flow = 0.8;
  w.impact_speed = 4.9;
  w.restitution = 0.5;
  build_run_directory(scratch.path(), w);
  const RunDirectory run = read_run_directory(scratch.path());
  const CountedImpacts counted = counted_impacts(run);
  ASSERT_EQ(counted.speed.size(), 2u);
  EXPECT_EQ(json_number(run.summary_json, "impacts_counted"), 2);
  EXPECT_EQ(json_number(run.summary_json, "ball_ball_impacts_counted"), 1);
  EXPECT_NEAR(json_number(run.summary_json, "mean_ball_ball_impact_speed_m_per_s"), 9.8, 1e-5);
  EXPECT_NEAR(json_number(run.summary_json, "impacts_from_s"), 0.8, 1e-12);
  EXPECT_NEAR(0.5 * (counted.speed[0] + counted.speed[1]), 4.9, 1e-5);
  EXPECT_NEAR(0.5 * (counted.restitution[0] + counted.restitution[1]), 0.5, 1e-5);
  EXPECT_NEAR(json_number(run.summary_json, "mean_impact_speed_m_per_s"), 4.9, 1e-5);
  EXPECT_NEAR(json_number(run.summary_json, "mean_restitution"), 0.5, 1e-5);
}

}  // namespace
}  // namespace millfire
