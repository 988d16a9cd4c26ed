// `millfire report` on prepared run directories: every figure and the page are written,
// and the page shows only files that exist.
#include "report/report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include "kernels/stress_bins.hpp"
#include "measure/impact_spectrum.hpp"
#include "measure/phase_histograms.hpp"
#include "measure/pyrometers.hpp"
#include "measure/steady_flow.hpp"
#include "measure/stress_figures.hpp"
#include "model/config.hpp"
#include "report/calibration.hpp"
#include "report/csv_table.hpp"
#include "report/figures.hpp"
#include "test_paths.hpp"

namespace millfire {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

class Scratch {
 public:
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("millfire_report_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Scratch() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const char tiny_png[] =
    "\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x01\0\0\0\x01\x08\0\0\0\0\x3a\x7e\x9b\x55\0\0\0\nIDATx\x9c"
    "c`\0\0\0\x02\0\x01\xe2\x21\xbc\x33\0\0\0\0IEND\xae\x42\x60\x82";

// A complete run directory of the small test case, written by hand and by the observers
// themselves, with ignition bursts just after the vial reversals.
void prepare_run(const fs::path& dir) {
  const RunConfig config = load_config_file(test::source_file("configs/small_test.toml"));
  write(dir / "config.resolved.toml", resolved_config_toml(config));
  const auto motion = make_vial_motion(config.motion);
  const double T = motion->period();
  std::string reaction =
      "time_s,reacting,new_ignitions,mean_temperature_K,vial_stroke_position_m,"
      "vial_axial_velocity_m_per_s\n";
  std::string reversals = "reversal_time_s\n";
  for (int k = 0; k < 6; ++k) reversals += std::to_string((k / 2 + (k % 2 ? 0.75 : 0.25)) * T) + "\n";
  int reacting = 0;
  for (int i = 0; i * 5e-5 < 3 * T; ++i) {
    const double t = i * 5e-5, phase = std::fmod(t / T, 0.5);         // reversals at phases 1/4 and 3/4
    const int fresh = std::abs(phase - (0.25 + 0.1)) < 0.02 ? 2 : 0;  // bursts 0.1 T after each reversal
    reacting = std::min(300, reacting + fresh);
    reaction += std::to_string(t) + "," + std::to_string(reacting) + "," + std::to_string(fresh) + "," +
                std::to_string(298 + 1885.0 * reacting / 300) + ",0,0\n";
  }
  write(dir / "reaction.csv", reaction);
  write(dir / "reversals.csv", reversals);
  write(dir / "impacts.csv",
        "time_in_s,time_out_s,ball,partner,normal_speed_in_m_per_s,normal_speed_out_m_per_s,"
        "restitution,dissipated_J,tangential_dissipated_J,powder_dissipated_J,class\n"
        "0.01,0.0101,0,base_plus_x,2.0,1.0,0.5,0.012,0,1e-5,crossing\n"
        "0.05,0.0501,0,base_minus_x,2.2,1.2,0.545,0.014,0,2e-5,crossing\n"
        "0.09,0.0901,0,side,0.3,0.1,0.33,1e-4,0,0,side\n");
  // The accounting's files: the energies growing at 1 W and 2 W, and the impacts' spectrum.
  std::string dissipation =
      "time_s,particle_particle_J,particle_vial_J,ball_particle_J,ball_vial_J,ball_ball_J,total_J\n";
  for (int k = 0; k <= 200; ++k)
    dissipation += fmt::format("{:.4f},{:.6g},0,0,{:.6g},0,{:.6g}\n", 1e-3 * k, 1e-3 * k, 2e-3 * k, 3e-3 * k);
  write(dir / "dissipation.csv", dissipation);
  ImpactEvent a, b;
  a.time_in = 0.01, a.normal_speed_in = 2.0, a.dissipated = 0.012;
  b.time_in = 0.05, b.normal_speed_in = 2.2, b.dissipated = 0.014;
  write(dir / "impact_spectrum.csv", impact_spectrum_csv(impact_spectrum({a, b}, 0, 0.5)));
  std::vector<double> stress(2 * stress_bins, 0);  // grain stress events in two bins
  stress[2 * 40] = 30, stress[2 * 40 + 1] = 2e6, stress[2 * 45] = 5, stress[2 * 45 + 1] = 3e6;
  write(dir / "stress_spectrum.csv", stress_spectrum_csv(stress_spectrum({}, stress)));
  write(dir / "summary.json",
        "{\n  \"end_time_s\": 0.2,\n  \"impacts_counted\": 2,\n  \"mean_impact_speed_m_per_s\": "
        "2.1,\n  \"mean_restitution\": 0.52,\n  \"first_ignition_s\": 0.0,\n  \"time_to_95_s\": "
        "0.1,\n  \"cycles_to_95\": 1.4,\n  \"complete\": true\n}\n");
  // The observers, fed by hand-made states.
  HostState s;
  s.powder_position = {-9e-3, 0, -5e-3, 0.5e-3, 0, -5e-3, 8e-3, 0, -5e-3};
  s.powder_radius = {0.3e-3, 0.3e-3, 0.3e-3};
  s.temperature = {1500, 298, 298};
  PhaseHistogramParams hp;
  hp.start_time = 0;
  PhaseHistograms histograms(hp, config.vial.length, T, stroke_axis(*motion));
  SteadyFlow flow(SteadyFlowParams{}, config.vial.length, T);
  PyrometerParams pp;
  Pyrometers pyrometers(pp, stroke_axis(*motion));
  for (RunObserver* o : std::initializer_list<RunObserver*>{&histograms, &flow, &pyrometers}) {
    while (o->next_time() < (o == &flow ? 20 : 3) * T) {
      s.time = o->next_time();
      s.powder_position[0] = -9e-3 + 2e-3 * std::sin(2 * M_PI * s.time / T);
      o->observe(s, motion->at(s.time));
    }
    o->finish(dir);
  }
  write(dir / "frames/top/times.csv", "frame,time_s\n0,0.0\n1,0.1\n2,0.2\n");
  for (int k = 0; k < 3; ++k)
    write(dir / ("frames/top/frame_00000" + std::to_string(k) + ".png"), std::string(tiny_png, sizeof tiny_png - 1));
  write(dir / "report_notes.txt", "# what was tried\nimpact_speed: stroke amplitude 20-30 mm tried; see sweep.\n");
}

// The quoted or bracketed texts that follow `open` up to `close` (no std::regex: libstdc++'s
// recursion overflows the stack on a base64 image).
std::vector<std::string> between(const std::string& text, const std::string& open, char close) {
  std::vector<std::string> out;
  for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const size_t begin = at + open.size(), end = text.find(close, begin);
    if (end != std::string::npos) out.push_back(text.substr(begin, end - begin));
  }
  return out;
}

// Every ![..](path) of report.md exists; every <img src> of report.html is embedded.
void expect_page_references_exist(const fs::path& dir) {
  const std::string md = read_text(dir / "report.md"), html = read_text(dir / "report.html");
  ASSERT_FALSE(md.empty());
  ASSERT_FALSE(html.empty());
  std::vector<std::string> links;
  for (const auto& alt_and_rest : between(md, "![", '\n')) {  // ![alt](path) ...
    const size_t open = alt_and_rest.find("](");
    ASSERT_NE(open, std::string::npos) << alt_and_rest;
    links.push_back(alt_and_rest.substr(open + 2, alt_and_rest.find(')', open) - open - 2));
  }
  for (const auto& l : links) EXPECT_TRUE(fs::exists(dir / l)) << l;
  const auto sources = between(html, "src=\"", '"');
  for (const auto& s : sources) EXPECT_EQ(s.rfind("data:image/png;base64,", 0), 0u) << s.substr(0, 80);
  EXPECT_EQ(links.size(), sources.size());  // the twins show the same pictures
  EXPECT_EQ(html.find("src=\"report/"), std::string::npos);
}

bool have_gnuplot() { return !find_program("gnuplot").empty(); }

ReportOptions quiet() {
  ReportOptions o;
  o.print_table = false;
  return o;
}

TEST(Report, HandMadeRunGivesEveryFigureAndThePage) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on the PATH";
  Scratch scratch;
  const fs::path dir = scratch.path() / "run";
  prepare_run(dir);
  ASSERT_EQ(run_report(dir, quiet()), 0) << read_text(dir / "report/figures.log");
  for (const char* id : {"fig1_pyrometers", "fig3_axial_histograms", "fig4_reaction", "impact_speeds", "restitution",
                         "steady_flow", "dissipated_power", "impact_spectrum", "stress_spectrum"}) {
    const fs::path png = dir / "report" / (std::string(id) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_EQ(read_text(png).substr(1, 3), "PNG");
  }
  expect_page_references_exist(dir);
  const std::string md = read_text(dir / "report.md"), html = read_text(dir / "report.html");
  EXPECT_NE(md.find("frames/top/frame_000000.png"), std::string::npos);      // the frame at ignition
  EXPECT_NE(md.find("stroke amplitude 20-30 mm tried"), std::string::npos);  // the notes file, for the miss
  EXPECT_NE(html.find("class=\"miss\""), std::string::npos);                 // 2.1 m/s is outside 4.2-5.6
  EXPECT_NE(md.find("| mean ball restitution at the vial | about 0.5 | 0.45-0.55 | 0.52 (1 of 1 seeds) | pass |"),
            std::string::npos);
  EXPECT_NE(md.find("| ignition peaks after vial reversals"), std::string::npos);
  // The impacts by class: the two counted ones cross the vial; the slow side contact is not counted.
  EXPECT_NE(md.find("| crossing | 2 | 2.100 | 0.100 | 0.523 | 0.013 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| side | 0 | - |"), std::string::npos);
  // The power figure's data: 3 W in all, 2 W of it ball-vial.
  EXPECT_NE(read_text(dir / "report/figures.gp").find(" 3 2 1 0 0"), std::string::npos);
}

TEST(Report, IgnitionPeaksOfThePreparedRunFollowTheReversals) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on the PATH";
  Scratch scratch;
  prepare_run(scratch.path());
  ASSERT_EQ(run_report(scratch.path(), quiet()), 0);
  EXPECT_NE(read_text(scratch.path() / "report.md").find("| >= 0.75 of peaks | 1 (1 of 1 seeds) | pass |"),
            std::string::npos)
      << read_text(scratch.path() / "report.md");
}

TEST(Report, SweepSeedsGiveMeanAndRange) {
  Scratch scratch;
  prepare_run(scratch.path());
  write(scratch.path() / "sweep/sweep_runs.csv",
        "parameter,value,seed,ignited,particles,first_ignition_s,time_to_50_s,time_to_95_s,cycles_to_95,"
        "mean_impact_speed_m_per_s,mean_restitution,wall_seconds\n"
        ",,7,300,300,0.01,0.05,0.2,2.0,4.0,0.5,1\n"  // seed 7 is the run's own: not counted twice
        ",,8,300,300,0.01,0.05,0.16,1.6,5.0,0.46,1\n"
        ",,9,300,300,0.01,0.05,-1,-1,4.4,0.49,1\n");
  ReportOptions o = quiet();
  o.seeds_dir = scratch.path() / "sweep";
  o.gnuplot = "/nonexistent/gnuplot";
  EXPECT_EQ(run_report(scratch.path(), o), 1);  // no gnuplot: page without figures
  const std::string md = read_text(scratch.path() / "report.md");
  EXPECT_NE(md.find("| mean ball impact speed | about 4.9 m/s | 4.2-5.6 m/s | 3.83 m/s ± 1.5 [2.1, 5] (3 of 3 seeds) | "
                    "**miss** |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("0.13 s ± 0.042 [0.1, 0.16] (2 of 3 seeds) | pass |"), std::string::npos) << md;
  EXPECT_NE(md.find("Not drawn: gnuplot not found"), std::string::npos);
  expect_page_references_exist(scratch.path());
}

TEST(Report, NotARunDirectory) {
  Scratch scratch;
  EXPECT_EQ(run_report(scratch.path(), quiet()), 2);
  EXPECT_FALSE(fs::exists(scratch.path() / "report.html"));
}

// The observers' files of a real run of the small case (harmonic stroke A sin(w t); 0.16 s,
// 2.3 cycles), with the rows, columns and values its config implies, then the report on it.
// With the heat the page compares the brightness's peak (the mean temperature's), the
// hotter pyrometer's peak and last reading, and the grains glowing before ignition.
TEST(Report, WithTheHeatThePageComparesThePeakAndTheGlowBeforeIgnition) {
  Scratch scratch;
  const fs::path dir = scratch.path() / "run";
  const std::string command = "'" + test::cli_binary() + "' run '" + test::source_file("configs/small_test.toml") +
                              "' --threads 1 --quiet --set thermal.enabled=true --set run.end_time_s=0.03 --out '" +
                              dir.string() + "' > '" + (scratch.path() / "cli.log").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(scratch.path() / "cli.log");
  ASSERT_EQ(run_report(dir, quiet()), 0);
  const std::string md = read_text(dir / "report.md");
  EXPECT_NE(md.find("| brightness peak after ignition (experiment: maximum brightness about 355 ms after ignition) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| the hotter pyrometer's peak and its last reading (with the heat) | "), std::string::npos);
  EXPECT_NE(md.find("| grains at or above 873 K before the first ignition (experiment: small, isolated light spots) "
                    "| 0 at most (thermal.csv, every 1 ms) |"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("thermal.csv is missing"), std::string::npos);
}

TEST(Report, OnARealSmallRun) {
  Scratch scratch;
  const fs::path dir = scratch.path() / "run";
  const double end = 0.16;
  const std::string command = "'" + test::cli_binary() + "' run '" + test::source_file("configs/small_test.toml") +
                              "' --threads 1 --quiet --set run.end_time_s=" + std::to_string(end) + " --out '" +
                              dir.string() + "' > '" + (scratch.path() / "cli.log").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(scratch.path() / "cli.log");
  const RunConfig config = load_config_file((dir / "config.resolved.toml").string());
  ASSERT_EQ(config.motion.model, "harmonic");
  const double T = 1 / config.motion.frequency, w = 2 * M_PI / T, A = config.motion.stroke_amplitude;
  const double dt = config.run.time_step, L = config.vial.length;
  // Samples at phase p of each cycle from output.steady_state_start_s to the end.
  auto cycles_at = [&](double phase) {
    int n = 0;
    for (int k = 0; (k + phase) * T <= end; ++k) n += (k + phase) * T >= config.output.steady_state_start;
    return n;
  };

  // axial_histograms.csv: four phases, 1 mm bins over the vial, fractions summing to 1 per
  // phase, the vial at A sin(2 pi phase) (the run lands at most one step late).
  const CsvTable h = read_csv(dir / "axial_histograms.csv");
  const int bins = static_cast<int>(std::lround(L / 1e-3));
  ASSERT_EQ(h.rows.size(), 4u * bins);
  const auto phase = h.numbers("phase"), cycles = h.numbers("cycles"), stroke = h.numbers("vial_stroke_position_m"),
             low = h.numbers("bin_low_m"), fraction = h.numbers("fraction");
  for (int j = 0; j < 4; ++j) {
    double sum = 0;
    for (int b = 0; b < bins; ++b) {
      const size_t i = j * bins + b;
      EXPECT_EQ(phase[i], 0.25 * j);
      EXPECT_EQ(cycles[i], cycles_at(0.25 * j)) << "phase " << phase[i];
      EXPECT_NEAR(stroke[i], A * std::sin(2 * M_PI * 0.25 * j), A * w * dt) << "phase " << phase[i];
      EXPECT_NEAR(low[i], -0.5 * L + b * 1e-3, 1e-9);
      sum += fraction[i];
    }
    EXPECT_NEAR(sum, 1, 1e-6) << "phase " << 0.25 * j;
  }

  // steady_flow.csv: one row a cycle at phase 1/4, twelve bins summing to 1; too few
  // cycles for a verdict, which steady_flow.json says.
  const CsvTable flow = read_csv(dir / "steady_flow.csv");
  ASSERT_EQ(flow.header.size(), 7u + 12u);
  ASSERT_EQ(static_cast<int>(flow.rows.size()), cycles_at(0.25));
  const auto flow_time = flow.numbers("time_s");
  for (size_t k = 0; k < flow.rows.size(); ++k) {
    EXPECT_NEAR(flow_time[k], (k + 0.25) * T, dt) << k;
    double sum = 0;
    for (int b = 0; b < 12; ++b) sum += flow.numbers("bin" + std::to_string(b))[k];
    EXPECT_NEAR(sum, 1, 1e-4) << k;  // 5 digits a bin
    EXPECT_EQ(flow.numbers("steady")[k], 0) << k;
  }
  const std::string steady = read_text(dir / "steady_flow.json");
  EXPECT_NE(steady.find("\"determined\": false"), std::string::npos) << steady;
  EXPECT_EQ(json_number(steady, "time_to_steady_flow_s"), -1);
  EXPECT_EQ(json_number(steady, "cycles_sampled"), static_cast<double>(flow.rows.size()));

  // pyrometers.csv: a row every 0.1 ms from the ignition start, three columns per
  // instrument; a reading lies within its instrument's range and at most T_max (it lies
  // between the coldest and the hottest grain it sees).
  const CsvTable pyro = read_csv(dir / "pyrometers.csv");
  ASSERT_EQ(pyro.header.size(), 2u + 3u * 2u);
  const double t0 = config.reaction.ignition_start_time;
  ASSERT_EQ(static_cast<long>(pyro.rows.size()), std::lround((end - t0) / 1e-4) + 1);
  const auto pyro_time = pyro.numbers("time_s"), pyro_stroke = pyro.numbers("vial_stroke_position_m");
  for (size_t i = 0; i < pyro_time.size(); ++i) {
    EXPECT_NEAR(pyro_time[i], t0 + i * 1e-4, 1e-9) << i;
    EXPECT_NEAR(pyro_stroke[i], A * std::sin(w * pyro_time[i]), 1e-9) << i;
  }
  int readings = 0;
  for (const auto& [name, range_low, range_high] :
       {std::make_tuple("pyrometer_873_1873", 873.0, 1873.0), std::make_tuple("pyrometer_1273_2873", 1273.0, 2873.0)})
    for (double reading : pyro.numbers(std::string(name) + "_temperature_K")) {
      if (!std::isfinite(reading)) continue;
      ++readings;
      EXPECT_GE(reading, range_low) << name;
      EXPECT_LE(reading, std::min(range_high, config.reaction.maximum_temperature * (1 + 1e-6))) << name;
    }
  EXPECT_GT(readings, 0) << "no reading: the bounds above checked nothing";

  // reversals.csv: the harmonic vial's T/4 + k T/2 from the first ignition to the end.
  const auto reversals = read_csv(dir / "reversals.csv").numbers("reversal_time_s");
  const std::string summary = read_text(dir / "summary.json");
  const double first = json_number(summary, "first_ignition_s");
  std::vector<double> want;
  for (int k = 0; T / 4 + k * T / 2 <= end; ++k)
    if (T / 4 + k * T / 2 >= first) want.push_back(T / 4 + k * T / 2);
  ASSERT_EQ(reversals.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) EXPECT_NEAR(reversals[k], want[k], 1e-7) << k;

  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on the PATH";
  ASSERT_EQ(run_report(dir, quiet()), 0) << read_text(dir / "report/figures.log");
  for (const char* id : {"fig1_pyrometers", "fig3_axial_histograms", "fig4_reaction", "steady_flow"})
    EXPECT_TRUE(fs::exists(dir / "report" / (std::string(id) + ".png"))) << id;
  expect_page_references_exist(dir);
  const std::string md = read_text(dir / "report.md");
  EXPECT_NE(md.find("No frames"), std::string::npos);  // render off in small_test
  // The table shows the summary's figures: no steady flow in 2.3 cycles, the time to 95 %
  // as summary.json has it.
  EXPECT_NE(md.find("| time to steady periodic flow | about 1 s | 0.5-1.5 s | not reached (0 of 1 seeds) | **miss** |"),
            std::string::npos)
      << md;
  const double t95 = json_number(summary, "time_to_95_s");
  ASSERT_GT(t95, 0) << "the small case burns out within 0.16 s";
  EXPECT_NE(md.find(fmt::format("| 0.04-0.17 s | {:.3g} s (1 of 1 seeds) |", t95)), std::string::npos) << md;
}

}  // namespace
}  // namespace millfire
