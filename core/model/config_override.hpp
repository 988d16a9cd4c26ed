#pragma once
// `--set section.key=value` on the command line: the value is written into the TOML
// before validation, so an override is checked exactly like the file.
#include <filesystem>
#include <string>
#include <vector>

namespace millfire {

// Returns toml_text with each "dotted.key=value" applied (value in TOML syntax: 2e-3, "random", true).
std::string apply_overrides(const std::string& toml_text, const std::vector<std::string>& assignments);
std::string read_text_file(const std::string& path);  // ConfigError when missing
// Returns toml_text with its relative file paths (motion.table_file) made absolute against
// `directory`, the config file's own: the text then means the same wherever it is parsed
// again (after --set, for each seed of a sweep).
std::string with_paths_from(const std::string& toml_text, const std::filesystem::path& directory);

}  // namespace millfire
