#include "io/exclusive_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace millfire {

namespace {

std::runtime_error failure(const std::filesystem::path& path, const char* what) {
  const bool link = errno == ELOOP;
  return std::runtime_error(path.string() + ": " + what + " (" +
                            (link ? std::string("a symbolic link stands there; remove it") : std::strerror(errno)) +
                            ")");
}

// An open descriptor of the regular file at `path`, not through a link.
int open_regular(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) throw failure(path, "cannot be opened");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error(path.string() + ": not a regular file");
  }
  return fd;
}

}  // namespace

std::FILE* create_new_file(const std::filesystem::path& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) throw failure(path, "cannot replace what stands there");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw failure(path, "cannot write");
  std::FILE* file = ::fdopen(fd, "wb");
  if (!file) {
    ::close(fd);
    throw failure(path, "cannot write");
  }
  return file;
}

std::FILE* continue_regular_file(const std::filesystem::path& path, std::uintmax_t length) {
  const int fd = open_regular(path, O_WRONLY);
  struct stat st {};
  ::fstat(fd, &st);
  if (static_cast<std::uintmax_t>(st.st_size) < length || ::ftruncate(fd, static_cast<off_t>(length)) != 0 ||
      ::lseek(fd, 0, SEEK_END) < 0) {
    ::close(fd);
    throw std::runtime_error(path.string() + ": shorter than the checkpoint says; the run cannot go on");
  }
  std::FILE* file = ::fdopen(fd, "ab");
  if (!file) {
    ::close(fd);
    throw failure(path, "cannot write");
  }
  return file;
}

std::string read_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  const int fd = open_regular(path, O_RDONLY);
  struct stat st {};
  ::fstat(fd, &st);
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw std::runtime_error(path.string() + ": larger than a millfire file of its kind can be (" +
                             std::to_string(st.st_size) + " bytes)");
  }
  std::string bytes(static_cast<size_t>(st.st_size), '\0');
  size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t got = ::read(fd, bytes.data() + at, bytes.size() - at);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    at += static_cast<size_t>(got);
  }
  ::close(fd);
  bytes.resize(at);
  return bytes;
}

}  // namespace millfire
