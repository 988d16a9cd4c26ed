#include "shaders.hpp"

namespace millfire::render::shaders {

// The quad lies in the plane through the sphere's centre perpendicular to the
// line of sight to it, with half-size r d / sqrt(d^2 - r^2): the radius of the
// silhouette cone there, so the quad covers the exact perspective outline.
const char* const sphere_vertex = R"(#version 450 core
layout(location = 0) in vec3 centre_vial;
layout(location = 1) in float radius;
layout(location = 2) in float temperature;
uniform mat4 camera_from_vial;
uniform mat4 clip_from_camera;
flat out vec3 centre;
flat out float sphere_radius;
flat out float sphere_temperature;
out vec3 quad_point;
const vec2 corners[4] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(-1, 1), vec2(1, 1));
void main() {
  centre = (camera_from_vial * vec4(centre_vial, 1)).xyz;
  sphere_radius = radius;
  sphere_temperature = temperature;
  float d = length(centre);
  if (d <= radius * 1.0001) {  // camera inside the sphere: not drawn
    gl_Position = vec4(2, 2, 2, 1);
    quad_point = vec3(0);
    return;
  }
  vec3 sight = centre / d;
  vec3 u = normalize(cross(sight, abs(sight.y) < 0.9 ? vec3(0, 1, 0) : vec3(1, 0, 0)));
  vec3 v = cross(u, sight);
  float half_size = radius * d / sqrt(d * d - radius * radius);
  vec2 corner = corners[gl_VertexID];
  quad_point = centre + half_size * (corner.x * u + corner.y * v);
  gl_Position = clip_from_camera * vec4(quad_point, 1);
}
)";

// Ray from the eye through the fragment; the nearer intersection gives depth
// and the normal. The discriminant is r^2 - |c - (c.dir) dir|^2, not
// (c.dir)^2 - |c|^2 + r^2, which cancels catastrophically in float for
// sub-millimetre grains seen from decimetres away.
const char* const sphere_fragment = R"(#version 450 core
flat in vec3 centre;
flat in float sphere_radius;
flat in float sphere_temperature;
in vec3 quad_point;
uniform mat4 clip_from_camera;
uniform sampler1D emission_table;  // (r, g, b, monochrome) signal, 1 at the reference temperature
uniform vec2 table_scale;          // texture coordinate = temperature * x + y
uniform float gain;
uniform float ambient;
uniform bool colour_camera;
out vec4 signal;
void main() {
  vec3 dir = normalize(quad_point);
  float along = dot(centre, dir);
  vec3 off_axis = centre - along * dir;
  float discriminant = sphere_radius * sphere_radius - dot(off_axis, off_axis);
  if (discriminant < 0.0) discard;
  vec3 hit = (along - sqrt(discriminant)) * dir;
  vec3 normal = (hit - centre) / sphere_radius;
  vec4 clip = clip_from_camera * vec4(hit, 1);
  gl_FragDepth = 0.5 * clip.z / clip.w + 0.5;
  // Ambient light from the camera's direction, Lambert: 1 where face-on.
  float lambert = max(dot(normal, -dir), 0.0);
  vec4 emitted = texture(emission_table, sphere_temperature * table_scale.x + table_scale.y);
  vec3 value = gain * (colour_camera ? emitted.rgb : vec3(emitted.a)) + ambient * lambert;
  signal = vec4(min(value, vec3(1.0)), 1.0);
}
)";

const char* const vial_vertex = R"(#version 450 core
layout(location = 0) in vec3 unit_cylinder_point;  // axis x in [-1, 1], radius 1
uniform mat4 clip_from_vial;
uniform vec3 cylinder_scale;  // (half length, radius, radius)
void main() {
  gl_Position = clip_from_vial * vec4(unit_cylinder_point * cylinder_scale, 1);
}
)";

const char* const vial_fragment = R"(#version 450 core
uniform float outline;
uniform float opacity;
out vec4 signal;
void main() {
  signal = vec4(vec3(outline), opacity);
}
)";

const char* const fullscreen_vertex = R"(#version 450 core
out vec2 uv;
void main() {
  vec2 corner = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  uv = corner;
  gl_Position = vec4(corner * 2.0 - 1.0, 0, 1);
}
)";

const char* const weighted_copy_fragment = R"(#version 450 core
in vec2 uv;
uniform sampler2D source;
uniform float weight;
out vec4 signal;
void main() {
  signal = weight * texture(source, uv);
}
)";

}  // namespace millfire::render::shaders
