#pragma once
// A flat binary record of numbers, strings and arrays, for checkpoints: written in one
// order and read back in the same order, each item tagged with its kind and length so
// that a file cut short or of another layout is refused rather than misread. Host byte
// order: a checkpoint continues on the kind of machine that wrote it.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace millfire {

// A record that does not read as what was asked for.
class ArchiveCorrupt : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ArchiveWriter {
 public:
  template <class T, class = std::enable_if_t<std::is_arithmetic_v<T>>>
  void put(T value) {
    tag(kind_of<T>(), 1);
    raw(&value, sizeof value);
  }
  void put(const std::string& text);
  template <class T>
  void put(const std::vector<T>& values) {
    if constexpr (std::is_arithmetic_v<T>) {
      tag(kind_of<T>() | 0x80, values.size());
      raw(values.data(), values.size() * sizeof(T));
    } else {
      tag(0x7f, values.size());
      for (const T& v : values) put(v);
    }
  }
  const std::string& bytes() const { return bytes_; }

 private:
  template <class T>
  static std::uint8_t kind_of() {
    return static_cast<std::uint8_t>((std::is_floating_point_v<T> ? 0x40
                                      : std::is_signed_v<T>       ? 0x20
                                                                  : 0x10) |
                                     sizeof(T));
  }
  void tag(std::uint8_t kind, std::uint64_t count);
  void raw(const void* data, std::size_t size) { bytes_.append(static_cast<const char*>(data), size); }
  std::string bytes_;
  friend class ArchiveReader;
};

class ArchiveReader {
 public:
  explicit ArchiveReader(std::string bytes) : bytes_(std::move(bytes)) {}
  template <class T, class = std::enable_if_t<std::is_arithmetic_v<T>>>
  void get(T& value) {
    expect(ArchiveWriter::kind_of<T>(), 1);
    raw(&value, sizeof value);
  }
  void get(std::string& text);
  template <class T>
  void get(std::vector<T>& values) {
    if constexpr (std::is_arithmetic_v<T>) {
      const std::uint64_t n = expect(ArchiveWriter::kind_of<T>() | 0x80, -1);
      if (n > (bytes_.size() - at_) / sizeof(T)) throw ArchiveCorrupt("an array runs past the end of the file");
      values.resize(n);
      raw(values.data(), n * sizeof(T));
    } else {
      const std::uint64_t n = expect(0x7f, -1);
      if (n > bytes_.size() - at_) throw ArchiveCorrupt("a list runs past the end of the file");
      values.resize(n);
      for (T& v : values) get(v);
    }
  }
  template <class T>
  T get() {
    T value{};
    get(value);
    return value;
  }
  bool at_end() const { return at_ == bytes_.size(); }

 private:
  // Reads a tag of `kind`; its count must be `count` unless that is -1. Returns the count.
  std::uint64_t expect(std::uint8_t kind, std::int64_t count);
  void raw(void* data, std::size_t size);
  std::string bytes_;
  std::size_t at_ = 0;
};

}  // namespace millfire
