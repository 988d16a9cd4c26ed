// Renders snapshots for cameras into their own framebuffers and reads the
// 8-bit frames back. Needs a current GlContext for its whole life.
#pragma once

#include <memory>

#include "camera_view.hpp"
#include "exposure_pass.hpp"
#include "image.hpp"
#include "planck_table.hpp"
#include "render_target.hpp"
#include "sphere_pass.hpp"
#include "vial_pass.hpp"

namespace millfire::render {

// One camera's framebuffers: the 8-bit frame (with depth) and, with motion
// blur, the float exposure it accumulates sub-frames in; both larger than
// the camera's image by kGuardBandPx on each side.
struct CameraFilm {
  explicit CameraFilm(const CameraSpec& camera);
  RenderTarget frame;
  std::unique_ptr<RenderTarget> exposure;
  int subframes_exposed = 0;
  int width_px, height_px, channels;  // of the image read back; channels 1 or 3
};

class SceneRenderer {
 public:
  explicit SceneRenderer(CpuAssist cpu_assist = CpuAssist::automatic);

  // Once per snapshot, before render() for each camera.
  void upload(const SceneSnapshot& snapshot);
  // Draws the uploaded snapshot as seen by camera (preset already resolved).
  // With film.exposure, adds it as one more sub-frame of the exposure.
  void render(const CameraSpec& camera, const SceneSnapshot& snapshot, CameraFilm& film);
  // Reads the frame (the mean of the exposed sub-frames) into image, rows top
  // to bottom, and starts a new exposure. Reuses image's storage.
  void read_frame(CameraFilm& film, Image& image);

  const SensorEmissionTable& emission_table() const { return table_; }
  // How the uploaded powder goes for this view, and where plain points are rasterized.
  SpherePass::PowderStyle powder_style(const CameraView& view) const { return spheres_.powder_style(view); }
  bool cpu_assists() const { return spheres_.cpu_assists(); }

 private:
  SensorEmissionTable table_;
  SpherePass spheres_;
  VialPass vial_;
  ExposurePass exposure_;
};

}  // namespace millfire::render
