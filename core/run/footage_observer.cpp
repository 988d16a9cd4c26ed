#include "run/footage_observer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "io/atomic_file.hpp"
#include "model/config.hpp"

#ifdef MILLFIRE_WITH_RENDER
#include <toml++/toml.h>

#include "measure/pyrometers.hpp"
#include "measure/stroke_axis.hpp"
#include "render/camera_view.hpp"
#include "render/footage.hpp"
#endif

namespace millfire {

#ifdef MILLFIRE_WITH_RENDER
namespace {

render::SceneSnapshot scene_of(const HostState& s, const RigidKinematics& vial, const RunConfig& c) {
  render::SceneSnapshot scene;
  scene.time_s = s.time;
  scene.vial_pose = vial.pose();
  scene.vial_radius_m = 0.5 * c.vial.diameter;
  scene.vial_half_length_m = 0.5 * c.vial.length;
  const size_t n = s.powder_radius.size(), nb = s.ball_radius.size();
  scene.powder_position.resize(n);
  scene.powder_radius.resize(n);
  scene.powder_temperature.resize(n);
  for (size_t i = 0; i < n; ++i) {
    scene.powder_position[i] =
        Eigen::Vector3f(static_cast<float>(s.powder_position[3 * i]), static_cast<float>(s.powder_position[3 * i + 1]),
                        static_cast<float>(s.powder_position[3 * i + 2]));
    scene.powder_radius[i] = static_cast<float>(s.powder_radius[i]);
    scene.powder_temperature[i] = static_cast<float>(s.temperature[i]);
  }
  for (size_t b = 0; b < nb; ++b) {
    scene.ball_position.emplace_back(static_cast<float>(s.ball_position[3 * b]),
                                     static_cast<float>(s.ball_position[3 * b + 1]),
                                     static_cast<float>(s.ball_position[3 * b + 2]));
    scene.ball_radius.push_back(static_cast<float>(s.ball_radius[b]));
  }
  return scene;
}

std::vector<render::CameraSpec> parsed_cameras(const RunConfig& c) {
  toml::table parsed;
  if (!c.render.cameras_toml.empty()) parsed = toml::parse(c.render.cameras_toml);
  try {
    return render::parse_cameras(parsed["camera"].as_array(), 0.5 * c.vial.diameter, 0.5 * c.vial.length,
                                 c.motion.stroke_amplitude);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("config error: render.") + e.what());
  }
}

std::vector<render::CameraSpec> cameras_of(const RunConfig& c, const VialMotion& motion) {
  std::vector<render::CameraSpec> cameras = parsed_cameras(c);
  // The presets frame the box the vial sweeps over one cycle.
  std::vector<Eigen::Isometry3d> cycle;
  constexpr int samples = 128;
  for (int k = 0; k < samples; ++k) cycle.push_back(motion.at(motion.period() * k / samples).pose());
  for (auto& camera : cameras) camera = render::resolve_preset(camera, cycle);
  return cameras;
}

class FootageObserver final : public RunObserver {
 public:
  bool renders() const override { return true; }
  FootageObserver(const RunConfig& c, const VialMotion& motion, const std::filesystem::path& dir)
      : config_(c), cameras_(cameras_of(c, motion)),
        recorder_(cameras_, dir, c.render.movies, render::gl_backend_named(c.render.backend)) {}
  double next_time() const override {
    const double t = recorder_.next_frame_time();
    const double next = std::isfinite(t) ? t : config_.render.start_time;
    return next > config_.render.end_time ? std::numeric_limits<double>::infinity()
                                          : std::max(next, config_.render.start_time);
  }
  void observe(const HostState& s, const RigidKinematics& vial) override {
    if (s.time < config_.render.start_time || s.time > config_.render.end_time) return;
    std::vector<long> before;
    for (size_t k = 0; k < cameras_.size(); ++k) before.push_back(recorder_.frames_written(k));
    recorder_.record(scene_of(s, vial, config_));
    const long glowing = glowing_grains(s);
    for (size_t k = 0; k < cameras_.size(); ++k)
      for (long f = before[k] + 1; f <= recorder_.frames_written(k); ++f) {
        const render::FrameBrightness& b = recorder_.frame_brightness(k).at(static_cast<size_t>(f - 1));
        times_[cameras_[k].name] += fmt::format("{},{:.7f},{:.5f},{:.5f},{}\n", f, s.time, b.mean, b.p99, glowing);
      }
  }
  void finish(const std::filesystem::path& dir) override {
    recorder_.finish();
    for (const auto& cam : cameras_)
      if (std::filesystem::exists(dir / "frames" / cam.name))
        write_file_atomically(dir / "frames" / cam.name / "times.csv",
                              "frame,time_s,mean_brightness,p99_brightness,grains_above_873K\n" + times_[cam.name]);
  }
  bool can_save() const override { return recorder_.between_frames(); }
  void save(ArchiveWriter& out) override {
    const render::FootageProgress p = recorder_.progress();
    out.put(p.started);
    out.put(p.first_vial_pose);
    out.put(static_cast<long>(p.cameras.size()));
    for (const render::CameraProgress& c : p.cameras) {
      out.put(c.clock_origin_s), out.put(c.frame_time_s);
      out.put(c.frame), out.put(c.frames_written), out.put(c.slots_skipped);
      out.put(c.brightness_mean), out.put(c.brightness_p99);
    }
    for (const auto& cam : cameras_) out.put(times_[cam.name]);
  }
  void load(ArchiveReader& in) override {
    render::FootageProgress p;
    in.get(p.started);
    in.get(p.first_vial_pose);
    p.cameras.resize(static_cast<size_t>(in.get<long>()));
    if (p.cameras.size() != cameras_.size()) throw ArchiveCorrupt("the footage's cameras are not the config's");
    for (render::CameraProgress& c : p.cameras) {
      in.get(c.clock_origin_s), in.get(c.frame_time_s);
      in.get(c.frame), in.get(c.frames_written), in.get(c.slots_skipped);
      in.get(c.brightness_mean), in.get(c.brightness_p99);
    }
    for (const auto& cam : cameras_) in.get(times_[cam.name]);
    recorder_.resume(p);
  }

 private:
  const RunConfig& config_;
  std::vector<render::CameraSpec> cameras_;
  render::FootageRecorder recorder_;
  std::map<std::string, std::string> times_;
};

}  // namespace

std::unique_ptr<RunObserver> make_footage_observer(const RunConfig& config, const VialMotion& motion,
                                                   const std::filesystem::path& run_dir) {
  if (!config.render.enabled) return nullptr;
  const std::string missing = render::gl_backend_missing(render::gl_backend_named(config.render.backend));
  if (!missing.empty()) {
    fmt::print(stderr, "millfire: footage skipped: {}\n", missing);
    return nullptr;
  }
  return std::make_unique<FootageObserver>(config, motion, run_dir);
}
bool footage_available() { return render::gl_backend_missing(render::GlBackend::osmesa).empty(); }
void check_cameras(const RunConfig& config) { parsed_cameras(config); }
#else
std::unique_ptr<RunObserver> make_footage_observer(const RunConfig& config, const VialMotion&,
                                                   const std::filesystem::path&) {
  if (config.render.enabled)
    fmt::print(stderr,
               "millfire: footage skipped: this build has no renderer (configure with MILLFIRE_ENABLE_RENDER=ON)\n");
  return nullptr;
}
bool footage_available() { return false; }
void check_cameras(const RunConfig&) {}
#endif

}  // namespace millfire
