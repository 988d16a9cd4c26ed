#pragma once
// TOML configs: reading with validation (every key checked, messages that name the key and
// the fix), writing the resolved config, and the key reference for the docs.
#include <stdexcept>
#include <string>
#include <vector>

#include "model/parameters.hpp"

namespace millfire {

// A bad config: `what()` is one line naming the key and the fix.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

RunConfig load_config_file(const std::string& path);
RunConfig parse_config(const std::string& toml_text, const std::string& source_name);
std::string resolved_config_toml(const RunConfig& config);  // every key, defaults filled in
std::string config_reference_markdown();                    // one table row per key

// Cross-key checks (bodies fit, dt against t_c, ...). Called by the loaders; throws ConfigError.
void validate(const RunConfig& config);

// What is allowed but doubtful (dt above t_c/10 for some pair type), one line each.
std::vector<std::string> config_warnings(const RunConfig& config);

}  // namespace millfire
