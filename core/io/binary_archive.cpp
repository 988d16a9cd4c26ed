#include "io/binary_archive.hpp"

#include <cstring>

namespace millfire {

void ArchiveWriter::tag(std::uint8_t kind, std::uint64_t count) {
  raw(&kind, 1);
  raw(&count, sizeof count);
}

void ArchiveWriter::put(const std::string& text) {
  tag(0x01, text.size());
  raw(text.data(), text.size());
}

std::uint64_t ArchiveReader::expect(std::uint8_t kind, std::int64_t count) {
  std::uint8_t found = 0;
  std::uint64_t n = 0;
  raw(&found, 1);
  raw(&n, sizeof n);
  if (found != kind || (count >= 0 && n != static_cast<std::uint64_t>(count)))
    throw ArchiveCorrupt("an item is not of the kind the reader expects (another layout, or a damaged file)");
  return n;
}

void ArchiveReader::get(std::string& text) {
  const std::uint64_t n = expect(0x01, -1);
  if (n > bytes_.size() - at_) throw ArchiveCorrupt("a text runs past the end of the file");
  text.assign(bytes_, at_, n);
  at_ += n;
}

void ArchiveReader::raw(void* data, std::size_t size) {
  if (size > bytes_.size() - at_) throw ArchiveCorrupt("the file ends early (cut short)");
  if (size) std::memcpy(data, bytes_.data() + at_, size);
  at_ += size;
}

}  // namespace millfire
