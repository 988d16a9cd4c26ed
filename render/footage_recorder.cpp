// FootageRecorder: each camera's frame clock, rendering due (sub-)frames,
// stamping and handing them to the encoder thread.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "bitmap_font.hpp"
#include "camera_view.hpp"
#include "footage.hpp"
#include "frame_encoder.hpp"
#include "gl_context.hpp"
#include "movie_writer.hpp"
#include "png_writer.hpp"
#include "scene_renderer.hpp"

namespace millfire::render {

namespace {

// Frames rendered ahead of the PNG encoder: enough to overlap rendering and
// encoding, few enough to bound memory (a 1024x1024 grey frame is 1 MiB).
constexpr std::size_t kImagesInFlight = 4;

std::string frame_file_name(long number) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06ld.png", number);
  return name;
}

// Mean and 99th percentile of the pixels' values (every channel counts), 0-1.
FrameBrightness brightness_of(const Image& image) {
  long histogram[256] = {};
  for (std::uint8_t v : image.pixels) ++histogram[v];
  const long total = static_cast<long>(image.pixels.size());
  FrameBrightness b;
  if (total == 0) return b;
  double sum = 0;
  for (int v = 0; v < 256; ++v) sum += static_cast<double>(v) * histogram[v];
  b.mean = sum / total / 255.0;
  long below = 0;
  for (int v = 0; v < 256; ++v) {
    below += histogram[v];
    if (below >= 0.99 * total) {
      b.p99 = v / 255.0;
      break;
    }
  }
  return b;
}

}  // namespace

// One camera: its settings, framebuffers and frame clock. Slot (frame, sub)
// is due at clock_origin + frame / fps + sub * exposure / subframes.
struct CameraChannel {
  CameraSpec spec;
  std::unique_ptr<CameraFilm> film;
  std::filesystem::path frame_folder, movie_path;
  std::unique_ptr<MovieWriter> movie;
  double clock_origin_s = 0;
  long frame = 0;
  int subframe = 0;
  double frame_time_s = 0;  // snapshot time of the frame's first sub-frame (the stamp)
  long frames_written = 0, slots_skipped = 0;
  std::vector<FrameBrightness> brightness;  // per frame written

  double slot_time() const {
    const double exposure = spec.exposure_s > 0 ? spec.exposure_s : 1.0 / spec.fps;
    return clock_origin_s + static_cast<double>(frame) / spec.fps + subframe * exposure / spec.motion_blur_subframes;
  }
  // Slack for round-off in slot times: a millionth of the slot spacing.
  double tolerance() const { return 1e-6 / (spec.fps * spec.motion_blur_subframes); }
};

struct FootageRecorder::Impl {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<SceneRenderer> renderer;
  std::vector<CameraChannel> channels;
  std::unique_ptr<FrameEncoder> encoder;
  std::filesystem::path out_dir;
  bool make_movies = false, movies_possible = false, started = false, finished = false;
  Eigen::Matrix4d first_vial_pose = Eigen::Matrix4d::Identity();  // of the first snapshot

  void finish_frame(CameraChannel& channel);
  void advance(CameraChannel& channel);
};

FootageRecorder::FootageRecorder(std::vector<CameraSpec> cameras, std::filesystem::path out_dir, bool make_movies,
                                 GlBackend backend)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.out_dir = std::move(out_dir);
  impl.make_movies = make_movies;
  impl.movies_possible = make_movies && ffmpeg_on_path();
  impl.context = make_offscreen_gl_context(backend);
  impl.renderer = std::make_unique<SceneRenderer>();
  for (CameraSpec& camera : cameras) {
    CameraChannel channel;
    channel.spec = std::move(camera);
    channel.film = std::make_unique<CameraFilm>(channel.spec);
    channel.frame_folder = impl.out_dir / "frames" / channel.spec.name;
    channel.movie_path = impl.out_dir / (channel.spec.name + ".mp4");
    std::filesystem::create_directories(channel.frame_folder);
    impl.channels.push_back(std::move(channel));
  }
  impl.encoder = std::make_unique<FrameEncoder>(kImagesInFlight);
}

FootageRecorder::~FootageRecorder() {
  try {
    finish();
  } catch (const std::exception& error) {
    std::cerr << "millfire render: " << error.what() << "\n";
  }
}

double FootageRecorder::next_frame_time() const {
  if (!impl_->started) return -std::numeric_limits<double>::infinity();
  double earliest = std::numeric_limits<double>::infinity();
  for (const CameraChannel& channel : impl_->channels) earliest = std::min(earliest, channel.slot_time());
  return earliest;
}

void FootageRecorder::Impl::finish_frame(CameraChannel& channel) {
  if (channel.film->subframes_exposed == 0) return;  // every sub-frame skipped: no frame
  Image image = encoder->take_image();
  renderer->read_frame(*channel.film, image);
  channel.brightness.push_back(brightness_of(image));
  burn_time_stamp(image, channel.frame_time_s, channel.spec.fps);
  if (movies_possible && !channel.movie) {
    try {
      channel.movie = std::make_unique<MovieWriter>(channel.movie_path, image.width, image.height, image.channels);
    } catch (const std::exception& error) {
      std::cerr << "millfire render: camera " << channel.spec.name << ": no movie (" << error.what() << ")\n";
      movies_possible = false;
    }
  }
  ++channel.frames_written;
  encoder->submit(std::move(image), channel.frame_folder / frame_file_name(channel.frames_written),
                  channel.movie.get());
}

void FootageRecorder::Impl::advance(CameraChannel& channel) {
  if (++channel.subframe == channel.spec.motion_blur_subframes) {
    finish_frame(channel);
    channel.subframe = 0;
    ++channel.frame;
  }
}

