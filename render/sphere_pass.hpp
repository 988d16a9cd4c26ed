// Powder grains and balls as ray-cast sphere impostors (no meshes): exact
// perspective outline, per-fragment depth and normal; brightness from the
// sensor's emission table at the grain's temperature plus Lambert ambient.
// Powder goes as point sprites (one vertex per grain, 4x less vertex work
// than quads, which is what limits llvmpipe at 500,000 grains) unless a grain
// could exceed the largest point size; then, and for balls, instanced quads.
#pragma once

#include <cstdint>
#include <vector>

#include "camera_view.hpp"
#include "occlusion_cull.hpp"
#include "planck_table.hpp"
#include "point_splat.hpp"
#include "shader_program.hpp"
#include "splat_pass.hpp"

namespace millfire::render {

// Point sprites are dropped whole when their centre leaves the clip volume,
// so frames are rendered with this many pixels of unseen margin on each side
// and points are used only for sprites at most twice this size: a grain cut by
// the frame's edge is then still drawn.
constexpr int kGuardBandPx = 16;

// Ball temperature for shading: the steel ball does not burn (docs/model.md).
constexpr float kBallTemperatureK = 298;

// Powder whose largest grain is at most this many pixels across, wherever it
// is in the view, goes as plain points: one flat-shaded square per grain.
constexpr double kPlainPointLargestPx = 3;

// Work the CPU takes from a software GL: plain points rasterized by
// PointSplat, and impostors that cannot show dropped by OcclusionCull
// (above kGrainsWorthCulling grains). automatic: on when GL is a software
// rasterizer (llvmpipe, softpipe), off on a GPU, which does both faster.
enum class CpuAssist { automatic, on, off };

constexpr std::size_t kGrainsWorthCulling = 20000;

class SpherePass {
 public:
  explicit SpherePass(const SensorEmissionTable& table, CpuAssist cpu_assist = CpuAssist::automatic);
  ~SpherePass();
  SpherePass(const SpherePass&) = delete;
  SpherePass& operator=(const SpherePass&) = delete;

  // Copies the snapshot's balls to GL buffers (once per snapshot, shared by
  // all cameras); its powder follows when a camera first draws it in GL.
  // Throws std::invalid_argument when array lengths differ.
  void upload(const SceneSnapshot& snapshot);
  // Draws the uploaded snapshot into the bound framebuffer (the view's
  // viewport) with depth test and write.
  void draw(const CameraView& view, const CameraSpec& camera, const SceneSnapshot& snapshot);
  // Whether the CPU assists GL (CpuAssist).
  bool cpu_assists() const { return cpu_assists_; }
  // How draw() sends the powder for this view: grains a few pixels across as
  // plain points, small ones as impostor point sprites, large ones as quads.
  enum class PowderStyle { plain_points, impostor_points, impostor_quads };
  PowderStyle powder_style(const CameraView& view) const;

 private:
  struct SphereBuffers {
    GLuint vertex_array = 0, position = 0, radius = 0, temperature = 0;
    std::size_t capacity = 0, count = 0;
  };
  struct ImpostorProgram {
    ImpostorProgram(const char* name, const char* vertex_source, const char* fragment_source);
    ShaderProgram program;
    GLint camera_from_vial, clip_from_camera, viewport_px, table_scale, gain, ambient, diffuse, colour_camera,
        emission_table;
  };
  void create(SphereBuffers& buffers, bool with_temperature);
  void reserve(SphereBuffers& buffers, std::size_t count);
  void use(const ImpostorProgram& impostor, const CameraView& view, const CameraSpec& camera) const;
  // Fills powder_ with count grains.
  void fill_powder(const Eigen::Vector3f* position, const float* radius, const float* temperature, std::size_t count);
  void upload_powder(const SceneSnapshot& snapshot);
  // Uploads the grains that may show in the view; returns their count.
  std::size_t upload_visible_powder(const CameraView& view, const SceneSnapshot& snapshot);

  ImpostorProgram quads_, points_, plain_points_;
  GLuint table_texture_ = 0;
  float table_scale_x_ = 0, table_scale_y_ = 0, largest_point_px_ = 1;
  SphereBuffers powder_, balls_;
  bool powder_on_gl_ = false;  // the uploaded snapshot's powder is in powder_
  float largest_powder_radius_ = 0;
  bool cpu_assists_ = false;
  PointSplat splat_;
  SplatPass splat_pass_;
  OcclusionCull cull_;
  std::vector<std::uint32_t> visible_;
  std::vector<Eigen::Vector3f> visible_position_;
  std::vector<float> visible_radius_, visible_temperature_;
};

}  // namespace millfire::render
