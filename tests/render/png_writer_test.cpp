#include "render/png_writer.hpp"

#include <gtest/gtest.h>

#include <random>

#include "render/png_test_support.hpp"

namespace millfire::render::testing {
namespace {

std::filesystem::path scratch_folder() {
  const auto folder = std::filesystem::temp_directory_path() /
                      ("millfire_render_png_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(folder);
  return folder;
}

Image noise_image(int width, int height, int channels, unsigned seed) {
  Image image;
  image.resize(width, height, channels);
  std::mt19937 random(seed);
  for (auto& value : image.pixels) value = static_cast<std::uint8_t>(random() & 0xFF);
  return image;
}

TEST(PngWriter, RoundTripsSizeBitDepthAndPixels) {
  const auto folder = scratch_folder();
  for (int channels : {1, 3}) {
    const Image written = noise_image(37, 23, channels, 7u + static_cast<unsigned>(channels));
    const auto path = folder / ("noise_" + std::to_string(channels) + ".png");
    write_png_atomically(path, written);
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".partial"));
    const DecodedPng read = read_png(path);
    EXPECT_EQ(read.width, 37);
    EXPECT_EQ(read.height, 23);
    EXPECT_EQ(read.bit_depth, 8);
    EXPECT_EQ(read.channels, channels);
    EXPECT_EQ(read.image.pixels, written.pixels) << channels << " channel(s)";
  }
  std::filesystem::remove_all(folder);
}

TEST(PngWriter, UnwritablePathThrowsOneLine) {
  const Image image = noise_image(4, 4, 1, 1);
  try {
    write_png_atomically("/nonexistent-folder/frame.png", image);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("/nonexistent-folder/frame.png.partial"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace millfire::render::testing
