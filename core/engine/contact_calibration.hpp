#pragma once
// From the config's per-pair-type parameters to the kernels' PairLaw (docs/model.md section 4):
//   beta = -ln e / sqrt(pi^2 + ln^2 e),  w0 = pi / (t_c sqrt(1 - beta^2)),
//   k_n = m* w0^2,  g_n = 2 beta m* w0      (m* = reduced mass; a wall has infinite mass)
// and back, for the unclamped oscillator. Hertz: (4/3) E* and 2 sqrt(5/6) |beta| sqrt(2 E*).
#include "kernels/contact_law.hpp"
#include "model/contact_durations.hpp"
#include "model/parameters.hpp"

namespace millfire {

PairLaw pair_law_from(const PairParams& p);
ContactLaws contact_laws_from(const ContactParams& p);

}  // namespace millfire
