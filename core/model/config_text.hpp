#pragma once
// What the config's reader, writer, reference and validation say alike: the one-line error
// and the text of a key's range.
#include <string>

#include "model/config_schema.hpp"

namespace millfire::config_text {

// The largest count a key takes: grains, steps and builds are counted in 32-bit integers.
inline constexpr long long largest_integer = 2000000000;

// Throws ConfigError("config error: " + message).
[[noreturn]] void fail(const std::string& message);

// "in [0, 1]", "in (0, 1]", "0 or in [1, 10]", "in [0, 0.5)".
std::string bound_text(const config_schema::Bound& b);

}  // namespace millfire::config_text
