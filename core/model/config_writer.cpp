// The resolved config: every key that applies, defaults filled in, so that a run directory
// says exactly what ran and reading it back gives the same run.
#include <toml++/toml.h>

#include <sstream>
#include <string>
#include <vector>

#include "model/config.hpp"
#include "model/config_schema.hpp"

namespace millfire {
namespace {

using config_schema::Applies;
using config_schema::Bound;

class Writer {
 public:
  void section(const std::string& name, const char*) { current_ = &ensure(root_, name); }
  bool given(const std::string&) const { return false; }

  void real(const std::string& key, double& field, double scale, const Bound&, const char*, const Applies& a = {}) {
    if (written(a, field == 0)) current_->insert_or_assign(key, field / scale);
  }
  void reals(const std::string& key, std::vector<double>& field, double scale, const char*) {
    if (field.empty()) return;
    toml::array values;
    for (double x : field) values.push_back(x / scale);
    current_->insert_or_assign(key, std::move(values));
  }
  void integer(const std::string& key, int& field, int, const char*) { current_->insert_or_assign(key, field); }
  void integer_u64(const std::string& key, unsigned long long& field, const char*) {
    current_->insert_or_assign(key, static_cast<int64_t>(field));
  }
  void boolean(const std::string& key, bool& field, const char*) { current_->insert_or_assign(key, field); }
  void text(const std::string& key, std::string& field, const char*) {
    if (!field.empty()) current_->insert_or_assign(key, field);
  }
  void choice(const std::string& key, std::string& field, std::initializer_list<const char*> allowed, const char*,
              const Applies& a = {}) {
    if (written(a, field == *allowed.begin())) current_->insert_or_assign(key, field);
  }
  void point(const std::string& key, double (&field)[3], bool& given, double scale, const char*, const char*) {
    if (given) current_->insert_or_assign(key, toml::array{field[0] / scale, field[1] / scale, field[2] / scale});
  }
  void ignition_start(const std::string& key, IgnitionStart& field, const char*) {
    current_->insert_or_assign(key, field == IgnitionStart::hardest_hit ? "hardest_hit"
                                    : field == IgnitionStart::dose      ? "dose"
                                                                        : "random");
  }

  template <class Body>
  void table(const std::string& name, Body&& body) {
    toml::table* outer = current_;
    current_ = &ensure(*outer, name);
    body();
    current_ = outer;
  }
  template <class T, class Body>
  void named_tables(const std::string& name, const char*, std::map<std::string, T>& entries, Body&& body) {
    toml::table* outer = current_;
    toml::table& all = ensure(root_, name);
    for (auto& [entry, value] : entries) {
      current_ = &ensure(all, entry);
      body(value);
    }
    current_ = outer;
  }
  template <class T, class Body>
  void table_array(const std::string& name, const char*, std::vector<T>& entries, Body&& body) {
    toml::table* outer = current_;
    toml::array tables;
    for (T& entry : entries) {
      toml::table t;
      current_ = &t;
      body(entry);
      tables.push_back(std::move(t));
    }
    root_.insert_or_assign(name, std::move(tables));
    current_ = outer;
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
  static bool written(const Applies& a, bool off) { return a.holds && !(a.left_out_when_off && off); }
  static toml::table& ensure(toml::table& t, const std::string& name) {
    if (!t.contains(name)) t.insert(name, toml::table{});
    return *t[name].as_table();
  }
  toml::table root_;
  toml::table* current_ = &root_;
};

}  // namespace

std::string resolved_config_toml(const RunConfig& config) {
  RunConfig copy = config;
  Writer writer;
  config_schema::visit(writer, copy);
  return writer.text();
}

}  // namespace millfire
