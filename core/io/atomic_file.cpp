#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "io/exclusive_file.hpp"

namespace millfire {

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  partial_ = path_;
  partial_ += ".partial";
  file_ = create_new_file(partial_);
}

AtomicFile::AtomicFile(std::filesystem::path path, std::uintmax_t length) : path_(std::move(path)) {
  partial_ = path_;
  partial_ += ".partial";
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(partial_, ec)) && fs::exists(fs::symlink_status(path_, ec)))
    fs::rename(path_, partial_);  // a run stopped by a signal closed its streams
  if (!fs::exists(fs::symlink_status(partial_, ec)))
    throw std::runtime_error(partial_.string() + ": missing; the run cannot go on");
  file_ = continue_regular_file(partial_, length);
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
