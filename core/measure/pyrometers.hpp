#pragma once
// Fig. 1: the paper's two infrared thermometers (Land System 4 Fibroptic, ranges
// 873-1873 K and 1273-2873 K) watching the moving vial. Each is a fixed spot in the lab
// (given in the vial frame of the mean pose): a straight cylinder of `spot_radius` along
// `view_direction` through `spot_centre` (a fibre optic's collimated field of view; the
// quartz is taken as transparent). The vial moves under the spot, so the grains it sees,
// and the reading, oscillate with the vial.
//
// Radiance model: every grain whose centre lies in the cylinder is a grey body of
// emissivity e and projected area pi a^2 at its own temperature (optically thin: no
// grain hides another). The signal at wavelength l is S(l) = sum_i e pi a_i^2 B(l, T_i),
// B = Planck's spectral radiance.
//   ratio (default): two-colour pyrometry, T solves B(l1, T) / B(l2, T) = S(l1) / S(l2).
//     Exact for grains at one temperature (e and the fill of the spot cancel); for a
//     mixture it reads between the coldest and hottest seen grain, weighted to the hottest.
//     It needs a signal S(l2) of at least min_fill * pi r_spot^2 * e * B(l2, T_min).
//   single: one-colour brightness temperature at l1 of the radiance S(l1) / max(A_spot,
//     sum of grain areas): exact only when the grains fill the spot; a partly filled spot
//     reads low (that is what a one-colour instrument does).
// A reading outside [min_temperature, max_temperature] is no reading (NaN), as the
// instrument's output is clipped to its range.
#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

#include "measure/run_observer.hpp"
#include "measure/stroke_axis.hpp"

namespace millfire {

enum class PyrometerModel { ratio, single };

struct PyrometerSpec {
  std::string name;
  double min_temperature = 873, max_temperature = 1873;        // K
  Eigen::Vector3d spot_centre = Eigen::Vector3d::Zero();       // m, mean vial frame
  Eigen::Vector3d view_direction = Eigen::Vector3d(0, 0, -1);  // mean vial frame: from above
  double spot_radius = 5e-3;                                   // m (assumed: the paper gives no spot size)
  PyrometerModel model = PyrometerModel::ratio;
  double wavelength_1 = 0.90e-6, wavelength_2 = 1.05e-6;  // m (assumed: a Si two-colour pair)
  double emissivity = 0.8;                                // grey body (cancels in ratio mode)
  double min_fill = 0.01;  // ratio: least signal, as a fraction of a spot filled at T_min
};

// The colder pyrometer's lower end: a grain at or above it is one the instruments see glow.
inline constexpr double glowing_temperature_K = 873;
// The grains of `state` at or above glowing_temperature_K.
long glowing_grains(const HostState& state);

struct PyrometerParams {
  std::vector<PyrometerSpec> instruments{
      PyrometerSpec{"pyrometer_873_1873", glowing_temperature_K, 1873},
      PyrometerSpec{"pyrometer_1273_2873", 1273, 2873},
  };
  double interval = 1e-4;  // s between readings
  double start_time = -1;  // s; < 0: reaction.ignition_start_time_s (nothing glows before)
};

// Planck's spectral radiance, W / (m^2 sr m).
double planck_radiance(double wavelength, double temperature);
// T with B(l1, T) / B(l2, T) = ratio (l1 < l2); NaN if none in (100 K, 20000 K).
double ratio_temperature(double ratio, double wavelength_1, double wavelength_2);
// T with B(l, T) = radiance; NaN for radiance <= 0.
double brightness_temperature(double radiance, double wavelength);

struct PyrometerReading {
  double temperature = NAN;  // K; NaN: no reading (out of range or too little signal)
  int hot_grains = 0;        // grains in the spot at or above the range's lower end
  double fill = 0;           // their projected area / spot area
};

class Pyrometer {
 public:
  Pyrometer(const PyrometerSpec& spec, const StrokeAxis& stroke);
  PyrometerReading read(const HostState& state, const RigidKinematics& vial) const;
  const PyrometerSpec& spec() const { return spec_; }

 private:
  PyrometerSpec spec_;
  Eigen::Vector3d centre_, direction_;  // lab
};

class Pyrometers final : public RowsOnATimeGrid {
 public:
  Pyrometers(const PyrometerParams& params, const StrokeAxis& stroke);
  void observe(const HostState& state, const RigidKinematics& vial) override;
  void finish(const std::filesystem::path& run_dir) override;  // pyrometers.csv

 private:
  PyrometerParams params_;
  StrokeAxis stroke_;
  std::vector<Pyrometer> instruments_;
};

}  // namespace millfire
