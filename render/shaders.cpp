#include "shaders.hpp"

namespace millfire::render::shaders {

// The shared inputs and outputs of both sphere vertex shaders. The emission
// table is read per sphere here, not per fragment: texture fetches are dear
// on llvmpipe. Table: (r, g, b, monochrome) signal, 1 at the reference
// temperature; texture coordinate = temperature * x + y.
#define SPHERE_VERTEX_PROLOGUE                                                                 \
  "#version 450 core\n"                                                                        \
  "layout(location = 0) in vec3 centre_vial;\n"                                                \
  "layout(location = 1) in float radius;\n"                                                    \
  "layout(location = 2) in float temperature;\n"                                               \
  "uniform mat4 camera_from_vial;\n"                                                           \
  "uniform mat4 clip_from_camera;\n"                                                           \
  "uniform vec2 viewport_px;\n"                                                                \
  "uniform sampler1D emission_table;\n"                                                        \
  "uniform vec2 table_scale;\n"                                                                \
  "uniform float gain;\n"                                                                      \
  "uniform bool colour_camera;\n"                                                              \
  "flat out vec3 centre;\n"                                                                    \
  "flat out float sphere_radius;\n"                                                            \
  "flat out vec3 emitted;\n"                                                                   \
  "void emit() {\n"                                                                            \
  "  vec4 e = textureLod(emission_table, temperature * table_scale.x + table_scale.y, 0.0);\n" \
  "  emitted = gain * (colour_camera ? e.rgb : vec3(e.a));\n"                                  \
  "}\n"

// The key light, in camera space: from the image's upper left, towards the viewer.
#define KEY_LIGHT "const vec3 key_light = vec3(-0.5, 0.7, 0.5) / length(vec3(-0.5, 0.7, 0.5));\n"

// The quad lies in the plane through the sphere's centre perpendicular to the
// line of sight to it, with half-size r d / sqrt(d^2 - r^2): the radius of the
// silhouette cone there, so the quad covers the exact perspective outline.
const char* const sphere_quad_vertex = SPHERE_VERTEX_PROLOGUE R"(
const vec2 corners[4] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(-1, 1), vec2(1, 1));
void main() {
  centre = (camera_from_vial * vec4(centre_vial, 1)).xyz;
  sphere_radius = radius;
  emit();
  float d = length(centre);
  if (d <= radius * 1.0001) {  // camera inside the sphere: not drawn
    gl_Position = vec4(2, 2, 2, 1);
    return;
  }
  vec3 sight = centre / d;
  vec3 u = normalize(cross(sight, abs(sight.y) < 0.9 ? vec3(0, 1, 0) : vec3(1, 0, 0)));
  vec3 v = cross(u, sight);
  float half_size = radius * d / sqrt(d * d - radius * radius);
  vec2 corner = corners[gl_VertexID];
  gl_Position = clip_from_camera * vec4(centre + half_size * (corner.x * u + corner.y * v), 1);
}
)";

// One point sprite per sphere, centred on the projected centre. Its half-size
// bounds the outline: a sphere at depth z lies within |x| + r over z - r.
const char* const sphere_point_vertex = SPHERE_VERTEX_PROLOGUE R"(
void main() {
  centre = (camera_from_vial * vec4(centre_vial, 1)).xyz;
  sphere_radius = radius;
  emit();
  float depth = -centre.z;
  if (depth <= radius * 1.0001) {  // touches the eye plane: not drawn
    gl_Position = vec4(2, 2, 2, 1);
    gl_PointSize = 1.0;
    return;
  }
  float focal_px = 0.5 * viewport_px.x * clip_from_camera[0][0];
  vec2 off_axis = abs(centre.xy);
  vec2 half_extent = (off_axis + radius) / (depth - radius) - off_axis / depth;
  gl_PointSize = 2.0 * focal_px * max(half_extent.x, half_extent.y) + 1.0;
  gl_Position = clip_from_camera * vec4(centre, 1);
}
)";

