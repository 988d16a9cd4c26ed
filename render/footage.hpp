// High-speed camera footage of the vial (docs/model.md section 11): cameras from
// TOML, a recorder that renders snapshots off-screen (OSMesa or EGL) into numbered
// PNG frames and, where ffmpeg is on the PATH, one MP4 per camera.
#pragma once

#include <toml++/toml.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "gl_context.hpp"

namespace millfire::render {

// One instant of the simulation, copied to host memory, SI units.
struct SceneSnapshot {
  double time_s = 0;                                            // simulated time (shown in the time stamp)
  Eigen::Isometry3d vial_pose = Eigen::Isometry3d::Identity();  // vial frame -> lab frame (lab: z up)
  double vial_radius_m = 0, vial_half_length_m = 0;             // inner cylinder, axis = vial-frame x
  std::vector<Eigen::Vector3f> powder_position;                 // vial frame, metres
  std::vector<float> powder_radius;                             // metres
  std::vector<float> powder_temperature;                        // kelvin (298 = cold/unreacted)
  std::vector<Eigen::Vector3f> ball_position;                   // vial frame, metres
  std::vector<float> ball_radius;                               // metres
};

// The frame a camera's position, target and up are given in.
enum class CameraFrame {
  lab,   // fixed in the lab, sees the vial move
  vial,  // riding with the vial (fixed to the vial frame)
};

// Framing computed from the vial's pose on the first snapshot.
enum class CameraPreset {
  none,     // position_m / target_m given explicitly
  top,      // looks down lab -z at the vial centre, vial axis horizontal in the image
  lateral,  // looks horizontally, perpendicular to the vial axis, lab z up in the image
};

struct CameraSpec {
  std::string name;  // also the folder frames/<name>/ and the movie <name>.mp4
  CameraPreset preset = CameraPreset::none;
  CameraFrame frame = CameraFrame::lab;
  Eigen::Vector3d position_m = Eigen::Vector3d(0, 0, 0.3);
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitY();  // image up, need not be orthogonal to the view
  double fov_deg = 35;                            // vertical field of view
  int width_px = 1024, height_px = 512;
  double fps = 1000;
  double exposure_s = 1e-3;       // <= 1/fps; parse_cameras sets 1/fps unless given
  double gain = 1;                // 1: a particle at 2183 K gives exactly full scale
  double ambient = 0.12;          // fraction of full scale lighting a face-on surface from the camera
  double diffuse = 0.30;          // a key light from the image's upper left: what shows the cold powder
  bool colour = false;            // false: monochrome 8-bit; true: RGB 8-bit per channel
  int motion_blur_subframes = 1;  // sub-frames averaged over the exposure; 1 = off
  // What presets need to frame the vial over its whole stroke.
  double vial_radius_m = 0, vial_half_length_m = 0, stroke_amplitude_m = 0;
};

// cameras_or_null: the TOML array [[camera]] (tables), or null for the two
// defaults "top" and "lateral". Throws std::invalid_argument with one line
// naming camera[i].key and what is allowed.
std::vector<CameraSpec> parse_cameras(const toml::array* cameras_or_null, double vial_radius_m,
                                      double vial_half_length_m, double stroke_amplitude_m);

// The brightness of one frame as the camera saw it (before the time stamp is burnt in),
// in fractions of full scale: the mean over the pixels, and the 99th percentile.
struct FrameBrightness {
  double mean = 0, p99 = 0;
};

// Where a recorder's cameras stand, for a run's checkpoint: taken between frames, so no
// exposure is half done, and the frames written so far are on disk.
struct CameraProgress {
  double clock_origin_s = 0, frame_time_s = 0;
  long frame = 0, frames_written = 0, slots_skipped = 0;
  std::vector<double> brightness_mean, brightness_p99;  // per frame written
};
struct FootageProgress {
  bool started = false;
  std::vector<double> first_vial_pose;  // the first snapshot's 4x4 pose, column-major (the presets' framing)
  std::vector<CameraProgress> cameras;
};

class FootageRecorder {
 public:
  // Creates the GL context through backend (throws std::runtime_error when
  // it cannot) and out_dir/frames/<camera>/. make_movies: also pipe frames
  // to ffmpeg.
  FootageRecorder(std::vector<CameraSpec> cameras, std::filesystem::path out_dir, bool make_movies,
                  GlBackend backend = GlBackend::osmesa);
  ~FootageRecorder();
  FootageRecorder(const FootageRecorder&) = delete;
  FootageRecorder& operator=(const FootageRecorder&) = delete;

  // Earliest simulated time at which any camera needs a frame or motion-blur
  // sub-frame; -infinity before the first record() (the first snapshot
  // starts every camera's clock).
  double next_frame_time() const;
  // Renders every camera whose frame (or sub-frame) is due at s.time_s. Slots
  // that fell due between two calls are not filled with repeated images: they
  // are skipped and counted (finish() reports them).
  void record(const SceneSnapshot& s);
  // Waits for pending PNGs, closes the movies (renaming *.partial.mp4 to
  // *.mp4). Without ffmpeg on the PATH prints one note line. Idempotent; the
  // destructor calls it.
  void finish();

  // Frames written so far for camera i (in the order given).
  long frames_written(std::size_t camera_index) const;
  // The brightness of each frame written so far for camera i, in order.
  const std::vector<FrameBrightness>& frame_brightness(std::size_t camera_index) const;

  // Checkpoints: whether every camera is between two frames (no exposure begun), where
  // they stand (the frames queued are written first), and a recorder made with the same
  // cameras and folder set to stand there again; its movies start again from the frames
  // on disk, so they hold every frame.
  bool between_frames() const;
  FootageProgress progress();
  void resume(const FootageProgress& progress);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace millfire::render
