#pragma once
// The command line's own arguments: where a config comes from, lists and seed ranges.
#include <string>
#include <vector>

#include "model/parameters.hpp"
#include "run/ensemble.hpp"

namespace millfire {

// CONFIG may be a path or "paper" (or empty) for the embedded paper's case.
struct ConfigSource {
  std::string text, name;
};
ConfigSource config_source(const std::string& path);

// The config of `source` with the --set overrides applied, checked.
RunConfig load(const ConfigSource& source, const std::vector<std::string>& sets);

// "a,b,c" (empty items dropped).
std::vector<std::string> split_list(const std::string& list);

// "1-5" or "1,2,7".
std::vector<unsigned long long> parse_seeds(const std::string& text);

// --task "I/N", 1 <= I <= N <= 100000: the I-th of N shares of a sweep's runs.
EnsembleShare parse_task(const std::string& text);

}  // namespace millfire
