// millfire_render_benchmark: frames per second of the off-screen camera at
// 1024x1024 for 5,000 and 500,000 spheres, and where a frame's time goes
// (GL draw, GL readback, PNG encoding, the whole recorder with its encoder
// thread). Prints a table; --json PATH also writes it as JSON.
//
//   millfire_render_benchmark [--frames-small 200] [--frames-large 10] [--size 1024]
//                             [--backend osmesa|egl] [--out /tmp/millfire_render_benchmark]
//                             [--json results.json]
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "render/camera_view.hpp"
#include "render/footage.hpp"
#include "render/gl_context.hpp"
#include "render/png_writer.hpp"
#include "render/scene_renderer.hpp"

namespace mr = millfire::render;

namespace {

constexpr double kVialRadius = 0.019, kVialHalfLength = 0.029, kStroke = 0.025;  // docs/model.md section 1
constexpr double kGrainRadius = 0.0003;                                          // 0.6 mm powder

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// CPU seconds of the whole process, llvmpipe's threads included: less
// sensitive than wall time to other work on a shared machine.
double process_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double load_average() {
  double load = -1;
  if (std::FILE* file = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(file, "%lf", &load) != 1) load = -1;
    std::fclose(file);
  }
  return load;
}

// N grains at random inside the vial, a third of them burning (900-2300 K),
// and the ball; grain radius chosen so that the powder fills the same share
// of the vial whatever N (finer powder for larger N) unless fixed_radius.
mr::SceneSnapshot vial_scene(std::size_t grains, double grain_radius_m) {
  mr::SceneSnapshot scene;
  scene.vial_radius_m = kVialRadius;
  scene.vial_half_length_m = kVialHalfLength;
  std::mt19937 random(12345);
  std::uniform_real_distribution<float> unit(-1, 1), uniform(0, 1);
  const float r = static_cast<float>(grain_radius_m);
  const float inner_radius = static_cast<float>(kVialRadius) - r, inner_half = static_cast<float>(kVialHalfLength) - r;
  while (scene.powder_position.size() < grains) {
    const Eigen::Vector3f p(inner_half * unit(random), inner_radius * unit(random), inner_radius * unit(random));
    if (p.y() * p.y() + p.z() * p.z() > inner_radius * inner_radius) continue;
    scene.powder_position.push_back(p);
    scene.powder_radius.push_back(r);
    scene.powder_temperature.push_back(uniform(random) < 0.33f ? 900 + 1400 * uniform(random) : 298);
  }
  scene.ball_position.push_back({0.01f, 0, -0.01f});
  scene.ball_radius.push_back(0.0062f);
  return scene;
}

mr::CameraSpec benchmark_camera(int size_px) {
  auto cameras = mr::parse_cameras(nullptr, kVialRadius, kVialHalfLength, kStroke);
  mr::CameraSpec camera = cameras[0];  // "top"
  camera.width_px = size_px;
  camera.height_px = size_px;
  return mr::resolve_preset(camera, Eigen::Isometry3d::Identity());
}

struct Row {
  std::string case_name;
  std::size_t spheres = 0;
  double grain_radius_mm = 0;
  double draw_ms = 0, draw_cpu_ms = 0, readback_ms = 0, png_ms = 0, png_kib = 0, recorder_fps = 0, recorder_cpu_ms = 0;
};

// GL draw and readback, and PNG encoding, each timed on its own.
void time_stages(mr::SceneRenderer& renderer, const mr::CameraSpec& camera, const mr::SceneSnapshot& scene, int frames,
                 const std::filesystem::path& out, Row& row) {
  mr::CameraFilm film(camera);
  mr::Image image;
  renderer.upload(scene);  // warm-up: shader compile, buffer growth
  renderer.render(camera, scene, film);
  renderer.read_frame(film, image);

  auto start = Clock::now();
  const double cpu_start = process_cpu_seconds();
  for (int i = 0; i < frames; ++i) {
    renderer.upload(scene);
    renderer.render(camera, scene, film);
    mr::glFinish();
  }
  row.draw_ms = 1e3 * seconds_since(start) / frames;
  row.draw_cpu_ms = 1e3 * (process_cpu_seconds() - cpu_start) / frames;

  double readback_s = 0;
  for (int i = 0; i < frames; ++i) {
    renderer.upload(scene);
    renderer.render(camera, scene, film);
    mr::glFinish();
    start = Clock::now();
    renderer.read_frame(film, image);
    readback_s += seconds_since(start);
  }
  row.readback_ms = 1e3 * readback_s / frames;

  const auto png = out / "stage.png";
  start = Clock::now();
  for (int i = 0; i < frames; ++i) mr::write_png_atomically(png, image);
  row.png_ms = 1e3 * seconds_since(start) / frames;
  row.png_kib = static_cast<double>(std::filesystem::file_size(png)) / 1024;
}

// The real path: FootageRecorder, PNGs on its encoder thread, files on disk.
void time_recorder(const mr::CameraSpec& camera, mr::SceneSnapshot scene, int frames, const std::filesystem::path& out,
                   mr::GlBackend backend, Row& row) {
  std::filesystem::remove_all(out);
  mr::FootageRecorder recorder({camera}, out, false, backend);
  scene.time_s = 0;
  recorder.record(scene);  // warm-up frame
  const auto start = Clock::now();
  const double cpu_start = process_cpu_seconds();
  for (int i = 1; i <= frames; ++i) {
    scene.time_s = i * 1e-3;
    recorder.record(scene);
  }
  recorder.finish();
  row.recorder_fps = frames / seconds_since(start);
  row.recorder_cpu_ms = 1e3 * (process_cpu_seconds() - cpu_start) / frames;
}

