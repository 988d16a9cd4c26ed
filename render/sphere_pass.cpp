#include "sphere_pass.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shaders.hpp"

namespace millfire::render {

namespace {

constexpr GLuint kPositionAttribute = 0, kRadiusAttribute = 1, kTemperatureAttribute = 2;
constexpr GLint kEmissionTextureUnit = 0;

void upload_floats(GLuint buffer, const void* data, std::size_t bytes) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
}

}  // namespace

SpherePass::ImpostorProgram::ImpostorProgram(const char* name, const char* vertex_source, const char* fragment_source)
    : program(name, vertex_source, fragment_source), camera_from_vial(program.uniform("camera_from_vial")),
      clip_from_camera(program.uniform("clip_from_camera")), viewport_px(program.uniform("viewport_px")),
      table_scale(program.uniform("table_scale")), gain(program.uniform("gain")), ambient(program.uniform("ambient")),
      diffuse(program.uniform("diffuse")), colour_camera(program.uniform("colour_camera")),
      emission_table(program.uniform("emission_table")) {}

SpherePass::SpherePass(const SensorEmissionTable& table, CpuAssist cpu_assist)
    : quads_("sphere impostor quads", shaders::sphere_quad_vertex, shaders::sphere_fragment),
      points_("sphere impostor points", shaders::sphere_point_vertex, shaders::sphere_fragment),
      plain_points_("plain grain points", shaders::sphere_plain_point_vertex, shaders::plain_point_fragment),
      splat_(table) {
  if (cpu_assist == CpuAssist::automatic) {
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string name = renderer != nullptr ? renderer : "";
    cpu_assists_ = name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos;
  } else {
    cpu_assists_ = cpu_assist == CpuAssist::on;
  }
  GLfloat point_sizes[2] = {1, 1};
  glGetFloatv(GL_POINT_SIZE_RANGE, point_sizes);
  largest_point_px_ = point_sizes[1];
  glGenTextures(1, &table_texture_);
  glBindTexture(GL_TEXTURE_1D, table_texture_);
  glTexImage1D(GL_TEXTURE_1D, 0, GL_RGBA32F, SensorEmissionTable::kEntries, 0, GL_RGBA, GL_FLOAT,
               table.texels().data());
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_1D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_1D, 0);
  // Texel i sits at (i + 0.5) / N; entry i is temperature T_min + i * step.
  const double n = SensorEmissionTable::kEntries;
  const double step = (SensorEmissionTable::kMaxTemperatureK - SensorEmissionTable::kMinTemperatureK) / (n - 1);
  table_scale_x_ = static_cast<float>(1.0 / (step * n));
  table_scale_y_ = static_cast<float>((0.5 - SensorEmissionTable::kMinTemperatureK / step) / n);
  create(powder_, true);
  create(balls_, false);
}

SpherePass::~SpherePass() {
  for (SphereBuffers* buffers : {&powder_, &balls_}) {
    const GLuint names[] = {buffers->position, buffers->radius, buffers->temperature};
    glDeleteBuffers(3, names);
    glDeleteVertexArrays(1, &buffers->vertex_array);
  }
  glDeleteTextures(1, &table_texture_);
}

void SpherePass::create(SphereBuffers& buffers, bool with_temperature) {
  glGenVertexArrays(1, &buffers.vertex_array);
  glGenBuffers(1, &buffers.position);
  glGenBuffers(1, &buffers.radius);
  if (with_temperature) glGenBuffers(1, &buffers.temperature);
  glBindVertexArray(buffers.vertex_array);
  const auto attribute = [](GLuint buffer, GLuint index, GLint components) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, 16, nullptr, GL_STREAM_DRAW);
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, components, GL_FLOAT, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(index, 1);
  };
  attribute(buffers.position, kPositionAttribute, 3);
  attribute(buffers.radius, kRadiusAttribute, 1);
  if (with_temperature) attribute(buffers.temperature, kTemperatureAttribute, 1);
  glBindVertexArray(0);
}

