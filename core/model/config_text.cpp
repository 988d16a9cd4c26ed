#include "model/config_text.hpp"

#include <fmt/format.h>

#include "model/config.hpp"

namespace millfire::config_text {

void fail(const std::string& message) { throw ConfigError("config error: " + message); }

std::string bound_text(const config_schema::Bound& b) {
  const std::string range =
      fmt::format("{}{:g}, {:g}{}", b.open_low ? "(" : "[", b.low, b.high, b.open_high ? ")" : "]");
  return b.or_zero ? "0 or in " + range : "in " + range;
}

}  // namespace millfire::config_text