int argument(int argc, char** argv, const std::string& name, int fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atoi(argv[i + 1]);
  return fallback;
}

std::string text_argument(int argc, char** argv, const std::string& name, const std::string& fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return argv[i + 1];
  return fallback;
}

int run(int argc, char** argv) {
  const int small_frames = argument(argc, argv, "--frames-small", 200);
  const int large_frames = argument(argc, argv, "--frames-large", 10);
  const int size = argument(argc, argv, "--size", 1024);
  const std::filesystem::path out = text_argument(argc, argv, "--out", "/tmp/millfire_render_benchmark");
  const std::string json_path = text_argument(argc, argv, "--json", "");
  const std::string backend_name = text_argument(argc, argv, "--backend", "osmesa");
  mr::GlBackend backend;
  try {
    backend = mr::gl_backend_named(backend_name);
  } catch (const std::invalid_argument&) {
    std::fprintf(stderr, "millfire_render_benchmark: --backend %s: must be osmesa or egl\n", backend_name.c_str());
    return 2;
  }
  std::filesystem::create_directories(out);

  const double load_before = load_average();
  const char* lp_threads_given = std::getenv("LP_NUM_THREADS");
  const std::string lp_threads = lp_threads_given != nullptr ? lp_threads_given : "(unset: the core count)";
  auto context = mr::make_offscreen_gl_context(backend);
  const std::string renderer_name = context->description();
  const mr::CameraSpec camera = benchmark_camera(size);

  struct Case {
    const char* name;
    const char* folder;  // out/<folder>/frames/top/ keeps the recorder's frames to look at
    std::size_t spheres;
    double radius_m;
    int frames;
  };
  const double fine_radius = kGrainRadius * std::cbrt(5000.0 / 500000.0);  // same powder volume as 5,000
  const Case cases[] = {{"paper powder", "paper_powder", 5000, kGrainRadius, small_frames},
                        {"finer powder", "finer_powder", 500000, fine_radius, large_frames},
                        {"overfull vial", "overfull_vial", 500000, kGrainRadius, large_frames}};

  std::vector<Row> rows;
  {
    mr::SceneRenderer renderer;
    for (const Case& c : cases) {
      Row row;
      row.case_name = c.name;
      row.spheres = c.spheres;
      row.grain_radius_mm = 1e3 * c.radius_m;
      const mr::SceneSnapshot scene = vial_scene(c.spheres, c.radius_m);
      time_stages(renderer, camera, scene, c.frames, out, row);
      rows.push_back(row);
    }
  }
  context.reset();
  for (std::size_t i = 0; i < rows.size(); ++i)
    time_recorder(camera, vial_scene(cases[i].spheres, cases[i].radius_m), cases[i].frames, out / cases[i].folder,
                  backend, rows[i]);

  std::printf("millfire_render_benchmark: %dx%d monochrome, %s backend, %s\n", size, size, backend_name.c_str(),
              renderer_name.c_str());
  std::printf("LP_NUM_THREADS=%s, %u CPU threads, load average %.2f before, %.2f after\n", lp_threads.c_str(),
              std::thread::hardware_concurrency(), load_before, load_average());
  std::printf("%-14s %8s %7s %8s %8s %9s %8s %8s %9s %9s\n", "case", "spheres", "r", "draw", "draw", "readback", "png",
              "png", "recorder", "recorder");
  std::printf("%-14s %8s %7s %8s %8s %9s %8s %8s %9s %9s\n", "", "", "[mm]", "[ms]", "[cpu ms]", "[ms]", "[ms]",
              "[KiB]", "[fps]", "[cpu ms]");
  for (const Row& row : rows)
    std::printf("%-14s %8zu %7.3f %8.2f %8.2f %9.2f %8.2f %8.0f %9.1f %9.1f\n", row.case_name.c_str(), row.spheres,
                row.grain_radius_mm, row.draw_ms, row.draw_cpu_ms, row.readback_ms, row.png_ms, row.png_kib,
                row.recorder_fps, row.recorder_cpu_ms);
  std::printf(
      "draw: upload + render + glFinish; recorder: the whole FootageRecorder path, PNGs written on its\n"
      "encoder thread; cpu ms: process CPU time per frame, all threads.\n");

  if (!json_path.empty()) {
    std::ofstream json(json_path);
    json << "{\n  \"benchmark\": \"millfire_render\",\n  \"width_px\": " << size << ",\n  \"height_px\": " << size
         << ",\n  \"backend\": \"" << backend_name << "\",\n  \"renderer\": \"" << renderer_name
         << "\",\n  \"cpu_threads\": " << std::thread::hardware_concurrency()
         << ",\n  \"load_average_before\": " << load_before << ",\n  \"rows\": [\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& row = rows[i];
      json << "    {\"case\": \"" << row.case_name << "\", \"spheres\": " << row.spheres
           << ", \"grain_radius_mm\": " << row.grain_radius_mm << ", \"draw_ms\": " << row.draw_ms
           << ", \"draw_cpu_ms\": " << row.draw_cpu_ms << ", \"recorder_cpu_ms_per_frame\": " << row.recorder_cpu_ms
           << ", \"readback_ms\": " << row.readback_ms << ", \"png_ms\": " << row.png_ms
           << ", \"png_kib\": " << row.png_kib << ", \"recorder_fps\": " << row.recorder_fps << "}"
           << (i + 1 < rows.size() ? ",\n" : "\n");
    }
    json << "  ]\n}\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& error) {  // no GL context, a failed write: one line
    std::fprintf(stderr, "millfire_render_benchmark: %s\n", error.what());
    return 1;
  }
}
