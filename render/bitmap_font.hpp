// A 5x7 bitmap font for burning the time stamp into frames on the CPU.
#pragma once

#include <string>

#include "image.hpp"

namespace millfire::render {

constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6;

// Draws text (digits, '.', '=', '-', '+', ' ', 'e', 's', 't', 'm') with its top-left
// corner at (x, y), each font pixel a scale x scale block; clips at the image edge.
void draw_text(Image& image, int x, int y, const std::string& text, int scale, std::uint8_t value);

// "t = 0.0123 s" with enough decimals to tell consecutive frames at fps apart.
std::string format_time_stamp(double time_s, double fps);

// The time stamp, white on a black box, in the top-left corner.
void burn_time_stamp(Image& image, double time_s, double fps);

}  // namespace millfire::render
