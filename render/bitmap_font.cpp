#include "bitmap_font.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace millfire::render {

namespace {

struct Glyph {
  char character;
  std::array<std::uint8_t, kGlyphHeight> rows;  // bit 4 = leftmost column
};

constexpr std::array<Glyph, 19> kGlyphs = {{
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}}, {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}}, {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}}, {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}},
}};

const Glyph* find_glyph(char c) {
  for (const Glyph& glyph : kGlyphs)
    if (glyph.character == c) return &glyph;
  return nullptr;
}

void fill_rectangle(Image& image, int x0, int y0, int x1, int y1, std::uint8_t value) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  if (x0 >= x1) return;
  for (int y = y0; y < y1; ++y)
    std::fill(image.row(y) + x0 * image.channels, image.row(y) + x1 * image.channels, value);
}

}  // namespace

void draw_text(Image& image, int x, int y, const std::string& text, int scale, std::uint8_t value) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph* glyph = find_glyph(text[i]);
    if (glyph == nullptr) continue;
    const int left = x + static_cast<int>(i) * kGlyphAdvance * scale;
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int column = 0; column < kGlyphWidth; ++column)
        if (glyph->rows[row] & (0x10 >> column))
          fill_rectangle(image, left + column * scale, y + row * scale, left + (column + 1) * scale,
                         y + (row + 1) * scale, value);
  }
}

std::string format_time_stamp(double time_s, double fps) {
  const int decimals = std::clamp(static_cast<int>(std::ceil(std::log10(std::max(fps, 1.0)))) + 1, 1, 9);
  char text[64];
  std::snprintf(text, sizeof text, "t = %.*f s", decimals, time_s);
  return text;
}

void burn_time_stamp(Image& image, double time_s, double fps) {
  const std::string text = format_time_stamp(time_s, fps);
  const int scale = std::max(1, std::min(image.width, image.height) / 256);
  const int margin = scale;
  const int width = static_cast<int>(text.size()) * kGlyphAdvance * scale + margin;
  const int height = kGlyphHeight * scale + 2 * margin;
  fill_rectangle(image, 0, 0, width + margin, height, 0);
  draw_text(image, margin, margin, text, scale, 255);
}

}  // namespace millfire::render
