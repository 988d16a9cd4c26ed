#include <gtest/gtest.h>

#include "render/bitmap_font.hpp"

namespace millfire::render::testing {
namespace {

Image stamped(double time_s, int width = 512, int height = 256) {
  Image image;
  image.resize(width, height, 1);
  burn_time_stamp(image, time_s, 1000);
  return image;
}

TEST(TimeStamp, TextHasEnoughDecimalsForTheFrameRate) {
  EXPECT_EQ(format_time_stamp(1.0123, 1000), "t = 1.0123 s");
  EXPECT_EQ(format_time_stamp(0.000125, 8000), "t = 0.00013 s");
  EXPECT_NE(format_time_stamp(0.001, 1000), format_time_stamp(0.002, 1000));
}

TEST(TimeStamp, PixelsChangeWithTimeInTheTopLeftCorner) {
  const Image early = stamped(1.0123), late = stamped(1.0124);
  EXPECT_NE(early.pixels, late.pixels);
  long lit = 0, lit_outside_corner = 0;
  for (int y = 0; y < early.height; ++y)
    for (int x = 0; x < early.width; ++x) {
      if (early.at(x, y) != 255) continue;
      ++lit;
      if (x > early.width / 2 || y > 40) ++lit_outside_corner;
    }
  EXPECT_GT(lit, 50);
  EXPECT_EQ(lit_outside_corner, 0);
}

TEST(TimeStamp, DrawsOnColourFramesAndClipsOnTinyOnes) {
  Image colour;
  colour.resize(300, 300, 3);
  burn_time_stamp(colour, 0.5, 1000);
  EXPECT_EQ(colour.at(1 + 0, 1 + 1, 0), 0);  // inside the black box
  long white = 0;
  for (auto value : colour.pixels) white += value == 255;
  EXPECT_GT(white, 50);
  const Image tiny = stamped(0.5, 8, 4);  // must not write out of bounds
  EXPECT_EQ(tiny.pixels.size(), 32u);
}

}  // namespace
}  // namespace millfire::render::testing