void SpherePass::reserve(SphereBuffers& buffers, std::size_t count) {
  buffers.count = count;
  if (count <= buffers.capacity) return;
  std::size_t capacity = buffers.capacity > 0 ? buffers.capacity : 1024;
  while (capacity < count) capacity *= 2;
  const auto grow = [](GLuint buffer, std::size_t bytes) {
    if (buffer == 0) return;
    glBindBuffer(GL_ARRAY_BUFFER, buffer);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes), nullptr, GL_STREAM_DRAW);
  };
  grow(buffers.position, capacity * 3 * sizeof(float));
  grow(buffers.radius, capacity * sizeof(float));
  grow(buffers.temperature, capacity * sizeof(float));
  buffers.capacity = capacity;
}

void SpherePass::upload(const SceneSnapshot& s) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "positions are uploaded as packed xyz");
  const std::size_t powder = s.powder_position.size();
  if (s.powder_radius.size() != powder || s.powder_temperature.size() != powder) {
    throw std::invalid_argument(
        "SceneSnapshot: powder_position, powder_radius and powder_temperature differ in length (" +
        std::to_string(powder) + ", " + std::to_string(s.powder_radius.size()) + ", " +
        std::to_string(s.powder_temperature.size()) + ")");
  }
  if (s.ball_radius.size() != s.ball_position.size()) {
    throw std::invalid_argument("SceneSnapshot: ball_position and ball_radius differ in length (" +
                                std::to_string(s.ball_position.size()) + ", " + std::to_string(s.ball_radius.size()) +
                                ")");
  }
  largest_powder_radius_ = 0;
  for (float radius : s.powder_radius) largest_powder_radius_ = std::max(largest_powder_radius_, radius);
  powder_on_gl_ = false;
  reserve(balls_, s.ball_position.size());
  if (balls_.count > 0) {
    upload_floats(balls_.position, s.ball_position.data(), balls_.count * 3 * sizeof(float));
    upload_floats(balls_.radius, s.ball_radius.data(), balls_.count * sizeof(float));
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void SpherePass::fill_powder(const Eigen::Vector3f* position, const float* radius, const float* temperature,
                             std::size_t count) {
  reserve(powder_, count);
  if (count > 0) {
    upload_floats(powder_.position, position, count * 3 * sizeof(float));
    upload_floats(powder_.radius, radius, count * sizeof(float));
    upload_floats(powder_.temperature, temperature, count * sizeof(float));
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void SpherePass::upload_powder(const SceneSnapshot& s) {
  fill_powder(s.powder_position.data(), s.powder_radius.data(), s.powder_temperature.data(), s.powder_position.size());
  powder_on_gl_ = true;
}

std::size_t SpherePass::upload_visible_powder(const CameraView& view, const SceneSnapshot& s) {
  cull_.visible_grains(view, s, visible_);
  visible_position_.resize(visible_.size());
  visible_radius_.resize(visible_.size());
  visible_temperature_.resize(visible_.size());
  for (std::size_t k = 0; k < visible_.size(); ++k) {
    const std::uint32_t i = visible_[k];
    visible_position_[k] = s.powder_position[i];
    visible_radius_[k] = s.powder_radius[i];
    visible_temperature_[k] = s.powder_temperature[i];
  }
  fill_powder(visible_position_.data(), visible_radius_.data(), visible_temperature_.data(), visible_.size());
  powder_on_gl_ = false;  // powder_ holds this view's grains only
  return visible_.size();
}

SpherePass::PowderStyle SpherePass::powder_style(const CameraView& view) const {
  // The point vertex shader's size bound, for the largest grain at the near
  // plane and the frame's corner (the worst case), must fit the point size limit.
  const double r = largest_powder_radius_, depth = view.near_m;
  if (depth <= 2 * r) return PowderStyle::impostor_quads;
  const double focal_px = 0.5 * view.viewport_width_px * view.clip_from_camera(0, 0);
  if (2 * focal_px * r / depth <= kPlainPointLargestPx) return PowderStyle::plain_points;
  const double tan_corner = std::hypot(1.0 / view.clip_from_camera(0, 0), 1.0 / view.clip_from_camera(1, 1));
  const double off_axis = tan_corner * depth;
  const double size_px = 2 * focal_px * ((off_axis + r) / (depth - r) - off_axis / depth) + 2;
  return size_px < std::min<double>(largest_point_px_ - 1, 2 * kGuardBandPx) ? PowderStyle::impostor_points
                                                                             : PowderStyle::impostor_quads;
}

void SpherePass::use(const ImpostorProgram& impostor, const CameraView& view, const CameraSpec& camera) const {
  impostor.program.use();
  glUniformMatrix4fv(impostor.camera_from_vial, 1, GL_FALSE, view.camera_from_vial.data());
  glUniformMatrix4fv(impostor.clip_from_camera, 1, GL_FALSE, view.clip_from_camera.data());
  glUniform2f(impostor.viewport_px, static_cast<float>(view.viewport_width_px),
              static_cast<float>(view.viewport_height_px));
  glUniform2f(impostor.table_scale, table_scale_x_, table_scale_y_);
  glUniform1f(impostor.gain, static_cast<float>(camera.gain));
  glUniform1f(impostor.ambient, static_cast<float>(camera.ambient));
  glUniform1f(impostor.diffuse, static_cast<float>(camera.diffuse));
  glUniform1i(impostor.colour_camera, camera.colour ? 1 : 0);
  glUniform1i(impostor.emission_table, kEmissionTextureUnit);
}

void SpherePass::draw(const CameraView& view, const CameraSpec& camera, const SceneSnapshot& snapshot) {
  glActiveTexture(GL_TEXTURE0 + kEmissionTextureUnit);
  glBindTexture(GL_TEXTURE_1D, table_texture_);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  const PowderStyle style = powder_style(view);
  if (!snapshot.powder_position.empty() && style == PowderStyle::plain_points && cpu_assists_) {
    splat_.rasterize(view, snapshot,
                     {static_cast<float>(camera.gain), static_cast<float>(camera.ambient),
                      static_cast<float>(camera.diffuse), camera.colour});
    splat_pass_.draw(splat_);
    glActiveTexture(GL_TEXTURE0 + kEmissionTextureUnit);
    glBindTexture(GL_TEXTURE_1D, table_texture_);
  } else if (!snapshot.powder_position.empty()) {
    std::size_t count = snapshot.powder_position.size();
    if (cpu_assists_ && style != PowderStyle::plain_points && count >= kGrainsWorthCulling) {
      count = upload_visible_powder(view, snapshot);
    } else if (!powder_on_gl_) {
      upload_powder(snapshot);
    }
    glBindVertexArray(powder_.vertex_array);
    if (style != PowderStyle::impostor_quads) {
      use(style == PowderStyle::plain_points ? plain_points_ : points_, view, camera);
      glEnable(GL_PROGRAM_POINT_SIZE);
      // The per-instance attributes serve as per-vertex ones here: one point per grain.
      for (GLuint attribute : {kPositionAttribute, kRadiusAttribute, kTemperatureAttribute})
        glVertexAttribDivisor(attribute, 0);
      glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(count));
      for (GLuint attribute : {kPositionAttribute, kRadiusAttribute, kTemperatureAttribute})
        glVertexAttribDivisor(attribute, 1);
    } else {
      use(quads_, view, camera);
      glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(count));
    }
  }
  if (balls_.count > 0) {
    use(quads_, view, camera);
    glBindVertexArray(balls_.vertex_array);
    glVertexAttrib1f(kTemperatureAttribute, kBallTemperatureK);  // constant: no per-ball array
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(balls_.count));
  }
  glBindVertexArray(0);
}

}  // namespace millfire::render
