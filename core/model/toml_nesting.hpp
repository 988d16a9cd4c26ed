#pragma once
// A bound on how deep a TOML text nests, checked before it is parsed: the parser (and the
// tables it builds) recurse once per level, so a header of 40,000 dotted parts or as many
// nested brackets would overflow the stack. A config nests a few levels; more than
// `largest_toml_nesting` is refused with ConfigError, naming `where`.
#include <string>

namespace millfire {

inline constexpr int largest_toml_nesting = 32;

void refuse_deep_toml_nesting(const std::string& text, const std::string& where);

}  // namespace millfire
