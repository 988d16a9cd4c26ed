#include "model/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "model/config_override.hpp"
#include "model/config_schema.hpp"
#include "model/contact_durations.hpp"
#include "model/grain_sizes.hpp"
#include "model/neighbor_reach.hpp"
#include "model/toml_nesting.hpp"
#include "model/vial_motion.hpp"

namespace millfire {
namespace {

using config_schema::Bound;

[[noreturn]] void fail(const std::string& message) { throw ConfigError("config error: " + message); }

// The largest count a key takes: grains, steps and builds are counted in 32-bit integers.
constexpr long long largest_integer = 2000000000;

std::string bound_text(const Bound& b) {
  const std::string range = fmt::format("{}{:g}, {:g}]", b.open_low ? "(" : "[", b.low, b.high);
  return b.or_zero ? "0 or in " + range : "in " + range;
}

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

  void section(const std::string& name, const char*) {
    path_ = name;
    sections_.insert(name);
    table_ = root_[name].as_table();
    if (!table_ && root_.contains(name)) fail(name + ": must be a table ([" + name + "])");
    known_[path_];
  }
  template <class T>
  const toml::node* lookup(const std::string& key) {
    known_[path_].insert(key);
    return table_ ? table_->get(key) : nullptr;
  }
  void real(const std::string& key, double& field, double scale, const Bound& bound, const char* doc) {
    const toml::node* n = lookup<double>(key);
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
    const toml::node* n = lookup<double>(key);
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
    const toml::node* n = lookup<int>(key);
    if (!n) return;
    auto value = n->value<int64_t>();
    if (!n->is_integer() || !value) fail(fmt::format("{}.{}: must be an integer ({})", path_, key, doc));
    if (*value < minimum || *value > largest_integer)
      fail(fmt::format("{}.{} = {}: must be in [{}, {}] ({})", path_, key, *value, minimum, largest_integer, doc));
    field = static_cast<int>(*value);
  }
  void integer_u64(const std::string& key, unsigned long long& field, const char* doc) {
    const toml::node* n = lookup<int>(key);
    if (!n) return;
    auto value = n->value<int64_t>();
    if (!n->is_integer() || !value || *value < 0)
      fail(fmt::format("{}.{}: must be a non-negative integer ({})", path_, key, doc));
    field = static_cast<unsigned long long>(*value);
  }
  void boolean(const std::string& key, bool& field, const char* doc) {
    const toml::node* n = lookup<bool>(key);
    if (!n) return;
    if (!n->is_boolean()) fail(fmt::format("{}.{}: must be true or false ({})", path_, key, doc));
    field = *n->value<bool>();
  }
  void text(const std::string& key, std::string& field, const char* doc) {
    const toml::node* n = lookup<std::string>(key);
    if (!n) return;
    if (!n->is_string()) fail(fmt::format("{}.{}: must be a string ({})", path_, key, doc));
    field = *n->value<std::string>();
  }
  void choice(const std::string& key, std::string& field, std::initializer_list<const char*> allowed, const char* doc) {
    std::string value = field;
    text(key, value, doc);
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
    std::string value = field == IgnitionStart::hardest_hit ? "hardest_hit" : "random";
    choice(key, value, {"random", "hardest_hit"}, doc);
    field = value == "random" ? IgnitionStart::random_particle : IgnitionStart::hardest_hit;
  }
  void pair(const std::string& name, PairParams& p) {
    const std::string outer = path_;
    const toml::table* outer_table = table_;
    const std::string where = outer + "." + name;
    known_[outer].insert(name);
    const toml::node* n = outer_table ? outer_table->get(name) : nullptr;
    if (n && !n->is_table()) fail(where + ": must be a table ([" + where + "])");
    const toml::table* t = n ? n->as_table() : nullptr;
    path_ = where;
    table_ = t;
    known_[path_];
    sections_.insert(path_);
    std::string model = p.form == PairForm::hertz ? "hertz" : "linear";
    choice("model", model, {"linear", "hertz"}, "normal force law");
    const bool has_e = t && (t->contains("restitution") || t->contains("contact_duration_us"));
    const bool has_k = t && (t->contains("stiffness_N_per_m") || t->contains("damping_kg_per_s"));
    if (model == "hertz") {
      if (has_k || (t && t->contains("contact_duration_us")))
        fail(where +
             ": model = \"hertz\" takes restitution only (its stiffness and contact duration follow from "
             "the bodies' materials); remove contact_duration_us, stiffness_N_per_m and damping_kg_per_s, or "
             "replace the whole table: --set '" +
             where + "={ model = \"hertz\", restitution = 0.5 }'");
      p.form = PairForm::hertz;
    } else if (p.form == PairForm::hertz) {
      p.form = PairForm::restitution_duration;
    }
    if (has_e && has_k)
      fail(where + ": give either restitution + contact_duration_us or stiffness_N_per_m + damping_kg_per_s, not both");
    if (has_k) {
      p.form = PairForm::stiffness_damping;
      if (!t->contains("stiffness_N_per_m") || !t->contains("damping_kg_per_s"))
        fail(where + ": the raw form needs both stiffness_N_per_m and damping_kg_per_s");
    }
    real("restitution", p.restitution, 1, config_schema::restitution_range, "coefficient of restitution e");
    real("contact_duration_us", p.contact_duration, 1e-6, config_schema::contact_duration_range,
         "contact duration t_c (us)");
    real("stiffness_N_per_m", p.stiffness, 1, config_schema::stiffness_range, "k_n (N/m)");
    real("damping_kg_per_s", p.damping, 1, config_schema::damping_range, "g_n (kg/s)");
    const bool has_ratio = t && (t->contains("tangential_stiffness_ratio") || t->contains("tangential_damping_ratio"));
    if (model == "hertz" && has_ratio)
      fail(where +
           ": model = \"hertz\" takes Mindlin's tangential stiffness and damping from the materials and "
           "restitution; remove tangential_stiffness_ratio and tangential_damping_ratio");
    real("friction", p.friction, 1, config_schema::friction_range, "Coulomb friction coefficient mu");
    real("tangential_stiffness_ratio", p.tangential_stiffness_ratio, 1, config_schema::tangential_ratio_range,
         "k_t / k_n");
    real("tangential_damping_ratio", p.tangential_damping_ratio, 1, config_schema::tangential_ratio_range, "g_t / g_n");
    real("rolling_friction", p.rolling_friction, 1, config_schema::friction_range, "rolling friction coefficient mu_r");
    std::string rolling = p.rolling_model == RollingModel::epsd ? "epsd" : "constant";
    choice("rolling_model", rolling, {"constant", "epsd"}, "rolling resistance model");
    p.rolling_model = rolling == "epsd" ? RollingModel::epsd : RollingModel::constant;
    if (p.rolling_model != RollingModel::epsd && t && t->contains("rolling_damping_ratio"))
      fail(where +
           ".rolling_damping_ratio: only the spring-dashpot rolling resistance has a dashpot; set "
           "rolling_model = \"epsd\" or remove rolling_damping_ratio");
    real("rolling_damping_ratio", p.rolling_damping_ratio, 1, config_schema::rolling_damping_range,
         "rolling dashpot's fraction of critical damping eta_r");
    if (p.rolling_model == RollingModel::epsd && p.rolling_friction <= 0)
      fail(where +
           ".rolling_model = \"epsd\": the spring's torque is capped at mu_r R* F_n and its stiffness is "
           "2.25 mu_r^2 k_n R*^2; give rolling_friction > 0");
    real("cohesion_energy_density_J_m3", p.cohesion_energy_density, 1, config_schema::cohesion_energy_density_range,
         "cohesion energy density k (J/m^3)");
    if (p.tangential_stiffness_ratio > 1)
      fail(
          fmt::format("{}.tangential_stiffness_ratio = {:g}: must be <= 1 (the tangential spring would oscillate "
                      "faster than the time step allows for; 2/7 gives the normal period)",
                      where, p.tangential_stiffness_ratio));
    path_ = outer;
    table_ = outer_table;
  }
  void materials(std::map<std::string, Material>& materials) {
    sections_.insert("materials");
    known_["materials"];
    const toml::node* n = root_.get("materials");
    if (!n) return;
    if (!n->is_table()) fail("materials: must be a table of [materials.NAME] tables");
    for (auto&& [k, node] : *n->as_table()) {
      const std::string name(k.str());
      known_["materials"].insert(name);
      path_ = "materials." + name;
      sections_.insert(path_);
      known_[path_];
      table_ = node.as_table();
      if (!table_) fail(path_ + ": must be a table with youngs_modulus_GPa and poisson_ratio");
      Material m = materials.count(name) ? materials[name] : Material{};
      real("youngs_modulus_GPa", m.youngs_modulus, 1e9, config_schema::youngs_modulus_range, "Young's modulus E (GPa)");
      real("poisson_ratio", m.poisson_ratio, 1, config_schema::poisson_ratio_range, "Poisson's ratio nu");
      if (m.youngs_modulus == 0) fail(path_ + ": a new material needs youngs_modulus_GPa (and poisson_ratio)");
      if (m.poisson_ratio >= 0.5)
        fail(
            fmt::format("{}.poisson_ratio = {:g}: must be below 0.5 (an incompressible solid has no Hertz "
                        "modulus)",
                        path_, m.poisson_ratio));
      materials[name] = m;
    }
  }
  void balls(std::vector<BallParams>& balls) {
    sections_.insert("ball");
    const toml::node* n = root_.get("ball");
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a || (!a->empty() && !a->is_array_of_tables())) fail("ball: must be an array of tables ([[ball]] entries)");
    balls.assign(a->size(), BallParams{});
    for (size_t i = 0; i < a->size(); ++i) {
      path_ = fmt::format("ball[{}]", i);
      table_ = a->get(i)->as_table();
      known_[path_];
      real("mass_g", balls[i].mass, 1e-3, config_schema::ball_mass_range, "mass of the ball (g)");
      real("diameter_mm", balls[i].diameter, 1e-3, config_schema::ball_diameter_range, "diameter of the ball (mm)");
      text("material", balls[i].material, "material of the ball, for Hertz contacts");
      const toml::node* pos = lookup<double>("position_mm");
      if (pos) {
        const toml::array* a3 = pos->as_array();
        if (!a3 || a3->size() != 3 || !std::all_of(a3->begin(), a3->end(), [](const toml::node& x) {
              return x.is_number() && std::isfinite(x.value<double>().value());
            }))
          fail(path_ + ".position_mm: must be [x, y, z], three finite numbers in mm (vial frame)");
        balls[i].placed = true;
        for (int d = 0; d < 3; ++d) balls[i].position[d] = a3->get(d)->value<double>().value() * 1e-3;
      }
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
  void check_table(const std::string& prefix, const toml::table& t) {
    for (auto&& [k, node] : t) {
      const std::string key(k.str());
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (prefix.empty()) {
        if (key == "ball") {
          if (auto* a = node.as_array())
            for (size_t i = 0; i < a->size(); ++i)
              if (auto* bt = a->get(i)->as_table()) check_keys(fmt::format("ball[{}]", i), *bt);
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

// ---- writing -----------------------------------------------------------------------
class Writer {
 public:
  void section(const std::string& name, const char*) {
    path_ = name;
    current_ = &ensure(root_, name);
  }
  void real(const std::string& key, double& field, double scale, const Bound&, const char*) {
    current_->insert_or_assign(key, field / scale);
  }
  void reals(const std::string& key, std::vector<double>& field, double scale, const char*) {
    if (field.empty()) return;
    toml::array a;
    for (double x : field) a.push_back(x / scale);
    current_->insert_or_assign(key, std::move(a));
  }
  void integer(const std::string& key, int& field, int, const char*) { current_->insert_or_assign(key, field); }
  void integer_u64(const std::string& key, unsigned long long& field, const char*) {
    current_->insert_or_assign(key, static_cast<int64_t>(field));
  }
  void boolean(const std::string& key, bool& field, const char*) { current_->insert_or_assign(key, field); }
  void text(const std::string& key, std::string& field, const char*) {
    if (!field.empty()) current_->insert_or_assign(key, field);
  }
  void choice(const std::string& key, std::string& field, std::initializer_list<const char*>, const char*) {
    current_->insert_or_assign(key, field);
  }
  void ignition_start(const std::string& key, IgnitionStart& field, const char*) {
    current_->insert_or_assign(key, field == IgnitionStart::hardest_hit ? "hardest_hit" : "random");
  }
  void pair(const std::string& name, PairParams& p) {
    toml::table t;
    if (p.form == PairForm::restitution_duration) {
      t.insert("restitution", p.restitution);
      t.insert("contact_duration_us", p.contact_duration / 1e-6);
    } else if (p.form == PairForm::hertz) {
      t.insert("model", "hertz");
      t.insert("restitution", p.restitution);
    } else {
      t.insert("stiffness_N_per_m", p.stiffness);
      t.insert("damping_kg_per_s", p.damping);
    }
    t.insert("friction", p.friction);
    if (p.form != PairForm::hertz) {
      t.insert("tangential_stiffness_ratio", p.tangential_stiffness_ratio);
      t.insert("tangential_damping_ratio", p.tangential_damping_ratio);
    }
    t.insert("rolling_friction", p.rolling_friction);
    if (p.rolling_model == RollingModel::epsd) {
      t.insert("rolling_model", "epsd");
      t.insert("rolling_damping_ratio", p.rolling_damping_ratio);
    }
    if (p.cohesion_energy_density > 0) t.insert("cohesion_energy_density_J_m3", p.cohesion_energy_density);
    current_->insert_or_assign(name, std::move(t));
  }
  void materials(std::map<std::string, Material>& materials) {
    toml::table all;
    for (const auto& [name, m] : materials)
      all.insert(name, toml::table{{"youngs_modulus_GPa", m.youngs_modulus / 1e9}, {"poisson_ratio", m.poisson_ratio}});
    root_.insert_or_assign("materials", std::move(all));
  }
  void balls(std::vector<BallParams>& balls) {
    toml::array a;
    for (auto& b : balls) {
      toml::table t{{"mass_g", b.mass / 1e-3}, {"diameter_mm", b.diameter / 1e-3}, {"material", b.material}};
      if (b.placed) t.insert("position_mm", toml::array{b.position[0] * 1e3, b.position[1] * 1e3, b.position[2] * 1e3});
      a.push_back(std::move(t));
    }
    root_.insert_or_assign("ball", std::move(a));
  }
  void cameras(std::string& cameras_toml) {
    if (cameras_toml.empty()) return;
    toml::table parsed = toml::parse(cameras_toml);
    current_->insert_or_assign("camera", *parsed["camera"].as_array());
  }
  std::string text() const {
    std::ostringstream out;
    out << "# millfire resolved config: every key, defaults filled in\n" << root_ << "\n";
    return out.str();
  }

 private:
  static toml::table& ensure(toml::table& t, const std::string& name) {
    if (!t.contains(name)) t.insert(name, toml::table{});
    return *t[name].as_table();
  }
  toml::table root_;
  toml::table* current_ = &root_;
  std::string path_;
};

// ---- documenting -------------------------------------------------------------------
class Documenter {
 public:
  void section(const std::string& name, const char* doc) {
    path_ = name;
    out_ << fmt::format("\n### [{}]\n{}\n\n| key | default | meaning |\n|---|---|---|\n", name, doc);
  }
  void row(const std::string& key, const std::string& value, const std::string& doc) {
    out_ << fmt::format("| `{}` | {} | {} |\n", key, value, doc);
  }
  void real(const std::string& key, double& f, double scale, const Bound& b, const char* doc) {
    row(key, fmt::format("{:g}", f / scale), std::string(doc) + "; " + bound_text(b));
  }
  void integer(const std::string& key, int& f, int minimum, const char* doc) {
    row(key, std::to_string(f), fmt::format("{}; in [{}, {}]", doc, minimum, largest_integer));
  }
  void reals(const std::string& key, std::vector<double>&, double, const char* doc) { row(key, "[]", doc); }
  void integer_u64(const std::string& key, unsigned long long& f, const char* doc) { row(key, std::to_string(f), doc); }
  void boolean(const std::string& key, bool& f, const char* doc) { row(key, f ? "true" : "false", doc); }
  void text(const std::string& key, std::string& f, const char* doc) { row(key, "\"" + f + "\"", doc); }
  void choice(const std::string& key, std::string& f, std::initializer_list<const char*> allowed, const char* doc) {
    std::string list;
    for (const char* a : allowed) list += std::string(list.empty() ? "" : " \\| ") + a;
    row(key, "\"" + f + "\"", std::string(doc) + ": " + list);
  }
  void ignition_start(const std::string& key, IgnitionStart&, const char* doc) { row(key, "\"random\"", doc); }
  void pair(const std::string& name, PairParams& p) {
    row(name + ".restitution", fmt::format("{:g}", p.restitution),
        "e for this pair type; " + bound_text(config_schema::restitution_range));
    row(name + ".contact_duration_us", fmt::format("{:g}", p.contact_duration / 1e-6),
        "t_c for this pair type (us); " + bound_text(config_schema::contact_duration_range));
    row(name + ".stiffness_N_per_m", "-",
        "raw form: k_n (N/m), instead of e and t_c; " + bound_text(config_schema::stiffness_range));
    row(name + ".damping_kg_per_s", "-",
        "raw form: g_n (kg/s), with stiffness_N_per_m; " + bound_text(config_schema::damping_range));
    row(name + ".model", "\"linear\"",
        "linear \\| hertz: Hertz's law from the two bodies' materials and e, "
        "with restitution only (and Mindlin's tangential spring with friction)");
    row(name + ".friction", fmt::format("{:g}", p.friction),
        "Coulomb coefficient mu of the tangential force; 0 = frictionless (the paper's model); " +
            bound_text(config_schema::friction_range));
    row(name + ".tangential_stiffness_ratio", fmt::format("{:.4g}", p.tangential_stiffness_ratio),
        "k_t / k_n of the tangential spring (linear law); in [0, 1]");
    row(name + ".tangential_damping_ratio", fmt::format("{:g}", p.tangential_damping_ratio),
        "g_t / g_n of the tangential dashpot (linear law); " + bound_text(config_schema::tangential_ratio_range));
    row(name + ".rolling_friction", fmt::format("{:g}", p.rolling_friction),
        "rolling resistance mu_r: a torque mu_r R* F_n against the relative spin (or that torque's limit, "
        "epsd); " +
            bound_text(config_schema::friction_range));
    row(name + ".rolling_model", "\"constant\"",
        "constant \\| epsd: a constant torque (type A), or an elastic-plastic spring-dashpot (k_r = 2.25 mu_r^2 "
        "k_n R*^2) against the relative rolling");
    row(name + ".rolling_damping_ratio", fmt::format("{:g}", p.rolling_damping_ratio),
        "epsd: the rolling dashpot's fraction of critical damping eta_r; " +
            bound_text(config_schema::rolling_damping_range));
    row(name + ".cohesion_energy_density_J_m3", fmt::format("{:g}", p.cohesion_energy_density),
        "SJKR cohesion: an attraction k A over the contact area A while the surfaces overlap (J/m^3); 0 = none; " +
            bound_text(config_schema::cohesion_energy_density_range));
  }
  void materials(std::map<std::string, Material>& materials) {
    section("materials.NAME",
            "elastic constants of a material that vial.material, ball.material or powder.material "
            "names (Hertz contacts only); built in:");
    for (const auto& [name, m] : materials)
      row(name, fmt::format("E = {:g} GPa, nu = {:g}", m.youngs_modulus / 1e9, m.poisson_ratio), "built in");
    row("youngs_modulus_GPa", "-", "Young's modulus E (GPa); " + bound_text(config_schema::youngs_modulus_range));
    row("poisson_ratio", "-", "Poisson's ratio nu; in [0, 0.5)");
  }
  void balls(std::vector<BallParams>& b) {
    section("ball", "array of tables, one [[ball]] per milling ball (default: one)");
    row("mass_g", fmt::format("{:g}", b[0].mass / 1e-3), "mass (g); " + bound_text(config_schema::ball_mass_range));
    row("diameter_mm", fmt::format("{:g}", b[0].diameter / 1e-3),
        "diameter (mm); " + bound_text(config_schema::ball_diameter_range));
    row("material", "\"" + b[0].material + "\"", "material, for Hertz contacts (a name in [materials])");
    row("position_mm", "random",
        "optional start [x, y, z] (mm, vial frame); must lie inside the vial, clear of other balls");
  }
  void cameras(std::string&) {
    row("camera", "top, lateral", "array of tables [[render.camera]]: see docs/rendering.md");
  }
  std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
  std::string path_;
};

MaterialPairModuli moduli_of(const Material& a, const Material& b) {
  auto shear = [](const Material& m) { return m.youngs_modulus / (2 * (1 + m.poisson_ratio)); };
  MaterialPairModuli out;
  out.effective_modulus = 1 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                               (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  out.effective_shear_modulus = 1 / ((2 - a.poisson_ratio) / shear(a) + (2 - b.poisson_ratio) / shear(b));
  return out;
}

// E* and G* of every Hertz pair type, from the materials of its two bodies; with balls of
// several materials, those of each ball pair type per material (ContactParams::ball_materials).
void resolve_hertz_moduli(RunConfig& c) {
  auto material = [&](const std::string& key, const std::string& name) -> const Material& {
    const auto it = c.materials.find(name);
    if (it != c.materials.end()) return it->second;
    std::string list;
    for (const auto& [known, m] : c.materials) list += (list.empty() ? "" : ", ") + known;
    fail(
        fmt::format("{} = \"{}\": unknown material; use one of {}, or add [materials.{}] with youngs_modulus_GPa "
                    "and poisson_ratio",
                    key, name, list, name));
  };
  const Material& vial = material("vial.material", c.vial.material);
  const Material& powder = material("powder.material", c.powder.material);
  const BallParams first_ball = c.balls.empty() ? BallParams{} : c.balls[0];
  for (size_t i = 0; i < c.balls.size(); ++i) material(fmt::format("ball[{}].material", i), c.balls[i].material);
  const Material& ball = material("ball[0].material", first_ball.material);
  bool hertz_ball_pair = false;
  for (int t = 0; t < pair_type_count; ++t) {
    PairParams& p = c.contact.pair[t];
    if (p.form != PairForm::hertz) continue;
    hertz_ball_pair |= has_ball(pair_type_at(t));
    const Material* body[pair_type_count][2] = {
        {&ball, &vial}, {&powder, &vial}, {&ball, &powder}, {&powder, &powder}, {&ball, &ball}};
    const MaterialPairModuli m = moduli_of(*body[t][0], *body[t][1]);
    p.effective_modulus = m.effective_modulus;
    p.effective_shear_modulus = m.effective_shear_modulus;
  }
  // The balls' materials in the order they first appear, ball[0]'s first.
  std::vector<std::string> names;
  std::vector<int> of_ball;
  for (const BallParams& b : c.balls) {
    const auto at = std::find(names.begin(), names.end(), b.material);
    of_ball.push_back(static_cast<int>(at - names.begin()));
    if (at == names.end()) names.push_back(b.material);
  }
  BallMaterials& balls = c.contact.ball_materials;
  balls = BallMaterials{};
  // Only Hertz's law tells the balls' materials apart.
  if (!hertz_ball_pair) return;
  if (names.size() > BallMaterials::max_materials)
    fail(
        fmt::format("ball[{}].material = \"{}\": Hertz's law takes at most {} materials among the balls (they have "
                    "{}); give some balls the same material",
                    std::find(of_ball.begin(), of_ball.end(), BallMaterials::max_materials) - of_ball.begin(),
                    names[BallMaterials::max_materials], BallMaterials::max_materials, names.size()));
  if (names.size() > 1 && c.balls.size() > BallMaterials::max_balls)
    fail(
        fmt::format("ball: Hertz's law with balls of {} materials takes at most {} balls (there are {}); give every "
                    "ball one material, or use fewer balls",
                    names.size(), BallMaterials::max_balls, c.balls.size()));
  balls.of_ball = of_ball;
  for (const std::string& name : names) {
    const Material& m = c.materials.at(name);
    balls.with_vial.push_back(moduli_of(m, vial));
    balls.with_powder.push_back(moduli_of(m, powder));
    balls.with_ball.emplace_back();
    for (const std::string& other : names) balls.with_ball.back().push_back(moduli_of(m, c.materials.at(other)));
  }
}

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

// Probability that a draw of the distribution lies within its truncation bounds.
double kept_fraction(const PowderParams& p, const GrainSizeRange& r) {
  auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  if (p.distribution == SizeDistribution::normal)
    return phi((r.largest - p.diameter) / p.diameter_sd) - phi((r.smallest - p.diameter) / p.diameter_sd);
  const double s = std::log(p.geometric_sd), m = std::log(p.diameter);
  return phi((std::log(r.largest) - m) / s) - phi((std::log(r.smallest) - m) / s);
}

void validate_grain_sizes(const PowderParams& p) {
  const std::string name = size_distribution_name(p.distribution);
  auto only_for = [&](bool given, const char* key, SizeDistribution d1, SizeDistribution d2) {
    if (given && p.distribution != d1 && p.distribution != d2)
      fail(fmt::format("powder.{}: only for size_distribution = \"{}\"{} (it is \"{}\")", key,
                       size_distribution_name(d1),
                       d1 == d2 ? "" : fmt::format(" or \"{}\"", size_distribution_name(d2)), name));
  };
  using SD = SizeDistribution;
  only_for(p.diameter_sd > 0, "diameter_sd_mm", SD::normal, SD::normal);
  only_for(p.geometric_sd > 0, "geometric_sd", SD::lognormal, SD::lognormal);
  only_for(p.min_diameter > 0, "min_diameter_mm", SD::normal, SD::lognormal);
  only_for(p.max_diameter > 0, "max_diameter_mm", SD::normal, SD::lognormal);
  only_for(!p.table_diameters.empty(), "table_diameters_mm", SD::table, SD::table);
  only_for(!p.table_number_fractions.empty(), "table_number_fractions", SD::table, SD::table);
  if (p.distribution == SD::normal && p.diameter_sd == 0)
    fail("powder.diameter_sd_mm: size_distribution = \"normal\" needs a standard deviation > 0");
  if (p.distribution == SD::lognormal && !(p.geometric_sd > 1))
    fail("powder.geometric_sd: size_distribution = \"lognormal\" needs a geometric standard deviation > 1");
  if (p.distribution == SD::table) {
    if (p.table_diameters.empty() || p.table_diameters.size() != p.table_number_fractions.size())
      fail(
          fmt::format("powder.table_diameters_mm: size_distribution = \"table\" needs as many diameters as "
                      "table_number_fractions ({} and {})",
                      p.table_diameters.size(), p.table_number_fractions.size()));
    double sum = 0;
    for (size_t k = 0; k < p.table_diameters.size(); ++k) {
      if (p.table_diameters[k] == 0) fail("powder.table_diameters_mm: every diameter must be > 0");
      sum += p.table_number_fractions[k];
    }
    if (!(sum > 0)) fail("powder.table_number_fractions: must not all be 0");
    return;
  }
  if (p.distribution == SD::monodisperse) return;
  const GrainSizeRange r = grain_size_range(p);
  if (!(r.smallest > 0))
    fail(fmt::format("powder.min_diameter_mm: the distribution reaches {:g} mm; give min_diameter_mm > 0",
                     r.smallest * 1e3));
  if (!(r.largest > r.smallest))
    fail(fmt::format("powder.max_diameter_mm = {:g}: must be above min_diameter_mm = {:g}", r.largest * 1e3,
                     r.smallest * 1e3));
  const double kept = kept_fraction(p, r);
  if (!(kept >= 1e-3))
    fail(
        fmt::format("powder.min_diameter_mm, max_diameter_mm: only {:.2g} of the {} distribution's draws fall between "
                    "{:g} and {:g} mm; widen them or move diameter_mm between them",
                    kept, name, r.smallest * 1e3, r.largest * 1e3));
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

std::string resolved_config_toml(const RunConfig& config) {
  RunConfig copy = config;
  Writer writer;
  config_schema::visit(writer, copy);
  return writer.text();
}

std::string config_reference_markdown() {
  RunConfig defaults;
  Documenter doc;
  config_schema::visit(doc, defaults);
  return "# Config reference\n\nGenerated by `millfire keys` from the one list of keys in "
         "`core/model/config_schema.hpp`. Units "
         "are in the key names; every key is optional (the default is the paper's case).\n" +
         doc.text();
}

std::vector<std::string> config_warnings(const RunConfig& c) {
  std::vector<std::string> out;
  const double largest_grain = grain_size_range(c.powder).largest;
  if (c.reaction.enabled && c.powder.count > 1 && c.reaction.ignition_distance < largest_grain)
    out.push_back(
        fmt::format("reaction.ignition_distance_mm = {:g} is below the largest grain's diameter ({:g} mm): "
                    "touching grains whose radii add up to more never ignite each other",
                    c.reaction.ignition_distance * 1e3, largest_grain * 1e3));
  for (const auto& check : contact_duration_checks(c))
    if (c.run.time_step > check.contact_duration / 10 * (1 + 1e-9))  // t_c = 10 dt exactly is fine
      out.push_back(
          fmt::format("run.time_step_s = {:g} is above t_c/10 = {:.3g} s for contact.{}: expect a few % error "
                      "in its restitution and duration",
                      c.run.time_step, check.contact_duration / 10, check.pair_name));
  return out;
}

void validate(const RunConfig& c) {
  if (c.motion.model == "table") make_vial_motion(c.motion);  // the table read and checked, as a run reads it
  const double Rv = 0.5 * c.vial.diameter, Lh = 0.5 * c.vial.length;
  if (c.balls.empty() && c.powder.count == 0) fail("ball, powder.count: nothing to simulate; add a [[ball]] or powder");
  for (size_t i = 0; i < c.balls.size(); ++i)
    if (0.5 * c.balls[i].diameter >= std::min(Rv, Lh))
      fail(fmt::format(
          "ball[{}].diameter_mm = {:g}: the ball does not fit in the vial (diameter {:g} mm, length {:g} mm)", i,
          c.balls[i].diameter * 1e3, c.vial.diameter * 1e3, c.vial.length * 1e3));
  for (size_t i = 0; i < c.balls.size(); ++i) {
    const auto& b = c.balls[i];
    if (!b.placed) continue;
    const double a = 0.5 * b.diameter;
    if (std::hypot(b.position[1], b.position[2]) + a > Rv || std::fabs(b.position[0]) + a > Lh)
      fail(
          fmt::format("ball[{}].position_mm: the ball overlaps the vial wall; move it inside (radius {:g} mm, "
                      "half-length {:g} mm)",
                      i, Rv * 1e3, Lh * 1e3));
    for (size_t j = 0; j < i; ++j) {
      const auto& o = c.balls[j];
      if (!o.placed) continue;
      const double d =
          std::hypot(b.position[0] - o.position[0], b.position[1] - o.position[1], b.position[2] - o.position[2]);
      if (d < a + 0.5 * o.diameter)
        fail(
            fmt::format("ball[{}].position_mm: overlaps ball[{}] (centres {:g} mm apart, radii sum {:g} mm); "
                        "move them apart",
                        i, j, d * 1e3, (a + 0.5 * o.diameter) * 1e3));
    }
  }
  validate_grain_sizes(c.powder);
  const GrainSizeRange grains = grain_size_range(c.powder);
  if (c.powder.count > 0 && 0.5 * grains.largest >= std::min(Rv, Lh))
    fail(fmt::format("powder.diameter_mm: a grain of {:g} mm does not fit in the vial", grains.largest * 1e3));
  // Rough capacity check: random placement cannot exceed ~30 % volume fraction.
  double solid = 0;
  for (auto& b : c.balls) solid += M_PI / 6 * std::pow(b.diameter, 3);
  if (c.powder.distribution == SizeDistribution::monodisperse) {
    solid += c.powder.count * M_PI / 6 * std::pow(c.powder.diameter, 3);
  } else if (c.powder.count > 0) {
    // The grains' volume from their draws (from a million of them, scaled, for more).
    PowderParams sample = c.powder;
    sample.count = std::min(c.powder.count, 1000000);
    double drawn = 0;
    for (double d : grain_diameters(sample, c.run.seed)) drawn += M_PI / 6 * d * d * d;
    solid += drawn * (static_cast<double>(c.powder.count) / sample.count);
  }
  const double vial_volume = M_PI * Rv * Rv * c.vial.length;
  if (solid > 0.3 * vial_volume)
    fail(
        fmt::format("powder.count = {}: bodies fill {:.0f} % of the vial, too much for an overlap-free start "
                    "(at most 30 %); use fewer or smaller grains or a larger vial",
                    c.powder.count, 100 * solid / vial_volume));
  if (c.motion.model == "table" && c.motion.table_file.empty())
    fail("motion.table_file: the table model needs a CSV file (t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad)");

  // The neighbour list's grid numbers its cells with an int, and its rows live in memory.
  if (c.powder.count > 0) {
    const double cells = neighbor_grid_cells(c), entries = neighbor_list_entries(c);
    if (cells > 2e9)
      fail(
          fmt::format("neighbors.skin_mm = {:g}: the neighbour grid's cells of {:.3g} mm (interaction radius + skin) "
                      "would number {:.3g} over the vial, more than 2e9; raise neighbors.skin_mm",
                      c.neighbors.skin * 1e3, (interaction_radius_of(c) + c.neighbors.skin) * 1e3, cells));
    if (entries * 4 > 32e9)
      fail(
          fmt::format("neighbors.skin_mm = {:g}: each grain would list about {:.3g} neighbours, {:.3g} GB for the "
                      "list; lower neighbors.skin_mm (or reaction.ignition_distance_mm)",
                      c.neighbors.skin * 1e3, entries / c.powder.count, entries * 4 / 1e9));
  }
  const double steps = c.run.end_time / c.run.time_step;
  if (steps > 1e12)
    fail(
        fmt::format("run.end_time_s = {:g}: {:.3g} steps of run.time_step_s = {:g}, more than any run can take "
                    "(1e12); shorten the run",
                    c.run.end_time, steps, c.run.time_step));
  // dt against the shortest contact duration of every pair type (docs/model.md section 4).
  for (const auto& check : contact_duration_checks(c)) {
    if (c.run.time_step > check.contact_duration / 5 * (1 + 1e-9))
      fail(fmt::format(
          "run.time_step_s = {:g}: too large for contact.{} (t_c = {:.3g} s{}); dt must be <= t_c/5 = {:.3g} "
          "s: lower time_step_s or {}",
          c.run.time_step, check.pair_name, check.contact_duration,
          check.hertz ? fmt::format(" for a {:g} m/s Hertz impact", hertz_check_speed) : "", check.contact_duration / 5,
          check.hertz ? "give the bodies softer materials (a lower youngs_modulus_GPa)" : "raise contact_duration_us"));
    // The dashpot is explicit: a step must not take away more than the velocity it damps,
    // dt g_n/m* <= 1 (it is unstable beyond 2).
    const double damping_rate = check.damping / check.reduced_mass;
    if (c.run.time_step * damping_rate > 1 + 1e-9)
      fail(
          fmt::format("run.time_step_s = {:g}: too large for the damping of contact.{} (g_n/m* = {:.3g} 1/s); "
                      "dt must be <= m*/g_n = {:.3g} s: lower time_step_s, or give contact.{} a higher restitution "
                      "or a lower damping_kg_per_s",
                      c.run.time_step, check.pair_name, damping_rate, 1 / damping_rate, check.pair_name));
    // A linear law's spring must outgrow the cohesion, whose pull grows as 2 pi r k d at
    // small overlap: k_n of the lightest bodies against the widest contact.
    const PairParams& p = c.contact[check.type];
    const double cohesion_stiffness = 2 * M_PI * check.widest_contact_radius * p.cohesion_energy_density;
    if (p.form != PairForm::hertz && cohesion_stiffness >= check.stiffness)
      fail(fmt::format(
          "contact.{}.cohesion_energy_density_J_m3 = {:g}: the cohesion's pull grows faster with the overlap "
          "({:.3g} N/m) than the spring's push (k_n = {:.3g} N/m), so the contact would not hold the bodies "
          "apart; it must be below {:.3g}, or use model = \"hertz\"",
          check.pair_name, p.cohesion_energy_density, cohesion_stiffness, check.stiffness,
          check.stiffness / (2 * M_PI * check.widest_contact_radius)));
  }
  if (c.reaction.enabled) {
    const auto& r = c.reaction;
    if (r.maximum_temperature <= r.initial_temperature)
      fail("reaction.maximum_temperature_K: must exceed initial_temperature_K");
    if (r.ignition_temperature <= r.initial_temperature)
      fail(
          "reaction.ignition_temperature_K: must exceed initial_temperature_K (or a fresh particle would ignite its "
          "neighbours)");
    if (r.ignition_temperature > r.maximum_temperature)
      fail(fmt::format(
          "reaction.ignition_temperature_K = {:g}: above maximum_temperature_K = {:g}, so no particle could "
          "ever ignite another; raise maximum_temperature_K (docs/model.md section 6)",
          r.ignition_temperature, r.maximum_temperature));
    if (c.powder.count == 0) fail("reaction.enabled: there is no powder to react; set powder.count or enabled = false");
  }
  if (c.render.end_time <= c.render.start_time) fail("render.end_time_s: must be after render.start_time_s");
}

}  // namespace millfire
