// Reads a PNG back with libpng, independently of the writer under test.
#pragma once

#include <filesystem>

#include "render/image.hpp"

namespace millfire::render::testing {

struct DecodedPng {
  int width = 0, height = 0, bit_depth = 0, channels = 0;
  Image image;
};

// Throws std::runtime_error when the file is not a readable PNG.
DecodedPng read_png(const std::filesystem::path& path);

}  // namespace millfire::render::testing
