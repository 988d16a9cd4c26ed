#pragma once
// The five kinds of contact (docs/model.md section 4), as the kernels index their laws and
// the config names its [contact.*] tables: a plain enum, so that host code needs no Kokkos
// header to use it.
namespace millfire {

enum class PairType : int { ball_vial = 0, particle_vial, ball_particle, particle_particle, ball_ball, count };

inline constexpr int pair_type_count = static_cast<int>(PairType::count);

// The config's name of each pair type, in PairType's order.
inline constexpr const char* pair_names[pair_type_count] = {"ball_vial", "particle_vial", "ball_particle",
                                                            "particle_particle", "ball_ball"};

inline constexpr PairType pair_type_at(int index) { return static_cast<PairType>(index); }
inline constexpr const char* pair_name(PairType t) { return pair_names[static_cast<int>(t)]; }
// Whether one of the pair's bodies is a ball (ball_vial, ball_particle, ball_ball).
inline constexpr bool has_ball(PairType t) {
  return t == PairType::ball_vial || t == PairType::ball_particle || t == PairType::ball_ball;
}

}  // namespace millfire