void FootageRecorder::record(const SceneSnapshot& s) {
  Impl& impl = *impl_;
  if (impl.finished) throw std::logic_error("FootageRecorder::record called after finish()");
  if (!impl.started) {
    // The first snapshot starts every camera's clock and frames the presets.
    for (CameraChannel& channel : impl.channels) {
      channel.clock_origin_s = s.time_s;
      channel.spec = resolve_preset(channel.spec, s.vial_pose);
    }
    impl.first_vial_pose = s.vial_pose.matrix();
    impl.started = true;
  }
  bool uploaded = false;
  for (CameraChannel& channel : impl.channels) {
    if (channel.slot_time() > s.time_s + channel.tolerance()) continue;
    if (!uploaded) {
      impl.context->make_current();
      impl.renderer->upload(s);
      uploaded = true;
    }
    if (channel.subframe == 0) channel.frame_time_s = s.time_s;
    impl.renderer->render(channel.spec, s, *channel.film);
    impl.advance(channel);
    // Slots that fell due since the last call get no repeated image.
    while (channel.slot_time() <= s.time_s + channel.tolerance()) {
      ++channel.slots_skipped;
      impl.advance(channel);
    }
  }
}

void FootageRecorder::finish() {
  Impl& impl = *impl_;
  if (impl.finished) return;
  impl.finished = true;
  impl.encoder->drain();
  for (CameraChannel& channel : impl.channels) {
    if (channel.slots_skipped > 0) {
      std::cerr << "millfire render: camera " << channel.spec.name << ": " << channel.slots_skipped
                << " frame slots fell between two record() calls and were skipped\n";
    }
    if (channel.movie && !channel.movie->close())
      std::cerr << "millfire render: camera " << channel.spec.name << ": ffmpeg failed, no " << channel.movie_path
                << "\n";
    channel.movie.reset();
  }
  if (impl.make_movies && !ffmpeg_on_path())
    std::cerr << "millfire render: note: ffmpeg is not on the PATH, so no MP4s; the PNG frames are in "
              << (impl.out_dir / "frames").string() << "\n";
}

bool FootageRecorder::between_frames() const {
  for (const CameraChannel& channel : impl_->channels)
    if (channel.subframe != 0) return false;
  return true;
}

FootageProgress FootageRecorder::progress() {
  Impl& impl = *impl_;
  impl.encoder->drain();
  FootageProgress p;
  p.started = impl.started;
  p.first_vial_pose.assign(impl.first_vial_pose.data(), impl.first_vial_pose.data() + 16);
  for (const CameraChannel& channel : impl.channels) {
    CameraProgress c;
    c.clock_origin_s = channel.clock_origin_s;
    c.frame_time_s = channel.frame_time_s;
    c.frame = channel.frame;
    c.frames_written = channel.frames_written;
    c.slots_skipped = channel.slots_skipped;
    for (const FrameBrightness& b : channel.brightness)
      c.brightness_mean.push_back(b.mean), c.brightness_p99.push_back(b.p99);
    p.cameras.push_back(std::move(c));
  }
  return p;
}

void FootageRecorder::resume(const FootageProgress& p) {
  Impl& impl = *impl_;
  if (p.cameras.size() != impl.channels.size() || p.first_vial_pose.size() != 16)
    throw std::invalid_argument("footage: the checkpoint's cameras are not the config's");
  impl.started = p.started;
  std::copy(p.first_vial_pose.begin(), p.first_vial_pose.end(), impl.first_vial_pose.data());
  for (std::size_t k = 0; k < impl.channels.size(); ++k) {
    CameraChannel& channel = impl.channels[k];
    const CameraProgress& c = p.cameras[k];
    if (c.brightness_mean.size() != static_cast<std::size_t>(c.frames_written) ||
        c.brightness_p99.size() != c.brightness_mean.size())
      throw std::invalid_argument("footage: the checkpoint's frame list of camera " + channel.spec.name +
                                  " is damaged");
    if (impl.started) {
      Eigen::Isometry3d pose;
      pose.matrix() = impl.first_vial_pose;
      channel.spec = resolve_preset(channel.spec, pose);
    }
    channel.clock_origin_s = c.clock_origin_s;
    channel.frame_time_s = c.frame_time_s;
    channel.frame = c.frame;
    channel.subframe = 0;
    channel.frames_written = c.frames_written;
    channel.slots_skipped = c.slots_skipped;
    channel.brightness.clear();
    for (std::size_t f = 0; f < c.brightness_mean.size(); ++f)
      channel.brightness.push_back({c.brightness_mean[f], c.brightness_p99[f]});
    // The killed run's ffmpeg may still be closing its movie: its file goes, a new one is begun.
    std::filesystem::path partial_movie = channel.movie_path;
    std::filesystem::remove(partial_movie.replace_extension(".partial.mp4"));
    if (!impl.movies_possible || channel.frames_written == 0) continue;
    for (long f = 1; f <= channel.frames_written; ++f) {  // the movie so far, from the frames on disk
      const Image image = read_png(channel.frame_folder / frame_file_name(f));
      if (!channel.movie)
        channel.movie = std::make_unique<MovieWriter>(channel.movie_path, image.width, image.height, image.channels);
      channel.movie->write(image);
    }
  }
}

long FootageRecorder::frames_written(std::size_t camera_index) const {
  return impl_->channels.at(camera_index).frames_written;
}

const std::vector<FrameBrightness>& FootageRecorder::frame_brightness(std::size_t camera_index) const {
  return impl_->channels.at(camera_index).brightness;
}

}  // namespace millfire::render
