// Reading a config: every key checked against the schema (its type, its range, whether it
// applies), unknown keys and sections refused with a hint, then the derived values resolved
// and the whole validated.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "model/config.hpp"
#include "model/config_override.hpp"
#include "model/config_schema.hpp"
#include "model/config_text.hpp"
#include "model/material_moduli.hpp"
#include "model/toml_nesting.hpp"

namespace millfire {
namespace {

using config_schema::Applies;
using config_schema::Bound;
using config_text::bound_text;
using config_text::fail;
using config_text::largest_integer;

// The part of a key before its unit suffix ("length_mm" -> "length"), to recognise a
// quantity written in the wrong unit.
std::string quantity_of(const std::string& key) {
  static const char* units[] = {"_mm",  "_m",   "_um", "_g", "_kg", "_s",       "_ms",      "_us",      "_hz",
                                "_rad", "_deg", "_K",  "_C", "_J",  "_m_per_s", "_N_per_m", "_kg_per_s"};
  for (const char* u : units) {
    const std::string suffix(u);
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      return key.substr(0, key.size() - suffix.size());
  }
  return key;
}

// ---- reading -----------------------------------------------------------------------
class Reader {
 public:
  explicit Reader(const toml::table& root) : root_(root) {}

  void section(const std::string& name, const char*) { enter(name, root_.get(name)); }
  void real(const std::string& key, double& field, double scale, const Bound& bound, const char* doc,
            const Applies& rule = {}) {
    const toml::node* n = lookup(key, rule);
    if (!n) return;
    auto value = n->value<double>();
    if (!value || n->is_boolean()) fail(fmt::format("{}.{}: must be a number ({})", path_, key, doc));
    if (!std::isfinite(*value)) fail(fmt::format("{}.{} = {}: must be a finite number ({})", path_, key, *value, doc));
    if (!bound.admits(*value))
      fail(fmt::format("{}.{} = {}: must be {} ({})", path_, key, *value, bound_text(bound), doc));
    field = *value * scale;
    // A subnormal value (or one that becomes subnormal or infinite in SI units) is no
    // physical quantity: 5e-324 s would be a time step of zero steps.
    if (field != 0 && !std::isnormal(field))
      fail(fmt::format("{}.{} = {}: out of the range a double can compute with ({})", path_, key, *value, doc));
  }
  void reals(const std::string& key, std::vector<double>& field, double scale, const char* doc) {
    const toml::node* n = lookup(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || !std::all_of(a->begin(), a->end(), [](const toml::node& x) { return x.is_number(); }))
      fail(fmt::format("{}.{}: must be a list of numbers ({})", path_, key, doc));
    if (a->size() > 1000) fail(fmt::format("{}.{}: at most 1000 values ({})", path_, key, doc));
    field.clear();
    for (const toml::node& x : *a) {
      const double value = x.value<double>().value();
      if (!std::isfinite(value) || value < 0 || (value != 0 && !std::isnormal(value * scale)))
        fail(fmt::format("{}.{}: {} is not a finite number >= 0 ({})", path_, key, value, doc));
      field.push_back(value * scale);
    }
  }
  void integer(const std::string& key, int& field, int minimum, const char* doc) {
    const toml::node* n = lookup(key);
    if (!n) return;
    auto value = n->value<int64_t>();
    if (!n->is_integer() || !value) fail(fmt::format("{}.{}: must be an integer ({})", path_, key, doc));
    if (*value < minimum || *value > largest_integer)
      fail(fmt::format("{}.{} = {}: must be in [{}, {}] ({})", path_, key, *value, minimum, largest_integer, doc));
    field = static_cast<int>(*value);
  }
  void integer_u64(const std::string& key, unsigned long long& field, const char* doc) {
    const toml::node* n = lookup(key);
    if (!n) return;
    auto value = n->value<int64_t>();
    if (!n->is_integer() || !value || *value < 0)
      fail(fmt::format("{}.{}: must be a non-negative integer ({})", path_, key, doc));
    field = static_cast<unsigned long long>(*value);
  }
  void boolean(const std::string& key, bool& field, const char* doc) {
    const toml::node* n = lookup(key);
    if (!n) return;
    if (!n->is_boolean()) fail(fmt::format("{}.{}: must be true or false ({})", path_, key, doc));
    field = *n->value<bool>();
  }
  void text(const std::string& key, std::string& field, const char* doc) {
    const toml::node* n = lookup(key);
    if (!n) return;
    if (!n->is_string()) fail(fmt::format("{}.{}: must be a string ({})", path_, key, doc));
    field = *n->value<std::string>();
  }
  void choice(const std::string& key, std::string& field, std::initializer_list<const char*> allowed, const char* doc,
              const Applies& rule = {}) {
    std::string value = field;
    if (const toml::node* n = lookup(key, rule)) {
      if (!n->is_string()) fail(fmt::format("{}.{}: must be a string ({})", path_, key, doc));
      value = *n->value<std::string>();
    }
    for (const char* a : allowed)
      if (value == a) {
        field = value;
        return;
      }
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
    fail(fmt::format("{}.{} = \"{}\": unknown value; use one of {}", path_, key, value, list));
  }
  void ignition_start(const std::string& key, IgnitionStart& field, const char* doc) {
    std::string value = field == IgnitionStart::hardest_hit ? "hardest_hit"
                        : field == IgnitionStart::dose      ? "dose"
                                                            : "random";
    choice(key, value, {"random", "hardest_hit", "dose"}, doc);
    field = value == "random"        ? IgnitionStart::random_particle
            : value == "hardest_hit" ? IgnitionStart::hardest_hit
                                     : IgnitionStart::dose;
  }
  void point(const std::string& key, double (&field)[3], bool& given, double scale, const char*, const char* doc) {
    const toml::node* n = lookup(key);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3 || !std::all_of(a->begin(), a->end(), [](const toml::node& x) {
          return x.is_number() && std::isfinite(x.value<double>().value());
        }))
      fail(fmt::format("{}.{}: must be [x, y, z], three finite numbers ({})", path_, key, doc));
    given = true;
    for (int d = 0; d < 3; ++d) field[d] = a->get(d)->value<double>().value() * scale;
  }
  bool given(const std::string& key) const { return table_ && table_->contains(key); }

