// The recorder end to end: frame clock, files on disk, time stamps, motion
// blur and the movie.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "png_test_support.hpp"
#include "render/footage.hpp"
#include "render/movie_writer.hpp"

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

// Pixels at least threshold below the time stamp's rows.
long count_at_least(const Image& image, int threshold) {
  constexpr int kBelowStamp = 16;
  long count = 0;
  for (int y = kBelowStamp; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) count += image.at(x, y) >= threshold;
  return count;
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

TEST(FootageRecorder, MakesAnMp4WhenFfmpegIsOnThePath) {
  if (!ffmpeg_on_path()) GTEST_SKIP() << "ffmpeg not on PATH";
  const auto out = fresh_folder("recorder_movie");
  CameraSpec odd = small_camera("odd_size");
  odd.width_px = 161;  // yuv420p needs even sizes: the writer pads
  odd.colour = true;
  {
    FootageRecorder recorder({small_camera("grey"), odd}, out, true);
    for (int step = 0; step < 10; ++step) recorder.record(moving_grain_scene(step * 1e-3));
    recorder.finish();
  }
  for (const char* name : {"grey", "odd_size"}) {
    const auto movie = out / (std::string(name) + ".mp4");
    ASSERT_TRUE(std::filesystem::exists(movie)) << movie;
    EXPECT_GT(std::filesystem::file_size(movie), 1000u);
    EXPECT_FALSE(std::filesystem::exists(out / (std::string(name) + ".partial.mp4")));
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
