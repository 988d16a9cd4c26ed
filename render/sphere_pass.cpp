#include "sphere_pass.hpp"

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

SpherePass::SpherePass(const SensorEmissionTable& table)
    : program_("sphere impostor", shaders::sphere_vertex, shaders::sphere_fragment),
      camera_from_vial_(program_.uniform("camera_from_vial")),
      clip_from_camera_(program_.uniform("clip_from_camera")),
      table_scale_(program_.uniform("table_scale")),
      gain_(program_.uniform("gain")),
      ambient_(program_.uniform("ambient")),
      colour_camera_(program_.uniform("colour_camera")),
      emission_table_(program_.uniform("emission_table")) {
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
  const double step =
      (SensorEmissionTable::kMaxTemperatureK - SensorEmissionTable::kMinTemperatureK) / (n - 1);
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
    throw std::invalid_argument("SceneSnapshot: powder_position, powder_radius and powder_temperature differ in length (" +
                                std::to_string(powder) + ", " + std::to_string(s.powder_radius.size()) + ", " +
                                std::to_string(s.powder_temperature.size()) + ")");
  }
  if (s.ball_radius.size() != s.ball_position.size()) {
    throw std::invalid_argument("SceneSnapshot: ball_position and ball_radius differ in length (" +
                                std::to_string(s.ball_position.size()) + ", " + std::to_string(s.ball_radius.size()) +
                                ")");
  }
  reserve(powder_, powder);
  if (powder > 0) {
    upload_floats(powder_.position, s.powder_position.data(), powder * 3 * sizeof(float));
    upload_floats(powder_.radius, s.powder_radius.data(), powder * sizeof(float));
    upload_floats(powder_.temperature, s.powder_temperature.data(), powder * sizeof(float));
  }
  reserve(balls_, s.ball_position.size());
  if (balls_.count > 0) {
    upload_floats(balls_.position, s.ball_position.data(), balls_.count * 3 * sizeof(float));
    upload_floats(balls_.radius, s.ball_radius.data(), balls_.count * sizeof(float));
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

void SpherePass::draw(const CameraView& view, const CameraSpec& camera) const {
  program_.use();
  glUniformMatrix4fv(camera_from_vial_, 1, GL_FALSE, view.camera_from_vial.data());
  glUniformMatrix4fv(clip_from_camera_, 1, GL_FALSE, view.clip_from_camera.data());
  glUniform2f(table_scale_, table_scale_x_, table_scale_y_);
  glUniform1f(gain_, static_cast<float>(camera.gain));
  glUniform1f(ambient_, static_cast<float>(camera.ambient));
  glUniform1i(colour_camera_, camera.colour ? 1 : 0);
  glUniform1i(emission_table_, kEmissionTextureUnit);
  glActiveTexture(GL_TEXTURE0 + kEmissionTextureUnit);
  glBindTexture(GL_TEXTURE_1D, table_texture_);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  if (powder_.count > 0) {
    glBindVertexArray(powder_.vertex_array);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(powder_.count));
  }
  if (balls_.count > 0) {
    glBindVertexArray(balls_.vertex_array);
    glVertexAttrib1f(kTemperatureAttribute, kBallTemperatureK);  // constant: no per-ball array
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(balls_.count));
  }
  glBindVertexArray(0);
}

}  // namespace millfire::render