  // [SECTION.NAME] within the current section.
  template <class Body>
  void table(const std::string& name, Body&& body) {
    const std::string outer = path_;
    const toml::table* outer_table = table_;
    known_[outer].insert(name);
    const toml::node* n = outer_table ? outer_table->get(name) : nullptr;
    enter(outer + "." + name, n);
    body();
    path_ = outer;
    table_ = outer_table;
  }
  // [NAME.ENTRY] for every ENTRY the config names; an entry it does not name keeps its
  // default, one it names starts from its default or, new, from T{}.
  template <class T, class Body>
  void named_tables(const std::string& name, const char*, std::map<std::string, T>& entries, Body&& body) {
    sections_.insert(name);
    known_[name];
    const toml::node* n = root_.get(name);
    if (!n) return;
    if (!n->is_table()) fail(fmt::format("{}: must be a table of [{}.NAME] tables", name, name));
    for (auto&& [k, node] : *n->as_table()) {
      const std::string entry(k.str());
      known_[name].insert(entry);
      enter(name + "." + entry, &node);
      T value = entries.count(entry) ? entries[entry] : T{};
      body(value);
      entries[entry] = value;
    }
  }
  // [[NAME]]: the config's entries replace the default ones.
  template <class T, class Body>
  void table_array(const std::string& name, const char*, std::vector<T>& entries, Body&& body) {
    sections_.insert(name);
    const toml::node* n = root_.get(name);
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || (!a->empty() && !a->is_array_of_tables()))
      fail(fmt::format("{}: must be an array of tables ([[{}]] entries)", name, name));
    entries.assign(a->size(), T{});
    for (size_t i = 0; i < a->size(); ++i) {
      enter(fmt::format("{}[{}]", name, i), a->get(i), false);
      body(entries[i]);
    }
  }
  void cameras(std::string& cameras_toml) {
    known_[path_].insert("camera");
    const toml::node* n = table_ ? table_->get("camera") : nullptr;
    if (!n) return;
    if (!n->is_array_of_tables()) fail("render.camera: must be an array of tables ([[render.camera]] entries)");
    toml::table holder;
    holder.insert("camera", *n->as_array());
    std::ostringstream out;
    out << holder;
    cameras_toml = out.str();  // checked key by key by render/ when the run starts
  }

  // Unknown keys and sections, with a hint when only the unit differs.
  void finish() { check_table("", root_); }

