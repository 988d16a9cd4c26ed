#include <gtest/gtest.h>

#include <algorithm>
#include <utility>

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

// A frame of one grey level with the stamp burnt in.
Image stamped_on_grey(double time_s, int width, int height, int channels = 1) {
  Image image;
  image.resize(width, height, channels);
  std::fill(image.pixels.begin(), image.pixels.end(), 90);
  burn_time_stamp(image, time_s, 1000);
  return image;
}

TEST(TimeStamp, DrawsTheSameStampOnEveryChannelOfAColourFrame) {
  const Image colour = stamped_on_grey(0.5, 300, 300, 3), grey = stamped_on_grey(0.5, 300, 300);
  ASSERT_EQ(colour.channels, 3);
  EXPECT_EQ(colour.at(1 + 0, 1 + 1, 0), 0);  // inside the black box, beside the 't'
  long white = 0, changed = 0;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 300; ++x) {
      white += grey.at(x, y) == 255;
      changed += grey.at(x, y) != 90;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(colour.at(x, y, c), grey.at(x, y)) << x << "," << y << " channel " << c;
    }
  EXPECT_GT(white, 50);
  EXPECT_EQ(changed, 74 * 9) << "the box: 12 glyphs of 6 px + 2 px margin, 7 px + 2 px margin";
}

// Frames narrower or lower than the stamp's box get its top-left corner, clipped at their
// edges: each holds exactly the corner of the stamp on a large frame of the same scale (1
// below 512 px), with no glyph pixel wrapped into the next row or lost.
TEST(TimeStamp, ClipsAtTheEdgesOfSmallFrames) {
  const Image large = stamped_on_grey(0.5, 300, 300);
  for (const auto& [width, height] : {std::pair{8, 4}, std::pair{300, 5}, std::pair{40, 300}, std::pair{1, 1}}) {
    const Image small = stamped_on_grey(0.5, width, height);
    ASSERT_EQ(small.pixels.size(), static_cast<size_t>(width) * height);
    long mismatched = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) mismatched += small.at(x, y) != large.at(x, y);
    EXPECT_EQ(mismatched, 0) << width << "x" << height;
  }
  // The 8x4 corner: the box, and the top of the 't' at columns 1-3.
  const Image tiny = stamped_on_grey(0.5, 8, 4);
  long white = 0, black = 0;
  for (auto value : tiny.pixels) {
    white += value == 255;
    black += value == 0;
  }
  EXPECT_EQ(white, 5);
  EXPECT_EQ(black, 32 - 5);
}

}  // namespace
}  // namespace millfire::render::testing
