// An 8-bit frame in host memory: rows top to bottom, channels interleaved
// (1 = monochrome, 3 = RGB), no row padding.
#pragma once

#include <cstdint>
#include <vector>

namespace millfire::render {

struct Image {
  int width = 0, height = 0, channels = 1;
  std::vector<std::uint8_t> pixels;

  void resize(int new_width, int new_height, int new_channels) {
    width = new_width;
    height = new_height;
    channels = new_channels;
    pixels.resize(static_cast<std::size_t>(width) * height * channels);
  }
  std::size_t row_bytes() const { return static_cast<std::size_t>(width) * channels; }
  std::uint8_t* row(int y) { return pixels.data() + row_bytes() * y; }
  const std::uint8_t* row(int y) const { return pixels.data() + row_bytes() * y; }
  std::uint8_t at(int x, int y, int channel = 0) const { return row(y)[x * channels + channel]; }
};

}  // namespace millfire::render
