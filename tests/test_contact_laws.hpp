#pragma once
// Contact laws the kernel tests share: Hertz's law with a different E* per pair type, and
// Hertz-Mindlin with friction, soft enough for short tests.
#include "engine/contact_calibration.hpp"

namespace millfire::test {

// E* per pair type (Pa), all different, so that a pair type using another's law fails.
inline constexpr double hertz_moduli[] = {2e9, 3e8, 5e8, 1e8, 1e9};

inline ContactLaws hertz_laws(double restitution, bool clamp = false) {
  ContactParams p;
  for (int t = 0; t < 5; ++t) {
    p.pair[t].form = PairForm::hertz;
    p.pair[t].restitution = restitution;
    p.pair[t].effective_modulus = hertz_moduli[t];
  }
  p.clamp_attraction = clamp;
  return contact_laws_from(p);
}

// Hertz-Mindlin on every pair type (E* = 1e8, G* = 4e7 Pa) with friction mu.
inline ContactParams hertz_mindlin_params(double restitution, double mu) {
  ContactParams p;
  for (PairParams& q : p.pair) {
    q.form = PairForm::hertz;
    q.restitution = restitution;
    q.effective_modulus = 1e8;
    q.effective_shear_modulus = 4e7;
    q.friction = mu;
  }
  return p;
}
inline ContactLaws hertz_mindlin_laws(double restitution, double mu) {
  return contact_laws_from(hertz_mindlin_params(restitution, mu));
}

}  // namespace millfire::test
