#include "render/png_test_support.hpp"

#include <png.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

namespace millfire::render::testing {

DecodedPng read_png(const std::filesystem::path& path) {
  png_image reader{};
  reader.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&reader, path.c_str()))
    throw std::runtime_error("cannot read " + path.string() + ": " + reader.message);
  DecodedPng decoded;
  decoded.width = static_cast<int>(reader.width);
  decoded.height = static_cast<int>(reader.height);
  decoded.bit_depth = (reader.format & PNG_FORMAT_FLAG_LINEAR) ? 16 : 8;
  decoded.channels = static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(reader.format));
  decoded.image.resize(decoded.width, decoded.height, decoded.channels);
  if (!png_image_finish_read(&reader, nullptr, decoded.image.pixels.data(), 0, nullptr))
    throw std::runtime_error("cannot decode " + path.string() + ": " + reader.message);
  return decoded;
}

}  // namespace millfire::render::testing
