#pragma once
// Hertz's effective moduli of each pair type, from the materials its bodies name.
#include "model/parameters.hpp"

namespace millfire {

// E* and G* of every Hertz pair type, from the materials of its two bodies; with balls of
// several materials, those of each ball pair type per material (ContactParams::ball_materials).
// Throws ConfigError for a material the config does not know, or more ball materials than
// the kernels tell apart.
void resolve_hertz_moduli(RunConfig& c);

}  // namespace millfire
