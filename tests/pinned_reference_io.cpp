#include "pinned_reference_io.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <fstream>
#include <stdexcept>

namespace millfire::test {
namespace {

std::vector<double> numbers(const toml::table& t, const std::string& key, const std::filesystem::path& file) {
  const toml::array* a = t[key].as_array();
  if (!a) throw std::runtime_error(file.string() + ": no array " + key);
  std::vector<double> out;
  for (const auto& x : *a) {
    const auto v = x.value<double>();
    if (!v) throw std::runtime_error(file.string() + ": " + key + " holds a value that is not a number");
    out.push_back(*v);
  }
  return out;
}

double number(const toml::table& t, const std::string& key, const std::filesystem::path& file) {
  const auto v = t[key].value<double>();
  if (!v) throw std::runtime_error(file.string() + ": no number " + key);
  return *v;
}

const toml::table& section(const toml::table& t, const std::string& key, const std::filesystem::path& file) {
  const toml::table* s = t[key].as_table();
  if (!s) throw std::runtime_error(file.string() + ": no [" + key + "]");
  return *s;
}

PinnedState state_of(const toml::table& s, const std::filesystem::path& file) {
  return {numbers(s, "powder_position_m", file), numbers(s, "powder_velocity_m_per_s", file),
          numbers(s, "ball_position_m", file), numbers(s, "ball_velocity_m_per_s", file)};
}

// 17 significant digits: every double read back exactly.
std::string array(const std::vector<double>& v) {
  std::string out = "[";
  for (size_t k = 0; k < v.size(); ++k) out += fmt::format("{}{:.17g}", k ? (k % 3 ? ", " : ",\n  ") : "\n  ", v[k]);
  return out + "\n]";
}

std::string state_text(const PinnedState& s) {
  return fmt::format(
      "powder_position_m = {}\npowder_velocity_m_per_s = {}\nball_position_m = {}\n"
      "ball_velocity_m_per_s = {}\n",
      array(s.powder_position), array(s.powder_velocity), array(s.ball_position), array(s.ball_velocity));
}

}  // namespace

PinnedReference read_pinned_reference(const std::filesystem::path& file) {
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(file.string() + ": " + std::string(e.description()));
  }
  PinnedReference r;
  const toml::table& c = section(t, "case", file);
  r.name = c["name"].value_or(std::string());
  r.config_toml = c["config"].value_or(std::string());
  r.table_csv = c["motion_table_csv"].value_or(std::string());
  r.start_step = c["start_step"].value_or(0L);
  r.steps = c["steps"].value_or(0L);
  if (r.config_toml.empty() || r.steps <= 0)
    throw std::runtime_error(file.string() + ": [case] needs config and steps");
  const toml::table& s = section(t, "start", file);
  r.start = state_of(s, file);
  r.powder_force = numbers(s, "powder_force_N", file);
  r.ball_force = numbers(s, "ball_force_N", file);
  r.kinetic = number(s, "kinetic_energy_J", file);
  r.gravitational = number(s, "gravitational_energy_J", file);
  r.elastic = number(s, "elastic_energy_J", file);
  const toml::table& e = section(t, "end", file);
  r.end = state_of(e, file);
  r.end_kinetic = number(e, "kinetic_energy_J", file);
  r.end_gravitational = number(e, "gravitational_energy_J", file);
  r.end_elastic = number(e, "elastic_energy_J", file);
  return r;
}

void write_pinned_reference(const std::filesystem::path& file, const PinnedReference& r,
                            const std::vector<std::string>& header) {
  std::string out;
  for (const auto& line : header) out += "#" + std::string(line.empty() ? "" : " ") + line + "\n";
  out += fmt::format("\n[case]\nname = \"{}\"\nstart_step = {}\nsteps = {}\nconfig = '''\n{}'''\n", r.name,
                     r.start_step, r.steps, r.config_toml);
  if (!r.table_csv.empty()) out += fmt::format("motion_table_csv = '''\n{}'''\n", r.table_csv);
  out += "\n[start]\n" + state_text(r.start);
  out += fmt::format("powder_force_N = {}\nball_force_N = {}\n", array(r.powder_force), array(r.ball_force));
  out += fmt::format("kinetic_energy_J = {:.17g}\ngravitational_energy_J = {:.17g}\nelastic_energy_J = {:.17g}\n",
                     r.kinetic, r.gravitational, r.elastic);
  out += "\n[end]\n" + state_text(r.end);
  out += fmt::format("kinetic_energy_J = {:.17g}\ngravitational_energy_J = {:.17g}\nelastic_energy_J = {:.17g}\n",
                     r.end_kinetic, r.end_gravitational, r.end_elastic);
  std::ofstream f(file);
  f << out;
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace millfire::test
