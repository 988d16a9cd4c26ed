#include "model/initial_placement.hpp"

#include <fmt/format.h>

#include <cmath>
#include <random>
#include <unordered_map>

#include "model/config.hpp"
#include "model/grain_sizes.hpp"

namespace millfire {
namespace {

struct Sphere {
  std::array<double, 3> r;
  double a;
};

// Host hash grid of placed spheres, for the overlap test of each candidate.
class OccupancyGrid {
 public:
  explicit OccupancyGrid(double cell) : cell_(cell) {}
  void add(const Sphere& s) {
    if (2 * s.a > cell_ * (1 + 1e-9))
      big_.push_back(s);  // larger than a cell: checked directly
    else
      cells_[key(s.r)].push_back(s);
  }
  bool overlaps(const Sphere& s) const {
    for (const Sphere& b : big_)
      if (distance(b.r, s.r) < b.a + s.a) return true;
    const long ix = index(s.r[0]), iy = index(s.r[1]), iz = index(s.r[2]);
    for (long dz = -1; dz <= 1; ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          auto it = cells_.find(pack(ix + dx, iy + dy, iz + dz));
          if (it == cells_.end()) continue;
          for (const Sphere& o : it->second)
            if (distance(o.r, s.r) < o.a + s.a) return true;
        }
    return false;
  }

 private:
  static double distance(const std::array<double, 3>& p, const std::array<double, 3>& q) {
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
  }
  long index(double x) const { return static_cast<long>(std::floor(x / cell_)); }
  static long pack(long x, long y, long z) { return ((x + 4096) * 8192 + (y + 4096)) * 8192 + (z + 4096); }
  long key(const std::array<double, 3>& r) const { return pack(index(r[0]), index(r[1]), index(r[2])); }
  double cell_;
  std::unordered_map<long, std::vector<Sphere>> cells_;
  std::vector<Sphere> big_;
};

}  // namespace

Placement place_bodies(const RunConfig& c) {
  const double Rv = 0.5 * c.vial.diameter, Lh = 0.5 * c.vial.length;
  std::mt19937_64 rng(c.run.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  OccupancyGrid grid(std::max(grain_size_range(c.powder).largest, 1e-6));
  Placement out;
  auto random_spot = [&](double a) {
    for (;;) {  // uniform in the cylinder shrunk by a
      const double y = unit(rng) * (Rv - a), z = unit(rng) * (Rv - a);
      if (y * y + z * z <= (Rv - a) * (Rv - a)) return std::array<double, 3>{unit(rng) * (Lh - a), y, z};
    }
  };
  auto place = [&](double a, const char* what, size_t index) {
    constexpr int attempts = 100000;
    for (int k = 0; k < attempts; ++k) {
      Sphere s{random_spot(a), a};
      if (!grid.overlaps(s)) {
        grid.add(s);
        return s.r;
      }
    }
    throw ConfigError(
        fmt::format("config error: could not place {} {} without overlap after {} tries; "
                    "use fewer bodies or a larger vial",
                    what, index, attempts));
  };
  for (const auto& b : c.balls)  // balls given a position first
    if (b.placed) grid.add({{b.position[0], b.position[1], b.position[2]}, 0.5 * b.diameter});
  for (size_t i = 0; i < c.balls.size(); ++i) {
    const auto& b = c.balls[i];
    out.ball_position.push_back(b.placed ? std::array<double, 3>{b.position[0], b.position[1], b.position[2]}
                                         : place(0.5 * b.diameter, "ball", i));
  }
  out.powder_position.reserve(c.powder.count);
  for (double d : grain_diameters(c.powder, c.run.seed)) out.powder_radius.push_back(0.5 * d);  // largest first
  for (int i = 0; i < c.powder.count; ++i) out.powder_position.push_back(place(out.powder_radius[i], "grain", i));
  return out;
}

}  // namespace millfire
