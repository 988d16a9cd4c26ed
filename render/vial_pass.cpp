#include "vial_pass.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "shaders.hpp"

namespace millfire::render {

namespace {

constexpr int kLoopSegments = 96;
constexpr int kSideLines = 8;
constexpr float kLoopPositions[] = {-1.0f, 0.0f, 1.0f};  // ends and middle, in half lengths

std::vector<float> unit_cylinder_lines() {
  constexpr float kTwoPi = 6.28318530718f;
  std::vector<float> points;
  const auto add = [&](float x, float angle) { points.insert(points.end(), {x, std::cos(angle), std::sin(angle)}); };
  for (float x : kLoopPositions) {
    for (int i = 0; i < kLoopSegments; ++i) {
      add(x, kTwoPi * i / kLoopSegments);
      add(x, kTwoPi * (i + 1) / kLoopSegments);
    }
  }
  for (int i = 0; i < kSideLines; ++i) {
    const float angle = kTwoPi * (i + 0.5f) / kSideLines;
    add(-1, angle);
    add(1, angle);
  }
  return points;
}

}  // namespace

VialPass::VialPass()
    : program_("vial outline", shaders::vial_vertex, shaders::vial_fragment),
      clip_from_vial_(program_.uniform("clip_from_vial")), cylinder_scale_(program_.uniform("cylinder_scale")),
      outline_(program_.uniform("outline")), opacity_(program_.uniform("opacity")) {
  const std::vector<float> points = unit_cylinder_lines();
  vertex_count_ = static_cast<GLsizei>(points.size() / 3);
  glGenVertexArrays(1, &vertex_array_);
  glGenBuffers(1, &vertices_);
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(points.size() * sizeof(float)), points.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

VialPass::~VialPass() {
  glDeleteBuffers(1, &vertices_);
  glDeleteVertexArrays(1, &vertex_array_);
}

void VialPass::draw(const CameraView& view, const CameraSpec& camera, const SceneSnapshot& snapshot) const {
  if (snapshot.vial_radius_m <= 0 || snapshot.vial_half_length_m <= 0 || camera.ambient <= 0) return;
  const Eigen::Matrix4f clip_from_vial = view.clip_from_camera * view.camera_from_vial;
  program_.use();
  glUniformMatrix4fv(clip_from_vial_, 1, GL_FALSE, clip_from_vial.data());
  glUniform3f(cylinder_scale_, static_cast<float>(snapshot.vial_half_length_m),
              static_cast<float>(snapshot.vial_radius_m), static_cast<float>(snapshot.vial_radius_m));
  glUniform1f(outline_, std::min(1.0f, kVialOutlineToAmbient * static_cast<float>(camera.ambient)));
  glUniform1f(opacity_, kVialOpacity);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glBindVertexArray(vertex_array_);
  glDrawArrays(GL_LINES, 0, vertex_count_);
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
}

}  // namespace millfire::render