 private:
  // The key's node, or null where the table does not give it; refuses a key given where it
  // does not apply, or missing where it must be given.
  const toml::node* lookup(const std::string& key, const Applies& rule = {}) {
    known_[path_].insert(key);
    const toml::node* n = table_ ? table_->get(key) : nullptr;
    if (n && !rule.holds) fail(fmt::format("{}.{}: {}", path_, key, rule.otherwise));
    if (!n && rule.required && rule.holds) fail(fmt::format("{}.{}: must be given {}", path_, key, rule.when));
    return n;
  }
  // Into a table: a section of its own, or an entry of an array of tables.
  void enter(const std::string& path, const toml::node* n, bool is_section = true) {
    if (n && !n->is_table()) fail(path + ": must be a table ([" + path + "])");
    path_ = path;
    table_ = n ? n->as_table() : nullptr;
    known_[path_];
    if (is_section) sections_.insert(path_);
  }
  void check_table(const std::string& prefix, const toml::table& t) {
    for (auto&& [k, node] : t) {
      const std::string key(k.str());
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (prefix.empty()) {
        if (const toml::array* entries = node.as_array(); entries && sections_.count(key)) {  // [[NAME]]
          for (size_t i = 0; i < entries->size(); ++i)
            if (const toml::table* entry = entries->get(i)->as_table())
              check_keys(fmt::format("{}[{}]", key, i), *entry);
          continue;
        }
        if (!sections_.count(key)) {
          std::string list;
          for (auto& s : sections_)
            if (s.find('.') == std::string::npos) list += (list.empty() ? "" : ", ") + s;
          fail(fmt::format("[{}]: unknown section; known sections are {}", key, list));
        }
        if (auto* sub = node.as_table()) check_keys(key, *sub);
      }
    }
  }
  void check_keys(const std::string& path, const toml::table& t) {
    const auto& known = known_[path];
    for (auto&& [k, node] : t) {
      const std::string key(k.str());
      if (known.count(key)) {
        if (auto* sub = node.as_table(); sub && sections_.count(path + "." + key)) check_keys(path + "." + key, *sub);
        continue;
      }
      for (const auto& candidate : known)
        if (quantity_of(candidate) == quantity_of(key))
          fail(fmt::format("{}.{}: unknown key (wrong unit?); write it as {}.{}", path, key, path, candidate));
      std::string list;
      for (const auto& candidate : known) list += (list.empty() ? "" : ", ") + candidate;
      fail(fmt::format("{}.{}: unknown key; keys of [{}] are {}", path, key, path, list));
    }
  }

  const toml::table& root_;
  const toml::table* table_ = nullptr;
  std::string path_;
  std::set<std::string> sections_;
  std::map<std::string, std::set<std::string>> known_;
};

// With a density, every grain's mass follows from it, powder.mass_g included.
void resolve_grain_mass(RunConfig& c, const toml::table& root) {
  PowderParams& p = c.powder;
  if (p.density == 0) return;
  const double implied = p.density * M_PI / 6 * p.diameter * p.diameter * p.diameter;
  const bool mass_given = root["powder"]["mass_g"].is_value();
  if (mass_given && std::fabs(p.mass - implied) > 1e-6 * implied)
    fail(
        fmt::format("powder.mass_g = {:g} and powder.density_g_per_cm3 = {:g} disagree (a grain of diameter_mm = {:g} "
                    "at that density weighs {:.6g} g); give one of them",
                    p.mass * 1e3, p.density * 1e-3, p.diameter * 1e3, implied * 1e3));
  p.mass = implied;
}

}  // namespace

RunConfig parse_config(const std::string& toml_text, const std::string& source_name) {
  refuse_deep_toml_nesting(toml_text, source_name);
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    fail(fmt::format("{}:{}:{}: not valid TOML: {}", source_name, where.line, where.column, e.description()));
  }
  RunConfig config;
  Reader reader(root);
  config_schema::visit(reader, config);
  reader.finish();
  resolve_grain_mass(config, root);
  resolve_hertz_moduli(config);
  config.source = source_name;
  validate(config);
  if (config.motion.model == "table" && !std::filesystem::exists(config.motion.table_file))
    fail(fmt::format("motion.table_file = \"{}\": file not found", config.motion.table_file));
  return config;
}

RunConfig load_config_file(const std::string& path) {
  return parse_config(with_paths_from(read_text_file(path), std::filesystem::path(path).parent_path()), path);
}

}  // namespace millfire
