#include "model/config_override.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <fstream>
#include <sstream>

#include "model/config.hpp"
#include "model/toml_nesting.hpp"

namespace millfire {

std::string read_text_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status))
    throw ConfigError(fmt::format("config error: {}: cannot open the config file (check the path)", path));
  if (!fs::is_regular_file(status))
    throw ConfigError(fmt::format("config error: {}: not a file; give the path of a TOML config", path));
  constexpr std::uintmax_t largest = 1 << 20;  // a config is a few kB
  if (fs::file_size(path, ec) > largest)
    throw ConfigError(fmt::format("config error: {}: {} bytes, larger than any config (at most 1 MiB)", path,
                                  fs::file_size(path, ec)));
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("config error: {}: cannot open the config file (check the path)", path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string with_paths_from(const std::string& toml_text, const std::filesystem::path& directory) {
  toml::table root;
  try {
    refuse_deep_toml_nesting(toml_text, "config");
    root = toml::parse(toml_text);
  } catch (const std::exception&) {
    return toml_text;  // parse_config reports it, with the line and column
  }
  toml::table* motion = root["motion"].as_table();
  const auto file = motion ? (*motion)["table_file"].value<std::string>() : std::nullopt;
  if (!file || file->empty() || std::filesystem::path(*file).is_absolute()) return toml_text;
  const std::filesystem::path base = directory.empty() ? std::filesystem::path(".") : directory;  // a bare name
  motion->insert_or_assign("table_file", (std::filesystem::absolute(base) / *file).lexically_normal().string());
  std::ostringstream out;
  out << root;
  return out.str();
}

namespace {

toml::table* sub_table(toml::table& t, const std::string& part, const std::string& assignment) {
  if (!t.contains(part)) t.insert(part, toml::table{});
  toml::table* sub = t[part].as_table();
  if (!sub) {
    const bool array = t[part].is_array_of_tables();
    throw ConfigError(fmt::format("config error: --set {}: {} is {}", assignment, part,
                                  array ? "a list of tables: name one as " + part + "[0]" : "not a table"));
  }
  return sub;
}

// "ball[1]": the second [[ball]] table; "ball[N]" with N the count adds one.
toml::table* array_element(toml::table& t, const std::string& part, const std::string& assignment) {
  const size_t open = part.find('[');
  const std::string name = part.substr(0, open), index = part.substr(open + 1);
  const bool digits = index.size() >= 2 && index.back() == ']' &&
                      index.find_first_not_of("0123456789") == index.size() - 1 && index.size() <= 6;
  if (!digits) throw ConfigError(fmt::format("config error: --set {}: write the table as {}[0]", assignment, name));
  const size_t k = std::stoul(index.substr(0, index.size() - 1));
  if (!t.contains(name)) t.insert(name, toml::array{});
  toml::array* list = t[name].as_array();
  if (!list || (!list->empty() && !list->is_array_of_tables()))
    throw ConfigError(fmt::format("config error: --set {}: {} is not a list of tables", assignment, name));
  if (k > list->size())
    throw ConfigError(fmt::format("config error: --set {}: the config has {} {} table(s); name one of {}[0] to {}[{}]",
                                  assignment, list->size(), name, name, name, list->size()));
  if (k == list->size()) list->push_back(toml::table{});
  return list->get(k)->as_table();
}

}  // namespace

std::string apply_overrides(const std::string& toml_text, const std::vector<std::string>& assignments) {
  if (assignments.empty()) return toml_text;
  refuse_deep_toml_nesting(toml_text, "config");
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
    refuse_deep_toml_nesting(path + " = " + value, "--set " + path);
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
      t = part.find('[') != std::string::npos ? array_element(*t, part, a) : sub_table(*t, part, a);
    }
    t->insert_or_assign(rest, *parsed.get("v"));
  }
  std::ostringstream out;
  out << root;
  return out.str();
}

}  // namespace millfire
