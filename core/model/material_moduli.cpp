#include "model/material_moduli.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "model/config_text.hpp"

namespace millfire {
namespace {

using config_text::fail;

MaterialPairModuli moduli_of(const Material& a, const Material& b) {
  auto shear = [](const Material& m) { return m.youngs_modulus / (2 * (1 + m.poisson_ratio)); };
  MaterialPairModuli out;
  out.effective_modulus = 1 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                               (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  out.effective_shear_modulus = 1 / ((2 - a.poisson_ratio) / shear(a) + (2 - b.poisson_ratio) / shear(b));
  return out;
}

}  // namespace

void resolve_hertz_moduli(RunConfig& c) {
  auto material = [&](const std::string& key, const std::string& name) -> const Material& {
    const auto it = c.materials.find(name);
    if (it != c.materials.end()) return it->second;
    std::string list;
    for (const auto& [known, m] : c.materials) list += (list.empty() ? "" : ", ") + known;
    fail(
        fmt::format("{} = \"{}\": unknown material; use one of {}, or add [materials.{}] with youngs_modulus_GPa "
                    "and poisson_ratio",
                    key, name, list, name));
  };
  const Material& vial = material("vial.material", c.vial.material);
  const Material& powder = material("powder.material", c.powder.material);
  const BallParams first_ball = c.balls.empty() ? BallParams{} : c.balls[0];
  for (size_t i = 0; i < c.balls.size(); ++i) material(fmt::format("ball[{}].material", i), c.balls[i].material);
  const Material& ball = material("ball[0].material", first_ball.material);
  bool hertz_ball_pair = false;
  for (int t = 0; t < pair_type_count; ++t) {
    PairParams& p = c.contact.pair[t];
    if (p.form != PairForm::hertz) continue;
    hertz_ball_pair |= has_ball(pair_type_at(t));
    const Material* body[pair_type_count][2] = {
        {&ball, &vial}, {&powder, &vial}, {&ball, &powder}, {&powder, &powder}, {&ball, &ball}};
    const MaterialPairModuli m = moduli_of(*body[t][0], *body[t][1]);
    p.effective_modulus = m.effective_modulus;
    p.effective_shear_modulus = m.effective_shear_modulus;
  }
  // The balls' materials in the order they first appear, ball[0]'s first.
  std::vector<std::string> names;
  std::vector<int> of_ball;
  for (const BallParams& b : c.balls) {
    const auto at = std::find(names.begin(), names.end(), b.material);
    of_ball.push_back(static_cast<int>(at - names.begin()));
    if (at == names.end()) names.push_back(b.material);
  }
  BallMaterials& balls = c.contact.ball_materials;
  balls = BallMaterials{};
  // Only Hertz's law tells the balls' materials apart.
  if (!hertz_ball_pair) return;
  if (names.size() > BallMaterials::max_materials)
    fail(
        fmt::format("ball[{}].material = \"{}\": Hertz's law takes at most {} materials among the balls (they have "
                    "{}); give some balls the same material",
                    std::find(of_ball.begin(), of_ball.end(), BallMaterials::max_materials) - of_ball.begin(),
                    names[BallMaterials::max_materials], BallMaterials::max_materials, names.size()));
  if (names.size() > 1 && c.balls.size() > BallMaterials::max_balls)
    fail(
        fmt::format("ball: Hertz's law with balls of {} materials takes at most {} balls (there are {}); give every "
                    "ball one material, or use fewer balls",
                    names.size(), BallMaterials::max_balls, c.balls.size()));
  balls.of_ball = of_ball;
  for (const std::string& name : names) {
    const Material& m = c.materials.at(name);
    balls.with_vial.push_back(moduli_of(m, vial));
    balls.with_powder.push_back(moduli_of(m, powder));
    balls.with_ball.emplace_back();
    for (const std::string& other : names) balls.with_ball.back().push_back(moduli_of(m, c.materials.at(other)));
  }
}

}  // namespace millfire
