// Writes 8-bit grey or RGB PNGs with libpng, tuned for speed over size.
#pragma once

#include <filesystem>

#include "image.hpp"

namespace millfire::render {

// Writes to "<path>.partial" and renames it to path, so a reader never sees a
// half-written frame. Throws std::runtime_error (one line) on failure.
void write_png_atomically(const std::filesystem::path& path, const Image& image);

// Reads an 8-bit grey or RGB PNG as written above (a resumed run's earlier frames, for its
// movie). Throws std::runtime_error (one line) on failure.
Image read_png(const std::filesystem::path& path);

}  // namespace millfire::render
