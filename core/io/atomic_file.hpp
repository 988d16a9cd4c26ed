#pragma once
// Output that never looks complete unless it is: written to NAME.partial and renamed to
// NAME by commit(). A killed run leaves only .partial files behind. The .partial is made
// anew (a link standing at its name is replaced, never written through), and commit()'s
// rename replaces whatever stands at NAME.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace millfire {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  // Goes on with a NAME.partial (or a NAME closed early) that a checkpoint found `length`
  // bytes long: what was written after it is cut off. Throws when missing or shorter.
  AtomicFile(std::filesystem::path path, std::uintmax_t length);
  ~AtomicFile();  // without commit(): the .partial file stays, and says so by its name
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::FILE* handle() { return file_; }
  void write(const std::string& text);
  void flush();
  std::uintmax_t length();  // bytes written so far, flushed
  void commit();
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, partial_;
  std::FILE* file_ = nullptr;
};

// Whole file at once.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace millfire
