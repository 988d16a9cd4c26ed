// render.backend = "egl": a context through EGL with no surface. Here EGL
// gives Mesa's llvmpipe, the renderer OSMesa gives, so frames and PNG files
// must be the same bit for bit whichever backend made them; on a GPU the
// same code reaches the driver's EGL device.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>

#include "render/footage.hpp"
#include "render/gl_context.hpp"
#include "render/render_test_support.hpp"

namespace millfire::render::testing {
namespace {

// Impostor sprites, plain points (a finer powder) and the ball in one scene.
SceneSnapshot mixed_scene(float grain_radius_m) {
  SceneSnapshot scene = empty_scene();
  std::mt19937 random(5);
  std::uniform_real_distribution<float> unit(-1, 1), uniform(0, 1);
  while (scene.powder_position.size() < 3000) {
    const Eigen::Vector3f p(0.028f * unit(random), 0.018f * unit(random), 0.018f * unit(random));
    if (p.y() * p.y() + p.z() * p.z() > 0.018f * 0.018f) continue;
    add_grain(scene, p, grain_radius_m, uniform(random) < 0.3f ? 900 + 1400 * uniform(random) : 298);
  }
  scene.ball_position.push_back({0.01f, 0, -0.005f});
  scene.ball_radius.push_back(0.006f);
  return scene;
}

CameraSpec lit_camera(bool colour) {
  CameraSpec camera = test_camera({0.02, -0.1, 0.15}, {0, 0, 0}, {0, 0, 1}, 30, 320);
  camera.ambient = 0.2;
  camera.diffuse = 0.4;
  camera.colour = colour;
  return camera;
}

TEST(EglBackend, GivesOsmesasFramesBitForBit) {
  const SceneSnapshot coarse = mixed_scene(0.0008f), fine = mixed_scene(0.0001f);
  std::vector<Image> through_osmesa;
  for (bool colour : {false, true})
    for (const SceneSnapshot* scene : {&coarse, &fine})
      through_osmesa.push_back(render_frame(lit_camera(colour), *scene));

  std::unique_ptr<GlContext> context = make_offscreen_gl_context(GlBackend::egl);
  EXPECT_NE(context->description().find("EGL"), std::string::npos) << context->description();
  {
    SceneRenderer renderer;
    std::size_t k = 0;
    for (bool colour : {false, true})
      for (const SceneSnapshot* scene : {&coarse, &fine}) {
        const Image image = render_frame_with(renderer, lit_camera(colour), *scene);
        EXPECT_TRUE(image.pixels == through_osmesa[k].pixels) << "colour " << colour << ", scene " << k % 2;
        ++k;
      }
  }
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), {});
}

TEST(EglBackend, RecorderWritesTheSamePngs) {
  const SceneSnapshot scene = mixed_scene(0.0008f);
  CameraSpec camera = lit_camera(false);
  camera.name = "side";
  camera.fps = 1000;
  std::map<GlBackend, std::filesystem::path> folders;
  for (GlBackend backend : {GlBackend::osmesa, GlBackend::egl}) {
    const auto folder = std::filesystem::temp_directory_path() /
                        (std::string("millfire_egl_test_") + (backend == GlBackend::egl ? "egl" : "osmesa"));
    std::filesystem::remove_all(folder);
    FootageRecorder recorder({camera}, folder, false, backend);
    SceneSnapshot s = scene;
    for (int i = 0; i < 3; ++i) {
      s.time_s = 1e-3 * i;
      recorder.record(s);
    }
    recorder.finish();
    EXPECT_EQ(recorder.frames_written(0), 3);
    folders[backend] = folder;
  }
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", i + 1);
    const std::string a = file_bytes(folders[GlBackend::osmesa] / "frames" / "side" / name);
    const std::string b = file_bytes(folders[GlBackend::egl] / "frames" / "side" / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << name;
  }
}

TEST(EglBackend, UnknownBackendNamesTheKey) {
  EXPECT_EQ(gl_backend_named("egl"), GlBackend::egl);
  try {
    gl_backend_named("vulkan");
    FAIL() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("render.backend"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace millfire::render::testing
