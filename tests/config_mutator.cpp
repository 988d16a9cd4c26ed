// The mutations of tests/config_fuzz_test.cpp: toml++ is host code, kept out of a test
// file that nvcc compiles. Values at edges, wrong types, keys deleted, misspelt or added,
// text cut or given stray bytes, headers and values nested deep, cameras with an edge
// value, and table motions with a damaged table.
#include "config_mutator.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <random>
#include <sstream>

namespace millfire::test {
namespace {

struct Leaf {
  toml::table* parent;
  std::string key;
};

void collect_leaves(toml::table& t, std::vector<Leaf>& leaves, std::vector<toml::table*>& tables) {
  tables.push_back(&t);
  for (auto&& [key, node] : t) {
    if (auto* sub = node.as_table()) {
      collect_leaves(*sub, leaves, tables);
    } else if (auto* list = node.as_array(); list && list->is_array_of_tables()) {
      for (auto& element : *list) collect_leaves(*element.as_table(), leaves, tables);
    } else {
      leaves.push_back({&t, std::string(key.str())});
    }
  }
}

std::string text_of(const toml::table& t) {
  std::ostringstream out;
  out << t;
  return out.str();
}

class Mutator {
 public:
  explicit Mutator(unsigned seed) : rng_(seed) {}

  ConfigMutant mutate(const std::string& original) {
    const int kind = pick(13);
    if (kind == 8 || kind == 9) return {mutate_text(original), ""};
    if (kind == 10) return {nest_deeply(original), ""};
    toml::table root = toml::parse(original);
    if (kind == 11) return {with_a_camera(root), ""};
    if (kind == 12) return with_a_motion_table(root);
    std::vector<Leaf> leaves;
    std::vector<toml::table*> tables;
    collect_leaves(root, leaves, tables);
    if (leaves.empty()) return {mutate_text(original), ""};
    const Leaf leaf = leaves[pick(static_cast<int>(leaves.size()))];
    toml::table& t = *leaf.parent;
    switch (kind) {
      case 0:
      case 1:
      case 2: {  // an edge value in place of a number
        static const double edges[] = {0.0, -1.0, 1e300, -1e300, 5e-324, 1e-300, 2147483648.0, 1e18, 0.5, 1e6};
        const double base = t[leaf.key].value<double>().value_or(1.0);
        const int e = pick(14);
        double v = e < 10 ? edges[e] : e == 10 ? std::nan("") : e == 11 ? INFINITY : e == 12 ? -INFINITY : 1e3 * base;
        if (e == 13 && t[leaf.key].is_integer()) {
          t.insert_or_assign(leaf.key, static_cast<int64_t>(pick(2) ? -7 : 3000000000LL));
        } else {
          t.insert_or_assign(leaf.key, v);
        }
        break;
      }
      case 3: {  // a value of another type
        const int k = pick(4);
        if (k == 0) t.insert_or_assign(leaf.key, "fast");
        if (k == 1) t.insert_or_assign(leaf.key, true);
        if (k == 2) t.insert_or_assign(leaf.key, toml::array{1, 2});
        if (k == 3) t.insert_or_assign(leaf.key, toml::table{{"x", 1}});
        break;
      }
      case 4:  // a key deleted
        t.erase(leaf.key);
        break;
      case 5: {  // a key misspelt or given another unit
        static const char* suffixes[] = {"_m", "_kg", "s", "x"};
        const std::string renamed = leaf.key + suffixes[pick(4)];
        t.get(leaf.key)->visit([&](auto&& value) { t.insert_or_assign(renamed, value); });  // a copy
        t.erase(leaf.key);
        break;
      }
      case 6: {  // an unknown key in some table
        toml::table& into = *tables[pick(static_cast<int>(tables.size()))];
        into.insert_or_assign("unexpected_key", 1.5);
        break;
      }
      default: {  // an integer where a float is, or a huge count
        t.insert_or_assign(leaf.key, static_cast<int64_t>(pick(2) ? 0 : 9000000000000LL));
        break;
      }
    }
    return {text_of(root), ""};
  }

