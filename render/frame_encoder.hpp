// A worker thread that encodes finished frames (PNG, and the movie pipe) while
// the render thread goes on with the next frame. Frame images are pooled: no
// allocation per frame once the pool has warmed up.
#pragma once

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "image.hpp"
#include "movie_writer.hpp"

namespace millfire::render {

class FrameEncoder {
 public:
  // images_in_flight: frames rendered ahead of the encoder before the render
  // thread waits (bounds memory at images_in_flight frames).
  explicit FrameEncoder(std::size_t images_in_flight);
  ~FrameEncoder();  // encodes what is queued, then stops
  FrameEncoder(const FrameEncoder&) = delete;
  FrameEncoder& operator=(const FrameEncoder&) = delete;

  // A free image from the pool (waits while all are queued).
  Image take_image();
  // Queues the frame for png_path and, when movie is set, the movie.
  void submit(Image image, std::filesystem::path png_path, MovieWriter* movie);
  // Waits until every queued frame is written. Throws std::runtime_error if
  // writing any frame failed (also thrown by the next take_image/submit).
  void drain();

  double png_seconds() const;    // worker time spent encoding and writing PNGs
  double movie_seconds() const;  // worker time spent piping frames to ffmpeg

 private:
  struct Job {
    Image image;
    std::filesystem::path png_path;
    MovieWriter* movie = nullptr;
  };
  void run();
  void throw_if_failed() const;  // with mutex_ held

  mutable std::mutex mutex_;
  std::condition_variable job_ready_, image_free_, idle_;
  std::deque<Job> jobs_;
  std::vector<Image> free_images_;
  std::size_t images_out_ = 0, images_in_flight_;
  bool busy_ = false, stopping_ = false;
  std::string failure_;
  double png_seconds_ = 0, movie_seconds_ = 0;
  std::thread worker_;
};

}  // namespace millfire::render
