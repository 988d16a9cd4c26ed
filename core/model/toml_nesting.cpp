#include "model/toml_nesting.hpp"

#include <fmt/format.h>

#include "model/config.hpp"

namespace millfire {

// Outside strings and comments: the depth of [ and { and, on each line before its first
// '=' (a key, or a table's header), the number of dotted parts.
void refuse_deep_toml_nesting(const std::string& text, const std::string& where) {
  int depth = 0, deepest = 0, line = 1, dots = 0;
  bool key = true;  // before the line's '='
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '"' || c == '\'') {  // a string, one line or three quotes
      const bool triple = text.compare(k, 3, std::string(3, c)) == 0;
      const std::string end = triple ? std::string(3, c) : std::string(1, c);
      for (k += end.size(); k < text.size() && text.compare(k, end.size(), end) != 0; ++k) {
        if (c == '"' && text[k] == '\\') ++k;
        if (k < text.size() && text[k] == '\n') ++line;
      }
      k += end.size() - 1;
      continue;
    }
    if (c == '#') {
      while (k + 1 < text.size() && text[k + 1] != '\n') ++k;
      continue;
    }
    if (c == '\n') ++line, dots = 0, key = depth == 0;
    if (c == '=' && depth == 0) key = false;
    if (c == '.' && (key || depth > 0)) ++dots;
    if (c == '[' || c == '{') deepest = std::max(deepest, ++depth);
    if ((c == ']' || c == '}') && depth > 0) --depth;
    if (deepest > largest_toml_nesting || dots > largest_toml_nesting)
      throw ConfigError(
          fmt::format("config error: {}:{}: nested deeper than {} levels (tables, dotted keys or "
                      "brackets); a config nests a few",
                      where.size() > 60 ? where.substr(0, 60) + "..." : where, line, largest_toml_nesting));
  }
}

}  // namespace millfire
