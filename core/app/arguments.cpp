#include "app/arguments.hpp"

#include <filesystem>
#include <sstream>

#include "model/config.hpp"
#include "model/config_override.hpp"
#include "model/default_config.hpp"

namespace millfire {

ConfigSource config_source(const std::string& path) {
  if (path.empty() || path == "paper") return {embedded_paper_case, "paper_case (embedded)"};
  return {with_paths_from(read_text_file(path), std::filesystem::path(path).parent_path()), path};
}

RunConfig load(const ConfigSource& source, const std::vector<std::string>& sets) {
  return parse_config(apply_overrides(source.text, sets), source.name);
}

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream s(list);
  for (std::string item; std::getline(s, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<unsigned long long> parse_seeds(const std::string& text) {
  std::vector<unsigned long long> seeds;
  for (const auto& part : split_list(text)) {
    const size_t dash = part.find('-');
    if (dash == std::string::npos) {
      seeds.push_back(std::stoull(part));
    } else {
      for (auto s = std::stoull(part.substr(0, dash)); s <= std::stoull(part.substr(dash + 1)); ++s) seeds.push_back(s);
    }
  }
  if (seeds.empty()) throw ConfigError("config error: --seeds: give a list like 1-5 or 1,4,9");
  return seeds;
}

}  // namespace millfire
