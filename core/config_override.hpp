#pragma once
// `--set section.key=value` on the command line: the value is written into the TOML
// before validation, so an override is checked exactly like the file.
#include <string>
#include <vector>

namespace millfire {

// Returns toml_text with each "dotted.key=value" applied (value in TOML syntax: 2e-3, "random", true).
std::string apply_overrides(const std::string& toml_text, const std::vector<std::string>& assignments);
std::string read_text_file(const std::string& path);  // ConfigError when missing

}  // namespace millfire
