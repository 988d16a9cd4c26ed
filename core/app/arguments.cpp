#include "app/arguments.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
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

namespace {

// A seed: decimal digits only, within unsigned long long.
bool parse_seed(const std::string& text, unsigned long long& seed) {
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  char* end = nullptr;
  seed = std::strtoull(text.c_str(), &end, 10);
  return errno == 0 && end && *end == '\0';
}

}  // namespace

std::vector<unsigned long long> parse_seeds(const std::string& text) {
  constexpr unsigned long long most = 100000;  // seeds in one sweep or calibration
  const std::string usage = "config error: --seeds " + text + ": give a list like 1-5 or 1,4,9";
  std::vector<unsigned long long> seeds;
  for (const auto& part : split_list(text)) {
    const size_t dash = part.find('-');
    unsigned long long first = 0, last = 0;
    if (dash == std::string::npos) {
      if (!parse_seed(part, first)) throw ConfigError(usage);
      last = first;
    } else if (!parse_seed(part.substr(0, dash), first) || !parse_seed(part.substr(dash + 1), last) || last < first) {
      throw ConfigError(usage + " (a range is FIRST-LAST with FIRST <= LAST)");
    }
    if (last - first >= most - seeds.size())
      throw ConfigError("config error: --seeds " + text + ": more than " + std::to_string(most) +
                        " seeds; give fewer (a sweep runs every one)");
    for (unsigned long long s = first;; ++s) {
      seeds.push_back(s);
      if (s == last) break;
    }
  }
  if (seeds.empty()) throw ConfigError(usage);
  std::vector<unsigned long long> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
    throw ConfigError("config error: --seeds " + text + ": seed " + std::to_string(*twice) +
                      " is given more than once; give each seed once");
  return seeds;
}

EnsembleShare parse_task(const std::string& text) {
  const size_t slash = text.find('/');
  auto number = [](const std::string& digits) -> long {
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos) return -1;
    return std::stol(digits);
  };
  const long i = slash == std::string::npos ? -1 : number(text.substr(0, slash));
  const long n = slash == std::string::npos ? -1 : number(text.substr(slash + 1));
  if (i < 1 || n < 1 || i > n || n > 100000)
    throw ConfigError("config error: --task " + text + ": write I/N with 1 <= I <= N <= 100000, e.g. " +
                      "--task ${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT} for an array numbered from 1");
  EnsembleShare share;
  share.index = static_cast<int>(i - 1);
  share.count = static_cast<int>(n);
  share.name = "task " + std::to_string(i) + " of " + std::to_string(n);
  return share;
}

}  // namespace millfire
