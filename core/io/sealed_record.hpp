#pragma once
// A record that proves itself whole before any byte of it is used: its body followed by a
// seal, which holds the body's length and a CRC-32 of the body and that length (zlib's). A
// byte flipped, a file cut short or grown, or another file put in its place is refused by
// unsealed() before the body is read.
#include <string>

namespace millfire {

std::string sealed(const std::string& body);
// The body of a sealed record; throws ArchiveCorrupt (io/binary_archive.hpp) saying what
// does not hold.
std::string unsealed(const std::string& record);

}  // namespace millfire