// Grains a few pixels across or less: one plain point per grain, its side
// giving the disc's area (sqrt(pi)/2 of the diameter, at least a pixel), its
// depth the grain's nearest point, its signal the disc's mean, all in the
// vertex shader. Lambert on the camera's direction averages 2/3 over a
// sphere's disc; a key light at angle g from the line of sight averages
// (2 / 3 pi) (sin g + (pi - g) cos g). The side is whole pixels, at least
// one; a grain under a pixel covers only part of it, and its signal is
// scaled by that share.
const char* const sphere_plain_point_vertex = SPHERE_VERTEX_PROLOGUE KEY_LIGHT R"(
uniform float ambient;
uniform float diffuse;
flat out vec3 plain_signal;
void main() {
  centre = (camera_from_vial * vec4(centre_vial, 1)).xyz;
  sphere_radius = radius;
  emit();
  float depth = -centre.z;
  float distance = length(centre);
  if (depth <= radius * 1.0001) {  // touches the eye plane: not drawn
    gl_Position = vec4(2, 2, 2, 1);
    gl_PointSize = 1.0;
    return;
  }
  float focal_px = 0.5 * viewport_px.x * clip_from_camera[0][0];
  float side_px = 0.8862269 * 2.0 * focal_px * radius / depth;
  float size = max(1.0, floor(side_px + 0.5));
  gl_PointSize = size;
  float coverage = min(side_px * side_px, 1.0);
  float cos_key = dot(key_light, -centre / distance);
  float g = acos(clamp(cos_key, -1.0, 1.0));
  float key = 0.2122066 * (sin(g) + (3.1415927 - g) * cos_key);
  plain_signal = coverage * min(emitted + ambient * 0.6666667 + diffuse * key, vec3(1.0));
  gl_Position = clip_from_camera * vec4(centre * (1.0 - radius / distance), 1);
}
)";

const char* const plain_point_fragment = R"(#version 450 core
flat in vec3 plain_signal;
out vec4 signal;
void main() {
  signal = vec4(plain_signal, 1.0);
}
)";

// A PointSplat's signal and depth, where a grain is (depth below 1).
const char* const splat_fragment = R"(#version 450 core
uniform sampler2D splat_signal;
uniform sampler2D splat_depth;
out vec4 signal;
void main() {
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(splat_depth, pixel, 0).r;
  if (depth >= 1.0) discard;
  gl_FragDepth = depth;
  signal = texelFetch(splat_signal, pixel, 0);
}
)";

// Ray from the eye through the fragment's pixel; the nearer intersection
// gives depth and the normal. The discriminant is r^2 - |c - (c.dir) dir|^2,
// not (c.dir)^2 - |c|^2 + r^2, which cancels catastrophically in float for
// sub-millimetre grains seen from decimetres away.
const char* const sphere_fragment = "#version 450 core\n" KEY_LIGHT R"(
flat in vec3 centre;
flat in float sphere_radius;
flat in vec3 emitted;
uniform mat4 clip_from_camera;
uniform vec2 viewport_px;
uniform float ambient;
uniform float diffuse;
out vec4 signal;
void main() {
  vec2 ndc = gl_FragCoord.xy / viewport_px * 2.0 - 1.0;
  vec3 dir = normalize(vec3(ndc.x / clip_from_camera[0][0], ndc.y / clip_from_camera[1][1], -1.0));
  float along = dot(centre, dir);
  vec3 off_axis = centre - along * dir;
  float discriminant = sphere_radius * sphere_radius - dot(off_axis, off_axis);
  if (discriminant < 0.0) discard;
  vec3 hit = (along - sqrt(discriminant)) * dir;
  // Window depth of the hit: the projection's z row over its w = -z.
  gl_FragDepth = 0.5 - 0.5 * (clip_from_camera[2][2] * hit.z + clip_from_camera[3][2]) / hit.z;
  // Ambient light from the camera's direction, Lambert: 1 where face-on; and the key light,
  // Lambert on the normal.
  vec3 normal = (hit - centre) / sphere_radius;
  float lambert = max(dot(normal, -dir), 0.0);
  float key = max(dot(normal, key_light), 0.0);
  signal = vec4(min(emitted + ambient * lambert + diffuse * key, vec3(1.0)), 1.0);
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

#undef SPHERE_VERTEX_PROLOGUE
#undef KEY_LIGHT