 private:
  double edge() {
    static const double edges[] = {0.0, -1.0, 1e300, 5e-324, 1e-300, 2147483648.0, 0.5, 1e6, 179.5, 8193};
    const int e = pick(12);
    return e < 10 ? edges[e] : e == 10 ? std::nan("") : INFINITY;
  }
  // A table header or a value nested past any config (or just within the bound).
  std::string nest_deeply(const std::string& original) {
    const int depth = 20 + pick(60);
    if (pick(2)) {
      std::string header = "[deep";
      for (int k = 0; k < depth; ++k) header += ".deep";
      return original + "\n" + header + "]\nx = 1\n";
    }
    return original + "\n[run]\ndeep = " + std::string(static_cast<size_t>(depth), '[') + "1" +
           std::string(static_cast<size_t>(depth), ']') + "\n";
  }
  // A camera with one key at an edge.
  std::string with_a_camera(toml::table& root) {
    static const char* keys[] = {"fov_deg",   "fps",        "width_px",
                                 "height_px", "exposure_s", "gain",
                                 "ambient",   "diffuse",    "motion_blur_subframes",
                                 "position_m"};
    const std::string key = keys[pick(10)];
    toml::table camera{{"preset", pick(2) ? "top" : "lateral"}};
    if (key == "position_m")
      camera.insert_or_assign(key, toml::array{edge(), 0.0, 0.1});
    else if (key == "width_px" || key == "height_px" || key == "motion_blur_subframes")
      camera.insert_or_assign(key, static_cast<int64_t>(pick(2) ? 0 : 100000));
    else
      camera.insert_or_assign(key, edge());
    if (!root.contains("render")) root.insert("render", toml::table{});
    root["render"].as_table()->insert_or_assign("camera", toml::array{camera});
    return text_of(root);
  }
  // A table motion whose table (motion_table.csv beside the config) is damaged one way.
  ConfigMutant with_a_motion_table(toml::table& root) {
    std::vector<std::string> rows = {"t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad"};
    for (int k = 0; k < 16; ++k)
      rows.push_back(std::to_string(k / (16 * 14.58)) + "," + std::to_string(0.01 * std::sin(2 * M_PI * k / 16)) +
                     ",0,0,0,0,0");
    switch (pick(6)) {
      case 0:
        rows.resize(static_cast<size_t>(1 + pick(4)));
        break;  // too few rows
      case 1:
        std::swap(rows[3], rows[7]);
        break;  // unsorted
      case 2:
        rows[static_cast<size_t>(1 + pick(16))] = "nan,0,0,0,0,0,0";
        break;  // a row of nan
      case 3:
        rows[static_cast<size_t>(1 + pick(16))] += ",0";
        break;  // a column too many
      case 4:
        rows[static_cast<size_t>(1 + pick(16))].replace(0, 1, "x");
        break;  // a bad cell
      default:
        break;  // whole
    }
    std::string csv;
    for (const std::string& r : rows) csv += r + "\n";
    if (pick(4) == 0) csv = mutate_text(csv);  // cut short, a stray byte or a doubled line
    toml::table* motion = root["motion"].as_table();
    motion->insert_or_assign("model", "table");
    motion->insert_or_assign("table_file", "motion_table.csv");
    return {text_of(root), csv};
  }
  std::string mutate_text(std::string text) {
    if (text.empty()) return "x";
    const size_t at = static_cast<size_t>(pick(static_cast<int>(text.size())));
    switch (pick(3)) {
      case 0:
        return text.substr(0, at);  // cut short
      case 1:
        return text.insert(at, 1, "=[]\"#\x01\xff"[pick(7)]);  // a stray byte
      default: {                                               // a line doubled (a duplicate key or table)
        const size_t start = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
        const size_t end = text.find('\n', at);
        const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
        return text.insert(start, line + "\n");
      }
    }
  }
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  std::mt19937 rng_;
};

}  // namespace

std::vector<ConfigMutant> config_mutants(const std::vector<std::string>& originals, int count, unsigned seed) {
  Mutator mutator(seed);
  std::vector<ConfigMutant> mutants;
  for (int k = 0; k < count; ++k)
    mutants.push_back(mutator.mutate(originals[static_cast<size_t>(k) % originals.size()]));
  return mutants;
}

}  // namespace millfire::test
