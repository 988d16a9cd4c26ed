#include "movie_writer.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace millfire::render {

namespace {

bool write_all(int fd, const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

// A write to a pipe whose reader died raises SIGPIPE, which would end the
// simulation; block it on the writing thread so write() returns EPIPE instead.
class SigpipeBlocked {
 public:
  SigpipeBlocked() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~SigpipeBlocked() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGPIPE);
    timespec zero{0, 0};
    while (sigtimedwait(&set, nullptr, &zero) > 0) {
    }  // discard a SIGPIPE raised while blocked
    pthread_sigmask(SIG_SETMASK, &previous_, nullptr);
  }

 private:
  sigset_t previous_;
};

}  // namespace

bool ffmpeg_on_path() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::stringstream directories(path);
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    if (directory.empty()) directory = ".";
    if (::access((directory + "/ffmpeg").c_str(), X_OK) == 0) return true;
  }
  return false;
}

MovieWriter::MovieWriter(std::filesystem::path path, int width, int height, int channels)
    : path_(std::move(path)), width_(width), height_(height), channels_(channels) {
  partial_path_ = path_;
  partial_path_.replace_extension(".partial.mp4");
  std::error_code stale;
  std::filesystem::remove(partial_path_, stale);  // a link standing there is removed, never written through
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string rate = std::to_string(kMoviePlaybackFps);
  // yuv420p needs even sizes: pad by one black row/column where odd.
  std::vector<std::string> arguments = {"ffmpeg",
                                        "-nostdin",
                                        "-y",
                                        "-loglevel",
                                        "error",
                                        "-f",
                                        "rawvideo",
                                        "-pix_fmt",
                                        channels == 3 ? "rgb24" : "gray",
                                        "-s",
                                        size,
                                        "-framerate",
                                        rate,
                                        "-i",
                                        "-",
                                        "-vf",
                                        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                        "-c:v",
                                        "libx264",
                                        "-preset",
                                        "veryfast",
                                        "-crf",
                                        "18",
                                        "-pix_fmt",
                                        "yuv420p",
                                        "-movflags",
                                        "+faststart",
                                        partial_path_.string()};
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);

  int fds[2];
  // CLOEXEC: a second camera's ffmpeg must not inherit (and hold open) this pipe.
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("cannot create a pipe to ffmpeg: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  // In a process group of its own: a signal to millfire's group (Ctrl-C, `kill -- -PGID`)
  // asks millfire to stop and must not kill the encoder of a movie it is finishing.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  const int status = posix_spawnp(&child_, "ffmpeg", &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (status != 0) {
    ::close(fds[1]);
    child_ = -1;
    throw std::runtime_error(std::string("cannot start ffmpeg: ") + std::strerror(status));
  }
  pipe_fd_ = fds[1];
}

MovieWriter::~MovieWriter() {
  if (child_ > 0) {
    broken_ = true;  // not closed: do not publish a movie
    close();
  }
}

bool MovieWriter::write(const Image& frame) {
  if (broken_ || pipe_fd_ < 0) return false;
  if (frame.width != width_ || frame.height != height_ || frame.channels != channels_) return false;
  SigpipeBlocked guard;
  if (!write_all(pipe_fd_, frame.pixels.data(), frame.pixels.size())) broken_ = true;
  return !broken_;
}

bool MovieWriter::close() {
  if (pipe_fd_ >= 0) {
    ::close(pipe_fd_);
    pipe_fd_ = -1;
  }
  int status = 0;
  bool exited_cleanly = false;
  if (child_ > 0) {
    while (::waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
    exited_cleanly = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    child_ = -1;
  }
  std::error_code error;
  if (!exited_cleanly || broken_) {
    std::filesystem::remove(partial_path_, error);
    return false;
  }
  std::filesystem::rename(partial_path_, path_, error);
  return !error;
}

}  // namespace millfire::render
