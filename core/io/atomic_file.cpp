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
