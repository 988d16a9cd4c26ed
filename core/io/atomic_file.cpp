#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace millfire {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  partial_ = path_;
  partial_ += ".partial";
  file_ = std::fopen(partial_.c_str(), "wb");
  if (!file_) throw std::runtime_error(partial_.string() + ": cannot write (" + std::strerror(errno) + ")");
}

AtomicFile::AtomicFile(std::filesystem::path path, std::uintmax_t length) : path_(std::move(path)) {
  partial_ = path_;
  partial_ += ".partial";
  std::error_code ec;
  if (!std::filesystem::exists(partial_) && std::filesystem::exists(path_))
    std::filesystem::rename(path_, partial_);  // a run stopped by a signal closed its streams
  const std::uintmax_t found = std::filesystem::file_size(partial_, ec);
  if (ec || found < length)
    throw std::runtime_error(partial_.string() + ": missing or shorter than the checkpoint says; the run cannot go on");
  std::filesystem::resize_file(partial_, length);
  file_ = std::fopen(partial_.c_str(), "ab");
  if (!file_) throw std::runtime_error(partial_.string() + ": cannot write (" + std::strerror(errno) + ")");
  std::fseek(file_, 0, SEEK_END);
}

std::uintmax_t AtomicFile::length() {
  if (std::fflush(file_) != 0) throw std::runtime_error(partial_.string() + ": write failed (disk full?)");
  const long at = std::ftell(file_);
  if (at < 0) throw std::runtime_error(partial_.string() + ": cannot tell its length");
  return static_cast<std::uintmax_t>(at);
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
}

void AtomicFile::write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size())
    throw std::runtime_error(partial_.string() + ": write failed (disk full?)");
}

void AtomicFile::flush() { std::fflush(file_); }

void AtomicFile::commit() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0;
  std::fclose(file_);
  file_ = nullptr;
  if (!ok) throw std::runtime_error(partial_.string() + ": write failed (disk full?)");
  std::filesystem::rename(partial_, path_);
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

}  // namespace millfire
