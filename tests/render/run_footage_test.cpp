// Footage from a real run: `millfire run` with one small camera on configs/small_test.toml
// (300 grains), the reaction started inside the rendered window. The frames follow the
// camera's clock over the window, brighten when the grains burn, and `millfire render` of
// the run directory repeats them bit for bit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "render/bitmap_font.hpp"
#include "render/png_test_support.hpp"
#include "test_paths.hpp"

namespace millfire::render::testing {
namespace {

namespace fs = std::filesystem;
using millfire::test::CommandResult;
using millfire::test::quoted;
using millfire::test::read_text;

// The run: small_test.toml's 20 ms with dt = 5 us and one snapshot a millisecond. The
// window's ends and the camera's frame period (1 ms) fall on the time step, so every frame
// slot is a step and a snapshot: the re-render sees the states the run's camera saw.
constexpr double kUntil = 0.02;
constexpr double kSnapshotIntervalS = 1e-3;
constexpr double kFps = 1000;
constexpr double kWindowStart = 0.004, kWindowEnd = 0.0195;  // the end between two slots
constexpr int kWidth = 128, kHeight = 64;
// The reaction starts at 8 ms. With time_unit_s = 1e-4 (a tenth of the paper's), Eq. (2)
// takes a grain from 298 K to visible emission (~1230 K at gain 1) in 0.4 ms and to the
// ignition temperature in 0.84 ms, so the burn spreads through much of the bed within the
// 20 ms run.
constexpr double kIgnitionS = 0.008;
constexpr double kTimeUnitS = 1e-4;
// Default lighting of a cold grain: nothing unreacted can be brighter than this.
constexpr double kAmbient = 0.12, kDiffuse = 0.30;

struct FrameRow {
  long frame = 0;
  std::string time;  // as written, 7 decimals
  double time_s = 0, mean = 0, p99 = 0;
  long glowing = 0;  // grains at or above 873 K
};

std::vector<FrameRow> read_times_csv(const fs::path& path, std::string& header) {
  std::ifstream in(path);
  std::vector<FrameRow> rows;
  if (!std::getline(in, header)) return rows;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    FrameRow row;
    std::string frame, mean, p99, glowing;
    std::getline(fields, frame, ',');
    std::getline(fields, row.time, ',');
    std::getline(fields, mean, ',');
    std::getline(fields, p99, ',');
    std::getline(fields, glowing, ',');
    row.frame = std::stol(frame);
    row.time_s = std::stod(row.time);
    row.mean = std::stod(mean);
    row.p99 = std::stod(p99);
    row.glowing = std::stol(glowing);
    rows.push_back(row);
  }
  return rows;
}

std::string frame_name(long number) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06ld.png", number);
  return name;
}

std::string seven_decimals(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.7f", t);
  return text;
}

