#include "io/sealed_record.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "io/binary_archive.hpp"

namespace millfire {

namespace {

constexpr char seal_tag[8] = {'m', 'f', 's', 'e', 'a', 'l', '1', '\n'};
constexpr std::size_t seal_size = sizeof seal_tag + sizeof(std::uint64_t) + sizeof(std::uint32_t);

std::uint32_t checksum(const char* body, std::uint64_t length) {
  uLong crc = crc32(0L, Z_NULL, 0);
  std::uint64_t at = 0;
  while (at < length) {  // zlib takes at most a uInt at a time
    const uInt chunk = static_cast<uInt>(std::min<std::uint64_t>(length - at, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(body + at), chunk);
    at += chunk;
  }
  crc = crc32(crc, reinterpret_cast<const Bytef*>(&length), sizeof length);
  return static_cast<std::uint32_t>(crc);
}

}  // namespace

std::string sealed(const std::string& body) {
  const std::uint64_t length = body.size();
  const std::uint32_t crc = checksum(body.data(), length);
  std::string record = body;
  record.append(seal_tag, sizeof seal_tag);
  record.append(reinterpret_cast<const char*>(&length), sizeof length);
  record.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  return record;
}

std::string unsealed(const std::string& record) {
  if (record.size() < seal_size) throw ArchiveCorrupt("too short to hold its seal (cut short?)");
  const char* seal = record.data() + record.size() - seal_size;
  if (std::memcmp(seal, seal_tag, sizeof seal_tag) != 0) throw ArchiveCorrupt("its seal is missing (cut short?)");
  std::uint64_t length = 0;
  std::uint32_t crc = 0;
  std::memcpy(&length, seal + sizeof seal_tag, sizeof length);
  std::memcpy(&crc, seal + sizeof seal_tag + sizeof length, sizeof crc);
  if (length != record.size() - seal_size)
    throw ArchiveCorrupt("its length is not the one it was written with (cut short or grown)");
  if (checksum(record.data(), length) != crc) throw ArchiveCorrupt("its checksum does not match (bytes changed)");
  return record.substr(0, length);
}

}  // namespace millfire
