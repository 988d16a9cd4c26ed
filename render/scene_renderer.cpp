#include "scene_renderer.hpp"

namespace millfire::render {

CameraFilm::CameraFilm(const CameraSpec& camera)
    : frame(camera.width_px + 2 * kGuardBandPx, camera.height_px + 2 * kGuardBandPx,
            camera.colour ? TargetFormat::rgba8 : TargetFormat::grey8, true),
      width_px(camera.width_px), height_px(camera.height_px), channels(camera.colour ? 3 : 1) {
  if (camera.motion_blur_subframes > 1) {
    exposure = std::make_unique<RenderTarget>(frame.width(), frame.height(),
                                              camera.colour ? TargetFormat::rgba32f : TargetFormat::grey32f, false);
  }
}

SceneRenderer::SceneRenderer(CpuAssist cpu_assist) : spheres_(table_, cpu_assist) {}

void SceneRenderer::upload(const SceneSnapshot& snapshot) { spheres_.upload(snapshot); }

void SceneRenderer::render(const CameraSpec& camera, const SceneSnapshot& snapshot, CameraFilm& film) {
  CameraView view = camera_view(camera, snapshot);
  // Widen the view by the guard band, keeping the pixel scale, and render it
  // upside down so that glReadPixels returns rows top to bottom, straight in
  // the PNG's row order with no copy.
  view.clip_from_camera.row(0) *= static_cast<float>(camera.width_px) / static_cast<float>(film.frame.width());
  view.clip_from_camera.row(1) *= -static_cast<float>(camera.height_px) / static_cast<float>(film.frame.height());
  view.viewport_width_px = film.frame.width();
  view.viewport_height_px = film.frame.height();

  film.frame.bind();
  glClearColor(0, 0, 0, 1);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  spheres_.draw(view, camera, snapshot);
  vial_.draw(view, camera, snapshot);
  if (film.exposure) exposure_.accumulate(film.frame, *film.exposure, film.subframes_exposed == 0);
  ++film.subframes_exposed;
}

void SceneRenderer::read_frame(CameraFilm& film, Image& image) {
  if (film.exposure && film.subframes_exposed > 0)
    exposure_.resolve(*film.exposure, film.frame, film.subframes_exposed);
  film.subframes_exposed = 0;
  image.resize(film.width_px, film.height_px, film.channels);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, film.frame.framebuffer());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(kGuardBandPx, kGuardBandPx, image.width, image.height, film.channels == 3 ? GL_RGB : GL_RED,
               GL_UNSIGNED_BYTE, image.pixels.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
}

}  // namespace millfire::render