std::vector<unsigned char> file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One run and one re-render for every test of the suite.
class RunFootage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("millfire_render_run_footage_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    std::ostringstream camera;
    camera << "render.camera=[{name = \"top\", preset = \"top\", fps = " << kFps << ", width_px = " << kWidth
           << ", height_px = " << kHeight << "}]";
    std::ostringstream arguments;
    arguments << "run " << quoted(millfire::test::source_file("configs/small_test.toml")) << " --out "
              << quoted(run_dir().string()) << " --until " << kUntil << " --threads 2 --quiet"
              << " --set render.enabled=true --set render.movies=false"
              << " --set render.start_time_s=" << kWindowStart << " --set render.end_time_s=" << kWindowEnd
              << " --set output.snapshot_interval_ms=" << kSnapshotIntervalS * 1e3
              << " --set reaction.ignition_start_time_s=" << kIgnitionS << " --set reaction.time_unit_s=" << kTimeUnitS
              << " --set " << quoted(camera.str());
    run_ = new CommandResult(millfire::test::run_cli(arguments.str(), *dir_));
    if (run_->exit_code == 0)
      rerender_ =
          new CommandResult(millfire::test::run_cli("render " + quoted(run_dir().string()) + " --no-movies", *dir_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete run_;
    delete rerender_;
    delete dir_;
    run_ = rerender_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override {
    ASSERT_EQ(run_->exit_code, 0) << run_->err << run_->out;
    ASSERT_NE(rerender_, nullptr);
    ASSERT_EQ(rerender_->exit_code, 0) << rerender_->err << rerender_->out;
  }

  static fs::path run_dir() { return *dir_ / "run"; }
  static fs::path frames() { return run_dir() / "frames" / "top"; }
  static fs::path rerendered_frames() { return run_dir() / "rerender" / "frames" / "top"; }

  static inline fs::path* dir_ = nullptr;
  static inline CommandResult* run_ = nullptr;
  static inline CommandResult* rerender_ = nullptr;
};

// Frames at start, start + 1/fps, ... up to the window's end: their number, names, sizes,
// times.csv rows, and the time stamp burnt into each.
TEST_F(RunFootage, FramesFollowTheCameraClockOverTheWindow) {
  const long expected_frames = static_cast<long>(std::floor((kWindowEnd - kWindowStart) * kFps + 1e-9)) + 1;
  ASSERT_EQ(expected_frames, 16);  // 4, 5, ... 19 ms

  long pngs = 0;
  for (const auto& entry : fs::directory_iterator(frames())) {
    const std::string name = entry.path().filename().string();
    if (name == "times.csv") continue;
    EXPECT_EQ(entry.path().extension(), ".png") << name;
    ++pngs;
  }
  EXPECT_EQ(pngs, expected_frames);

  std::string header;
  const std::vector<FrameRow> rows = read_times_csv(frames() / "times.csv", header);
  EXPECT_EQ(header, "frame,time_s,mean_brightness,p99_brightness,grains_above_873K");
  ASSERT_EQ(static_cast<long>(rows.size()), expected_frames);
  for (long k = 0; k < expected_frames; ++k) {
    const FrameRow& row = rows[static_cast<size_t>(k)];
    const double t = kWindowStart + static_cast<double>(k) / kFps;
    SCOPED_TRACE("frame " + std::to_string(k + 1));
    EXPECT_EQ(row.frame, k + 1);
    EXPECT_EQ(row.time, seven_decimals(t));
    ASSERT_TRUE(fs::is_regular_file(frames() / frame_name(k + 1)));
    const DecodedPng png = read_png(frames() / frame_name(k + 1));
    EXPECT_EQ(png.width, kWidth);
    EXPECT_EQ(png.height, kHeight);
    EXPECT_EQ(png.channels, 1);
    EXPECT_EQ(png.bit_depth, 8);
    // The stamp of t: a grey canvas stamped with t differs from grey exactly where the
    // stamp is; the frame has those pixels.
    Image stamp;
    stamp.resize(kWidth, kHeight, 1);
    std::fill(stamp.pixels.begin(), stamp.pixels.end(), 77);
    burn_time_stamp(stamp, t, kFps);
    long stamp_pixels = 0, mismatched = 0;
    for (size_t i = 0; i < stamp.pixels.size(); ++i)
      if (stamp.pixels[i] != 77) {
        ++stamp_pixels;
        mismatched += png.image.pixels[i] != stamp.pixels[i];
      }
    EXPECT_GT(stamp_pixels, 300);
    EXPECT_EQ(mismatched, 0) << "the stamp of " << format_time_stamp(t, kFps);
    // Below the stamp the camera sees the lit powder, not a blank frame.
    EXPECT_GT(row.mean, 0.005);
  }
  EXPECT_FALSE(fs::exists(frames() / frame_name(expected_frames + 1)));
  EXPECT_FALSE(fs::exists(frames() / frame_name(0)));
}

// Before the first ignition a frame is the cold powder under the default lights: no pixel
// can exceed ambient + diffuse = 0.42 of full scale, and the frames' means differ only by
// the powder's motion (0.0003 in this run). Burning grains emit: a grain at 2183 K
// saturates. From 5 ms after ignition on, every frame is brighter on average than the
// brightest cold frame by at least 0.002 (this run: 0.0045 at 5 ms, 0.013 at 11 ms), and
// from 7 ms on at least 1 % of the pixels are brighter than any cold pixel could be (p99
// 1.0 in this run, against 0.33 before).
TEST_F(RunFootage, FramesBrightenWhenGrainsBurn) {
  std::string header;
  const std::vector<FrameRow> rows = read_times_csv(frames() / "times.csv", header);
  ASSERT_FALSE(rows.empty());
  const double lighting_ceiling = kAmbient + kDiffuse + 0.5 / 255;
  double cold_mean_max = 0, cold_mean_min = 1, hot_mean_min = 1;
  int cold = 0, hot = 0, burning = 0;
  for (const FrameRow& row : rows) {
    SCOPED_TRACE("t = " + row.time);
    EXPECT_GE(row.p99, row.mean);
    if (row.time_s < kIgnitionS) {
      ++cold;
      cold_mean_max = std::max(cold_mean_max, row.mean);
      cold_mean_min = std::min(cold_mean_min, row.mean);
      EXPECT_LE(row.p99, lighting_ceiling) << "no emission before ignition";
      EXPECT_EQ(row.glowing, 0);
    }
    if (row.time_s >= kIgnitionS + 5e-3 - 1e-9) {
      ++hot;
      hot_mean_min = std::min(hot_mean_min, row.mean);
    }
    if (row.time_s >= kIgnitionS + 7e-3 - 1e-9) {
      ++burning;
      EXPECT_GT(row.p99, lighting_ceiling) << "burning grains outshine the lit cold powder";
      EXPECT_GT(row.glowing, 0);
    }
  }
  EXPECT_EQ(cold, 4);     // 4-7 ms
  EXPECT_EQ(hot, 7);      // 13-19 ms
  EXPECT_EQ(burning, 5);  // 15-19 ms
  EXPECT_LT(cold_mean_max - cold_mean_min, 0.001) << "cold frames differ only by the powder's motion";
  EXPECT_GT(hot_mean_min, cold_mean_max + 0.002)
      << "cold frames' mean brightness " << cold_mean_min << "-" << cold_mean_max;
}

// `millfire render RUN_DIR` renders every saved snapshot (0, 1, ... 20 ms) with the run's
// cameras; where a snapshot is a frame of the run, the PNG is the same file byte for byte,
// and times.csv gives the same row.
TEST_F(RunFootage, RerenderRepeatsTheRunsFramesBitForBit) {
  std::string header, rerender_header;
  const std::vector<FrameRow> rows = read_times_csv(frames() / "times.csv", header);
  const std::vector<FrameRow> again = read_times_csv(rerendered_frames() / "times.csv", rerender_header);
  EXPECT_EQ(rerender_header, header);
  const long snapshots = std::lround(kUntil / kSnapshotIntervalS) + 1;
  ASSERT_EQ(static_cast<long>(again.size()), snapshots);
  std::map<std::string, FrameRow> by_time;
  for (size_t j = 0; j < again.size(); ++j) {
    EXPECT_EQ(again[j].frame, static_cast<long>(j) + 1);
    EXPECT_EQ(again[j].time, seven_decimals(static_cast<double>(j) * kSnapshotIntervalS));
    by_time[again[j].time] = again[j];
  }
  ASSERT_EQ(rows.size(), 16u);
  for (const FrameRow& row : rows) {
    SCOPED_TRACE("t = " + row.time);
    const auto match = by_time.find(row.time);
    ASSERT_NE(match, by_time.end());
    const FrameRow& other = match->second;
    EXPECT_EQ(other.mean, row.mean);
    EXPECT_EQ(other.p99, row.p99);
    const fs::path original = frames() / frame_name(row.frame);
    const fs::path rerendered = rerendered_frames() / frame_name(other.frame);
    const auto a = file_bytes(original), b = file_bytes(rerendered);
    ASSERT_GT(a.size(), 100u);
    if (a == b) continue;
    const Image x = read_png(original).image, y = read_png(rerendered).image;
    long differing = 0;
    for (size_t i = 0; i < std::min(x.pixels.size(), y.pixels.size()); ++i) differing += x.pixels[i] != y.pixels[i];
    ADD_FAILURE() << rerendered << " differs from " << original << ": " << differing << " pixels, sizes " << x.width
                  << "x" << x.height << " and " << y.width << "x" << y.height;
  }
}

}  // namespace
}  // namespace millfire::render::testing
