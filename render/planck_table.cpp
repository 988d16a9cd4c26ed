#include "planck_table.hpp"

#include <algorithm>
#include <cmath>

namespace millfire::render {

namespace {

constexpr double kPlanck = 6.62607015e-34;    // J s
constexpr double kLightSpeed = 2.99792458e8;  // m/s
constexpr double kBoltzmann = 1.380649e-23;   // J/K
constexpr double kFirstWavelengthNm = 400;
constexpr double kLastWavelengthNm = 1000;
constexpr double kWavelengthStepNm = 1;

// Relative QE at 400, 450, ... 1000 nm.
constexpr std::array<double, 13> kSiliconQe = {0.30, 0.40, 0.48, 0.53, 0.55, 0.54, 0.50,
                                               0.45, 0.38, 0.30, 0.21, 0.12, 0.05};

// Photon spectral radiance per unit wavelength, up to a constant: the sensor
// counts photons, so this (not the energy radiance) is what QE multiplies.
double planck_photon_radiance(double wavelength_m, double temperature_k) {
  if (temperature_k <= 0) return 0;
  const double x = kPlanck * kLightSpeed / (wavelength_m * kBoltzmann * temperature_k);
  if (x > 700) return 0;
  return 1.0 / (std::pow(wavelength_m, 4) * std::expm1(x));
}

double gaussian(double x, double centre, double sigma) {
  const double u = (x - centre) / sigma;
  return std::exp(-0.5 * u * u);
}

}  // namespace

double silicon_quantum_efficiency(double wavelength_nm) {
  if (wavelength_nm < kFirstWavelengthNm || wavelength_nm > kLastWavelengthNm) return 0;
  const double position = (wavelength_nm - kFirstWavelengthNm) / 50.0;
  const int i = std::min(static_cast<int>(position), static_cast<int>(kSiliconQe.size()) - 2);
  const double f = position - i;
  return kSiliconQe[i] * (1 - f) + kSiliconQe[i + 1] * f;
}

double bayer_filter_transmission(int channel, double wavelength_nm) {
  constexpr double kIrCutNm = 700;
  if (wavelength_nm > kIrCutNm) return 0;
  switch (channel) {
    case 0:
      return gaussian(wavelength_nm, 610, 40);
    case 1:
      return gaussian(wavelength_nm, 540, 40);
    default:
      return gaussian(wavelength_nm, 460, 35);
  }
}

SensorEmissionTable::SensorEmissionTable() : texels_(kEntries * 4, 0.0f) {
  const int samples = static_cast<int>((kLastWavelengthNm - kFirstWavelengthNm) / kWavelengthStepNm) + 1;
  std::vector<double> wavelength_m(samples);
  std::vector<std::array<double, 4>> response(samples);
  for (int s = 0; s < samples; ++s) {
    const double nm = kFirstWavelengthNm + s * kWavelengthStepNm;
    const double qe = silicon_quantum_efficiency(nm);
    wavelength_m[s] = nm * 1e-9;
    response[s] = {qe * bayer_filter_transmission(0, nm), qe * bayer_filter_transmission(1, nm),
                   qe * bayer_filter_transmission(2, nm), qe};
  }
  auto signal = [&](double temperature_k) {
    std::array<double, 4> sum = {0, 0, 0, 0};
    for (int s = 0; s < samples; ++s) {
      const double weight = (s == 0 || s == samples - 1) ? 0.5 : 1.0;  // trapezoid rule
      const double radiance = weight * planck_photon_radiance(wavelength_m[s], temperature_k);
      for (int c = 0; c < 4; ++c) sum[c] += radiance * response[s][c];
    }
    return sum;
  };
  const std::array<double, 4> reference = signal(kReferenceTemperatureK);
  const double step = (kMaxTemperatureK - kMinTemperatureK) / (kEntries - 1);
  for (int i = 0; i < kEntries; ++i) {
    const std::array<double, 4> value = signal(kMinTemperatureK + i * step);
    for (int c = 0; c < 4; ++c) texels_[i * 4 + c] = static_cast<float>(value[c] / reference[c]);
  }
}

double SensorEmissionTable::interpolate(int component, double temperature_k) const {
  const double step = (kMaxTemperatureK - kMinTemperatureK) / (kEntries - 1);
  const double position = std::clamp((temperature_k - kMinTemperatureK) / step, 0.0, double(kEntries - 1));
  const int i = std::min(static_cast<int>(position), kEntries - 2);
  const double f = position - i;
  const auto at = [&](int entry) { return double(texels_[entry * 4 + component]); };
  return at(i) * (1 - f) + at(i + 1) * f;
}

double SensorEmissionTable::monochrome(double temperature_k) const { return interpolate(3, temperature_k); }

std::array<double, 3> SensorEmissionTable::rgb(double temperature_k) const {
  return {interpolate(0, temperature_k), interpolate(1, temperature_k), interpolate(2, temperature_k)};
}

}  // namespace millfire::render
