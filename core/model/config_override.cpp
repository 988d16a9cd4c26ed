#include "model/config_override.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "model/config.hpp"

namespace millfire {

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("config error: {}: cannot open the config file (check the path)", path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string with_paths_from(const std::string& toml_text, const std::filesystem::path& directory) {
  toml::table root;
  try {
    root = toml::parse(toml_text);
  } catch (const toml::parse_error&) {
    return toml_text;  // parse_config reports it, with the line and column
  }
  toml::table* motion = root["motion"].as_table();
  const auto file = motion ? (*motion)["table_file"].value<std::string>() : std::nullopt;
  if (!file || file->empty() || std::filesystem::path(*file).is_absolute()) return toml_text;
  motion->insert_or_assign("table_file", (std::filesystem::absolute(directory) / *file).lexically_normal().string());
  std::ostringstream out;
  out << root;
  return out.str();
}

std::string apply_overrides(const std::string& toml_text, const std::vector<std::string>& assignments) {
  if (assignments.empty()) return toml_text;
  toml::table root;
  try {
    root = toml::parse(toml_text);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("config error: not valid TOML: {}", e.description()));
  }
  for (const std::string& a : assignments) {
    const size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(fmt::format("config error: --set {}: write it as section.key=value", a));
    const std::string path = a.substr(0, eq), value = a.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      try {
        parsed = toml::parse("v = \"" + value + "\"");  // a bare word is a string
      } catch (const toml::parse_error& e) {
        throw ConfigError(fmt::format("config error: --set {}: the value is not valid TOML", a));
      }
    }
    toml::table* t = &root;
    std::string rest = path;
    for (size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
      const std::string part = rest.substr(0, dot);
      if (!t->contains(part)) t->insert(part, toml::table{});
      t = (*t)[part].as_table();
      if (!t) throw ConfigError(fmt::format("config error: --set {}: {} is not a table", a, part));
    }
    t->insert_or_assign(rest, *parsed.get("v"));
  }
  std::ostringstream out;
  out << root;
  return out.str();
}

}  // namespace millfire
