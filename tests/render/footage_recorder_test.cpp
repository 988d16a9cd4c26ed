// The recorder end to end: frame clock, files on disk, time stamps, motion
// blur and the movie.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "render/bitmap_font.hpp"
#include "render/footage.hpp"
#include "render/movie_writer.hpp"
#include "render/png_test_support.hpp"

namespace millfire::render::testing {
namespace {

std::filesystem::path fresh_folder(const std::string& name) {
  const auto folder = std::filesystem::temp_directory_path() / ("millfire_render_" + name);
  std::filesystem::remove_all(folder);
  return folder;
}

CameraSpec small_camera(const std::string& name) {
  CameraSpec camera;
  camera.name = name;
  camera.position_m = {0, 0, 0.2};
  camera.target_m = {0, 0, 0};
  camera.up = {0, 1, 0};
  camera.width_px = 160;
  camera.height_px = 120;
  camera.fov_deg = 30;
  return camera;
}

// A hot grain crossing the view along vial x at 10 m/s from start_s on.
SceneSnapshot moving_grain_scene(double time_s, double start_s = 0) {
  SceneSnapshot scene;
  scene.time_s = time_s;
  scene.vial_radius_m = 0.019;
  scene.vial_half_length_m = 0.029;
  scene.powder_position.push_back({static_cast<float>(-0.02 + 10 * (time_s - start_s)), 0, 0});
  scene.powder_radius.push_back(0.002f);
  scene.powder_temperature.push_back(2183);
  scene.ball_position.push_back({0, 0.01f, -0.005f});
  scene.ball_radius.push_back(0.0062f);
  return scene;
}

// small_camera's scale at the grain's depth (0.2 m): 60 px / tan 15 deg / 0.2 m = 1119.6 px/m.
const double kPxPerM = 60 / std::tan(15.0 / 180 * 3.14159265358979323846) / 0.2;

// Pixels at least threshold below the time stamp's rows.
long count_at_least(const Image& image, int threshold) {
  constexpr int kBelowStamp = 16;
  long count = 0;
  for (int y = kBelowStamp; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) count += image.at(x, y) >= threshold;
  return count;
}

// Centroid x of the pixels at least threshold (of any channel) below the time stamp.
double bright_centroid_x(const Image& image, int threshold, long& count) {
  constexpr int kBelowStamp = 16;
  double sum = 0;
  count = 0;
  for (int y = kBelowStamp; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (image.at(x, y, 0) >= threshold) {
        ++count;
        sum += x + 0.5;
      }
  return count ? sum / count : -1;
}

TEST(FootageRecorder, WritesOneStampedFramePerSlot) {
  const auto out = fresh_folder("recorder_frames");
  {
    FootageRecorder recorder({small_camera("cam")}, out, false);
    EXPECT_EQ(recorder.next_frame_time(), -std::numeric_limits<double>::infinity());
    for (int step = 0; step <= 20; ++step) {
      const double t = 0.1 + step * 0.25e-3;  // starts late: the first snapshot starts the clock
      if (t >= recorder.next_frame_time()) recorder.record(moving_grain_scene(t, 0.1));
      if (step == 0) {
        EXPECT_NEAR(recorder.next_frame_time(), 0.101, 1e-12);
      }
    }
    recorder.finish();
    EXPECT_EQ(recorder.frames_written(0), 6);  // t = 0.100, 0.101, ... 0.105
  }
  const auto folder = out / "frames" / "cam";
  EXPECT_TRUE(std::filesystem::exists(folder / "frame_000006.png"));
  EXPECT_FALSE(std::filesystem::exists(folder / "frame_000007.png"));
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    EXPECT_EQ(entry.path().extension(), ".png") << entry.path();

  const DecodedPng first = read_png(folder / "frame_000001.png");
  const DecodedPng second = read_png(folder / "frame_000002.png");
  EXPECT_EQ(first.width, 160);
  EXPECT_EQ(first.height, 120);
  EXPECT_EQ(first.channels, 1);
  // The stamp's corner differs between frames (t = 0.1000 s vs 0.1010 s).
  bool corner_differs = false;
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 80; ++x) corner_differs |= first.image.at(x, y) != second.image.at(x, y);
  EXPECT_TRUE(corner_differs);
  EXPECT_GT(count_at_least(first.image, 250), 10) << "the hot grain";
  // Frame k is the snapshot at its slot, t = 0.100 s + (k - 1) ms: its stamp says so (the
  // pixels a stamp of t changes on a grey canvas), and the grain, at 10 m/s, is 11.2 px
  // further right each frame.
  for (int k = 1; k <= 6; ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    const DecodedPng png = read_png(folder / name);
    ASSERT_EQ(png.width, 160);
    ASSERT_EQ(png.height, 120);
    const double t = 0.1 + (k - 1) * 1e-3;
    Image stamp;
    stamp.resize(160, 120, 1);
    std::fill(stamp.pixels.begin(), stamp.pixels.end(), 77);
    burn_time_stamp(stamp, t, 1000);
    long stamp_pixels = 0, mismatched = 0;
    for (std::size_t i = 0; i < stamp.pixels.size(); ++i)
      if (stamp.pixels[i] != 77) {
        ++stamp_pixels;
        mismatched += png.image.pixels[i] != stamp.pixels[i];
      }
    EXPECT_GT(stamp_pixels, 300);
    EXPECT_EQ(mismatched, 0) << format_time_stamp(t, 1000);
    long lit = 0;
    const double x = bright_centroid_x(png.image, 200, lit);
    EXPECT_GT(lit, 5);
    EXPECT_NEAR(x, 80 + kPxPerM * (-0.02 + 10 * (t - 0.1)), 1.0);
  }
  std::filesystem::remove_all(out);
}

TEST(FootageRecorder, SkipsSlotsMissedBetweenCalls) {
  const auto out = fresh_folder("recorder_skips");
  FootageRecorder recorder({small_camera("cam")}, out, false);
  recorder.record(moving_grain_scene(0));
  recorder.record(moving_grain_scene(0.0035));  // slots 0.001, 0.002 missed; 0.003 rendered
  EXPECT_NEAR(recorder.next_frame_time(), 0.004, 1e-12);
  recorder.finish();
  EXPECT_EQ(recorder.frames_written(0), 2);
  std::filesystem::remove_all(out);
}

// Each frame's brightness is measured on what the camera saw: a frame with a grain at 2183 K
// is brighter than one with the same grain cold, the 99th percentile at least the mean.
TEST(FootageRecorder, MeasuresEachFramesBrightness) {
  const auto out = fresh_folder("recorder_brightness");
  CameraSpec camera = small_camera("cam");
  {
    FootageRecorder recorder({camera}, out, false);
    SceneSnapshot cold = moving_grain_scene(0), hot = moving_grain_scene(1e-3);
    cold.powder_temperature[0] = 298;
    recorder.record(cold);
    recorder.record(hot);
    recorder.finish();
    ASSERT_EQ(recorder.frame_brightness(0).size(), 2u);
    const FrameBrightness a = recorder.frame_brightness(0)[0], b = recorder.frame_brightness(0)[1];
    EXPECT_GT(b.mean, a.mean);
    EXPECT_GE(b.p99, b.mean);
    EXPECT_LE(b.p99, 1.0);
    EXPECT_GT(a.mean, 0.0) << "the lit cold grain and the ball";
  }
  std::filesystem::remove_all(out);
}

TEST(FootageRecorder, MotionBlurSmearsAMovingGrain) {
  const auto out = fresh_folder("recorder_blur");
  CameraSpec blurred = small_camera("blurred");
  blurred.motion_blur_subframes = 4;
  blurred.ambient = 0;
  blurred.diffuse = 0;
  CameraSpec sharp = small_camera("sharp");
  sharp.ambient = 0;
  sharp.diffuse = 0;
  {
    FootageRecorder recorder({sharp, blurred}, out, false);
    for (int step = 0; step < 8; ++step) {
      const double t = step * 0.25e-3;
      EXPECT_GE(t + 1e-12, recorder.next_frame_time()) << "sub-frames are due every 0.25 ms";
      recorder.record(moving_grain_scene(t));
    }
    recorder.finish();
    EXPECT_EQ(recorder.frames_written(1), 2);
  }
  const Image sharp_frame = read_png(out / "frames" / "sharp" / "frame_000001.png").image;
  const Image blurred_frame = read_png(out / "frames" / "blurred" / "frame_000001.png").image;
  const long sharp_lit = count_at_least(sharp_frame, 30), blurred_lit = count_at_least(blurred_frame, 30);
  EXPECT_GT(blurred_lit, 2 * sharp_lit) << "the grain moves 7.5 mm (about 2 diameters) during the exposure";
  EXPECT_LT(count_at_least(blurred_frame, 250), count_at_least(sharp_frame, 250));
  std::filesystem::remove_all(out);
}

// A movie decoded by ffmpeg: framecrc's time base, frame size and presentation times, and
// the frames' luma as 8-bit images.
struct DecodedMovie {
  std::string time_base, dimensions;
  std::vector<long> pts, duration;
  std::vector<Image> luma;
};

DecodedMovie decode_movie(const std::filesystem::path& movie) {
  DecodedMovie decoded;
  const std::string crc = movie.string() + ".framecrc", raw = movie.string() + ".gray";
  const std::string quiet = "ffmpeg -nostdin -v error -i '" + movie.string() + "' ";
  if (std::system((quiet + "-f framecrc '" + crc + "'").c_str()) != 0) return decoded;
  std::ifstream rows(crc);
  for (std::string line; std::getline(rows, line);) {
    if (line.rfind("#tb 0: ", 0) == 0) decoded.time_base = line.substr(7);
    if (line.rfind("#dimensions 0: ", 0) == 0) decoded.dimensions = line.substr(15);
    if (line.empty() || line[0] == '#') continue;
    long stream = 0, dts = 0, pts = 0, duration = 0;
    if (std::sscanf(line.c_str(), "%ld, %ld, %ld, %ld", &stream, &dts, &pts, &duration) == 4) {
      decoded.pts.push_back(pts);
      decoded.duration.push_back(duration);
    }
  }
  int width = 0, height = 0;
  if (std::sscanf(decoded.dimensions.c_str(), "%dx%d", &width, &height) != 2) return decoded;
  if (std::system((quiet + "-f rawvideo -pix_fmt gray '" + raw + "'").c_str()) != 0) return decoded;
  std::ifstream bytes(raw, std::ios::binary);
  const std::vector<char> all{std::istreambuf_iterator<char>(bytes), std::istreambuf_iterator<char>()};
  const std::size_t frame_bytes = static_cast<std::size_t>(width) * height;
  for (std::size_t at = 0; at + frame_bytes <= all.size(); at += frame_bytes) {
    Image frame;
    frame.resize(width, height, 1);
    std::copy(all.begin() + static_cast<long>(at), all.begin() + static_cast<long>(at + frame_bytes),
              frame.pixels.begin());
    decoded.luma.push_back(std::move(frame));
  }
  return decoded;
}

// Ten frames of the grain crossing the view go into each movie, 1 ms apart: the MP4 has ten
// frames, at kMoviePlaybackFps (pts 0..9 in 1/25 s), of the camera's size (an odd width padded
// by one black column), each within one level on average of its PNG (measured 0.21-0.24 at
// CRF 18), and each shows the grain where the camera put it: at
// x = width / 2 + 1119.6 px/m * (-0.02 m + 10 m/s * t) (f = 60 px / tan 15 deg at 0.2 m),
// 11.2 px further each frame (measured within 0.25 px of that, and 0.3 px of the PNG's).
TEST(FootageRecorder, MakesAnMp4WhenFfmpegIsOnThePath) {
  if (!ffmpeg_on_path()) GTEST_SKIP() << "ffmpeg not on PATH";
  const auto out = fresh_folder("recorder_movie");
  CameraSpec odd = small_camera("odd_size");
  odd.width_px = 161;  // yuv420p needs even sizes: the writer pads
  odd.colour = true;
  constexpr int kFrames = 10;
  {
    FootageRecorder recorder({small_camera("grey"), odd}, out, true);
    for (int step = 0; step < kFrames; ++step) recorder.record(moving_grain_scene(step * 1e-3));
    recorder.finish();
  }
  for (const auto& [name, width] : {std::pair{std::string("grey"), 160}, std::pair{std::string("odd_size"), 161}}) {
    SCOPED_TRACE(name);
    const auto movie = out / (name + ".mp4");
    ASSERT_TRUE(std::filesystem::exists(movie)) << movie;
    EXPECT_FALSE(std::filesystem::exists(out / (name + ".partial.mp4")));
    const DecodedMovie decoded = decode_movie(movie);
    EXPECT_EQ(decoded.time_base, "1/" + std::to_string(kMoviePlaybackFps));
    const int padded_width = width + width % 2;
    EXPECT_EQ(decoded.dimensions, std::to_string(padded_width) + "x120");
    ASSERT_EQ(decoded.pts.size(), static_cast<size_t>(kFrames));
    ASSERT_EQ(decoded.luma.size(), static_cast<size_t>(kFrames));
    for (int k = 0; k < kFrames; ++k) {
      SCOPED_TRACE("frame " + std::to_string(k + 1));
      EXPECT_EQ(decoded.pts[k], k);
      EXPECT_EQ(decoded.duration[k], 1);
      char png_name[32];
      std::snprintf(png_name, sizeof png_name, "frame_%06d.png", k + 1);
      const Image png = read_png(out / "frames" / name / png_name).image;
      const Image& frame = decoded.luma[k];
      ASSERT_EQ(frame.width, padded_width);
      // The frame as the PNG has it, to within what CRF 18 loses.
      double difference = 0;
      for (int y = 0; y < png.height; ++y)
        for (int x = 0; x < png.width; ++x) difference += std::abs(frame.at(x, y) - png.at(x, y, 0));
      EXPECT_LT(difference / (png.width * png.height), 1.0);
      if (padded_width > width) {
        int padding = 0;
        for (int y = 0; y < frame.height; ++y) padding = std::max<int>(padding, frame.at(padded_width - 1, y));
        EXPECT_LT(padding, 16) << "the padding column is black";
      }
      if (k >= 9) continue;  // the grain reaches the frame's edge
      long lit = 0, lit_png = 0;
      const double x = bright_centroid_x(frame, 200, lit), x_png = bright_centroid_x(png, 200, lit_png);
      EXPECT_GT(lit, 5) << "the hot grain (2.2 px in radius)";
      EXPECT_NEAR(x, x_png, 0.5);
      EXPECT_NEAR(x, width / 2.0 + kPxPerM * (-0.02 + 10 * k * 1e-3), 1.0);
    }
  }
  std::filesystem::remove_all(out);
}

TEST(FootageRecorder, RejectsMismatchedSnapshotArrays) {
  const auto out = fresh_folder("recorder_bad_snapshot");
  FootageRecorder recorder({small_camera("cam")}, out, false);
  SceneSnapshot scene = moving_grain_scene(0);
  scene.powder_temperature.clear();
  EXPECT_THROW(recorder.record(scene), std::invalid_argument);
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace millfire::render::testing
