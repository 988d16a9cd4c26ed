#include "png_writer.hpp"

#include <fcntl.h>
#include <png.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>

namespace millfire::render {

namespace {

// Camera frames are mostly black with small bright discs: run-length deflate
// without PNG filtering was the fastest of the settings measured and gave the
// smallest files too (docs/rendering.md); about 4x faster than the defaults.
constexpr int kZlibLevel = 1;
constexpr int kZlibStrategy = Z_RLE;
constexpr int kPngFilters = PNG_FILTER_NONE;

// libpng reports errors by longjmp; the encoder keeps only plain locals
// between setjmp and the calls that may jump.
struct PngError {
  char message[256] = "unknown libpng error";
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof error->message, "%s", message);
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

bool encode(std::FILE* file, const Image& image, PngError& error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, on_png_error, on_png_warning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, kZlibLevel);
  png_set_compression_strategy(png, kZlibStrategy);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, kPngFilters);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               image.channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) png_write_row(png, image.row(y));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png_atomically(const std::filesystem::path& path, const Image& image) {
  if (image.channels != 1 && image.channels != 3)
    throw std::runtime_error("PNG writer: images must have 1 or 3 channels, not " + std::to_string(image.channels));
  const std::filesystem::path partial = path.string() + ".partial";
  // Made anew: a link standing at the .partial's name is removed, never written through.
  ::unlink(partial.c_str());
  const int fd = ::open(partial.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  std::FILE* file = fd < 0 ? nullptr : ::fdopen(fd, "wb");
  if (file == nullptr) {
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot write " + partial.string() + ": " + std::strerror(errno));
  }
  PngError png_error;
  const bool encoded = encode(file, image, png_error);
  const bool closed = std::fclose(file) == 0;
  if (!encoded || !closed) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw std::runtime_error("cannot write PNG " + partial.string() + ": " +
                             (encoded ? std::string(std::strerror(errno)) : std::string(png_error.message)));
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error)
    throw std::runtime_error("cannot rename " + partial.string() + " to " + path.string() + ": " + error.message());
}

Image read_png(const std::filesystem::path& path) {
  png_image header;
  std::memset(&header, 0, sizeof header);
  header.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&header, path.c_str()))
    throw std::runtime_error(path.string() + ": cannot read the PNG (" + header.message + ")");
  const bool colour = (header.format & PNG_FORMAT_FLAG_COLOR) != 0;
  header.format = colour ? PNG_FORMAT_RGB : PNG_FORMAT_GRAY;
  Image image;
  image.resize(static_cast<int>(header.width), static_cast<int>(header.height), colour ? 3 : 1);
  if (!png_image_finish_read(&header, nullptr, image.pixels.data(), 0, nullptr)) {
    png_image_free(&header);
    throw std::runtime_error(path.string() + ": cannot read the PNG (" + header.message + ")");
  }
  return image;
}

}  // namespace millfire::render
