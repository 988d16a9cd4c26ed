// Pipes raw 8-bit frames into an ffmpeg child process that encodes an H.264
// MP4 (libx264, yuv420p) at "<path minus .mp4>.partial.mp4"; close() renames
// it to path once ffmpeg has exited cleanly.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string>

#include "image.hpp"

namespace millfire::render {

// High-speed footage is watched slowed down: a 1000 fps recording plays at
// this rate, 40x slower than real time.
constexpr int kMoviePlaybackFps = 25;

bool ffmpeg_on_path();

class MovieWriter {
 public:
  // Starts ffmpeg. Throws std::runtime_error when it cannot be started.
  MovieWriter(std::filesystem::path path, int width, int height, int channels);
  ~MovieWriter();  // abandons the movie if close() was not called
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;

  // Returns false (and stops writing) once ffmpeg has gone away.
  bool write(const Image& frame);
  // Ends the stream, waits for ffmpeg; true when the MP4 is in place.
  bool close();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, partial_path_;
  int width_, height_, channels_;
  int pipe_fd_ = -1;
  pid_t child_ = -1;
  bool broken_ = false;
};

}  // namespace millfire::render
