#pragma once
// Files opened without following links: a file millfire writes is created anew (whatever
// stood at its name, a symbolic link included, is unlinked first, never written through),
// and a file it goes on with must be a regular file at that very name.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace millfire {

// A new, empty file at `path` for writing (O_CREAT | O_EXCL | O_NOFOLLOW). Throws when it
// cannot be made.
std::FILE* create_new_file(const std::filesystem::path& path);
// The regular file at `path` for appending, cut to `length` bytes first. Throws for a link,
// a file that is not regular, or one shorter than `length`.
std::FILE* continue_regular_file(const std::filesystem::path& path, std::uintmax_t length);
// The whole regular file at `path` (not through a link), refused above `max_bytes`.
std::string read_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes);

}  // namespace millfire
