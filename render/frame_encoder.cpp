#include "frame_encoder.hpp"

#include <chrono>
#include <stdexcept>

#include "png_writer.hpp"

namespace millfire::render {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

FrameEncoder::FrameEncoder(std::size_t images_in_flight)
    : images_in_flight_(images_in_flight > 0 ? images_in_flight : 1), worker_([this] { run(); }) {}

FrameEncoder::~FrameEncoder() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  job_ready_.notify_all();
  worker_.join();
}

void FrameEncoder::throw_if_failed() const {
  if (!failure_.empty()) throw std::runtime_error("millfire render: " + failure_);
}

Image FrameEncoder::take_image() {
  std::unique_lock<std::mutex> lock(mutex_);
  image_free_.wait(lock, [&] { return !failure_.empty() || !free_images_.empty() || images_out_ < images_in_flight_; });
  throw_if_failed();
  ++images_out_;
  if (free_images_.empty()) return Image{};
  Image image = std::move(free_images_.back());
  free_images_.pop_back();
  return image;
}

void FrameEncoder::submit(Image image, std::filesystem::path png_path, MovieWriter* movie) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    throw_if_failed();
    jobs_.push_back(Job{std::move(image), std::move(png_path), movie});
  }
  job_ready_.notify_one();
}

void FrameEncoder::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [&] { return jobs_.empty() && !busy_; });
  throw_if_failed();
}

double FrameEncoder::png_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return png_seconds_;
}

double FrameEncoder::movie_seconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return movie_seconds_;
}

void FrameEncoder::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    job_ready_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stopping, nothing left
    Job job = std::move(jobs_.front());
    jobs_.pop_front();
    busy_ = true;
    lock.unlock();

    std::string failure;
    double png_time = 0, movie_time = 0;
    try {
      auto start = std::chrono::steady_clock::now();
      write_png_atomically(job.png_path, job.image);
      png_time = seconds_since(start);
      if (job.movie != nullptr) {
        start = std::chrono::steady_clock::now();
        job.movie->write(job.image);  // a broken movie only loses the MP4, not the frames
        movie_time = seconds_since(start);
      }
    } catch (const std::exception& error) {
      failure = error.what();
    }

    lock.lock();
    png_seconds_ += png_time;
    movie_seconds_ += movie_time;
    if (!failure.empty() && failure_.empty()) failure_ = failure;
    free_images_.push_back(std::move(job.image));
    --images_out_;
    busy_ = false;
    image_free_.notify_one();
    if (jobs_.empty()) idle_.notify_all();
  }
}

}  // namespace millfire::render
