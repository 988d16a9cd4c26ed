// What a silicon sensor sees of a glowing particle: Planck's photon radiance
// integrated over the sensor's quantum efficiency (400-1000 nm), tabulated
// against temperature and normalised to 1 at the paper's hottest measured
// temperature, so that gain = 1 saturates a 2183 K particle exactly.
#pragma once

#include <array>
#include <vector>

namespace millfire::render {

// Relative quantum efficiency of a front-illuminated silicon sensor without an
// IR-cut filter (typical CCD/CMOS datasheet shape), 0 outside 400-1000 nm.
double silicon_quantum_efficiency(double wavelength_nm);

// Relative transmission of the Bayer filters (index 0 red, 1 green, 2 blue)
// used by colour cameras, which carry an IR-cut filter at about 700 nm.
double bayer_filter_transmission(int channel, double wavelength_nm);

class SensorEmissionTable {
 public:
  static constexpr double kReferenceTemperatureK = 2183;  // paper: measured maximum
  static constexpr double kMinTemperatureK = 0;
  static constexpr double kMaxTemperatureK = 4094;
  static constexpr int kEntries = 2048;  // 2 K steps

  SensorEmissionTable();

  // Relative signal (1 at the reference temperature), linear between entries.
  double monochrome(double temperature_k) const;
  std::array<double, 3> rgb(double temperature_k) const;  // each channel 1 at the reference

  // kEntries texels of (red, green, blue, monochrome), for a GL_RGBA32F 1D texture.
  const std::vector<float>& texels() const { return texels_; }

 private:
  double interpolate(int component, double temperature_k) const;
  std::vector<float> texels_;
};

}  // namespace millfire::render
