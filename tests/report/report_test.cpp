// `millfire report` on prepared run directories: every figure and the page are written,
// and the page shows only files that exist.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "config.hpp"
#include "measure/phase_histograms.hpp"
#include "measure/pyrometers.hpp"
#include "measure/steady_flow.hpp"
#include "report/calibration.hpp"
#include "report/csv_table.hpp"
#include "report/figures.hpp"
#include "report/report.hpp"
#include "../test_paths.hpp"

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

const char tiny_png[] = "\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x01\0\0\0\x01\x08\0\0\0\0\x3a\x7e\x9b\x55\0\0\0\nIDATx\x9c"
                        "c`\0\0\0\x02\0\x01\xe2\x21\xbc\x33\0\0\0\0IEND\xae\x42\x60\x82";

// A complete run directory of the small test case, written by hand and by the observers
// themselves, with ignition bursts just after the vial reversals.
void prepare_run(const fs::path& dir) {
  const RunConfig config = load_config_file(test::source_file("configs/small_test.toml"));
  write(dir / "config.resolved.toml", resolved_config_toml(config));
  const auto motion = make_vial_motion(config.motion);
  const double T = motion->period();
  std::string reaction = "time_s,reacting,new_ignitions,mean_temperature_K,vial_stroke_position_m,"
                         "vial_axial_velocity_m_per_s\n";
  std::string reversals = "reversal_time_s\n";
  for (int k = 0; k < 6; ++k) reversals += std::to_string((k / 2 + (k % 2 ? 0.75 : 0.25)) * T) + "\n";
  int reacting = 0;
  for (int i = 0; i * 5e-5 < 3 * T; ++i) {
    const double t = i * 5e-5, phase = std::fmod(t / T, 0.5);  // reversals at phases 1/4 and 3/4
    const int fresh = std::abs(phase - (0.25 + 0.1)) < 0.02 ? 2 : 0;  // bursts 0.1 T after each reversal
    reacting = std::min(300, reacting + fresh);
    reaction += std::to_string(t) + "," + std::to_string(reacting) + "," + std::to_string(fresh) + "," +
                std::to_string(298 + 1885.0 * reacting / 300) + ",0,0\n";
  }
  write(dir / "reaction.csv", reaction);
  write(dir / "reversals.csv", reversals);
  write(dir / "impacts.csv", "time_in_s,time_out_s,ball,wall,normal_speed_in_m_per_s,normal_speed_out_m_per_s,"
                             "restitution\n0.01,0.0101,0,base_plus_x,2.0,1.0,0.5\n0.05,0.0501,0,base_minus_x,2.2,1.2,"
                             "0.545\n0.09,0.0901,0,side,0.3,0.1,0.33\n");
  write(dir / "summary.json", "{\n  \"end_time_s\": 0.2,\n  \"impacts_counted\": 2,\n  \"mean_impact_speed_m_per_s\": "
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
  for (int k = 0; k < 3; ++k) write(dir / ("frames/top/frame_00000" + std::to_string(k) + ".png"),
                                    std::string(tiny_png, sizeof tiny_png - 1));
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
                         "steady_flow"}) {
    const fs::path png = dir / "report" / (std::string(id) + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_EQ(read_text(png).substr(1, 3), "PNG");
  }
  expect_page_references_exist(dir);
  const std::string md = read_text(dir / "report.md"), html = read_text(dir / "report.html");
  EXPECT_NE(md.find("frames/top/frame_000000.png"), std::string::npos);  // the frame at ignition
  EXPECT_NE(md.find("stroke amplitude 20-30 mm tried"), std::string::npos);  // the notes file, for the miss
  EXPECT_NE(html.find("class=\"miss\""), std::string::npos);                // 2.1 m/s is outside 4.2-5.6
  EXPECT_NE(md.find("| mean ball restitution at the vial | about 0.5 | 0.45-0.55 | 0.52 (1 of 1 seeds) | pass |"),
            std::string::npos);
  EXPECT_NE(md.find("| ignition peaks after vial reversals"), std::string::npos);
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
        ",,7,300,300,0.01,0.05,0.2,2.0,4.0,0.5,1\n"        // seed 7 is the run's own: not counted twice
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

TEST(Report, OnARealSmallRun) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not on the PATH";
  Scratch scratch;
  const fs::path dir = scratch.path() / "run";
  const std::string command = "'" + test::cli_binary() + "' run '" + test::source_file("configs/small_test.toml") +
                              "' --threads 1 --quiet --set run.end_time_s=0.16 --out '" +
                              dir.string() + "' > '" + (scratch.path() / "cli.log").string() + "' 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(scratch.path() / "cli.log");
  for (const char* f : {"axial_histograms.csv", "pyrometers.csv", "steady_flow.csv", "steady_flow.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  ASSERT_EQ(run_report(dir, quiet()), 0) << read_text(dir / "report/figures.log");
  for (const char* id : {"fig1_pyrometers", "fig3_axial_histograms", "fig4_reaction", "steady_flow"})
    EXPECT_TRUE(fs::exists(dir / "report" / (std::string(id) + ".png"))) << id;
  expect_page_references_exist(dir);
  EXPECT_NE(read_text(dir / "report.md").find("No frames"), std::string::npos);  // render off in small_test
}

}  // namespace
}  // namespace millfire
