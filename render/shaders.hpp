// GLSL 4.50 sources of the passes.
#pragma once

namespace millfire::render::shaders {

// Sphere impostors, ray-cast per fragment: instanced quads (any size) or
// point sprites (one vertex per sphere, at most 255 px across on llvmpipe).
extern const char* const sphere_quad_vertex;
extern const char* const sphere_point_vertex;
extern const char* const sphere_fragment;
// Grains a few pixels across: plain points shaded per grain, no ray cast.
extern const char* const sphere_plain_point_vertex;
extern const char* const plain_point_fragment;
// A PointSplat's image (CPU plain points), drawn full screen with its depth.
extern const char* const splat_fragment;
// Vial outline lines, blended.
extern const char* const vial_vertex;
extern const char* const vial_fragment;
// Full-screen triangle scaling a texture by a weight (exposure accumulation).
extern const char* const fullscreen_vertex;
extern const char* const weighted_copy_fragment;

}  // namespace millfire::render::shaders
