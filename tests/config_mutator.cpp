// The mutations of tests/config_fuzz_test.cpp: toml++ is host code, kept out of a test
// file that nvcc compiles.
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

  std::string mutate(const std::string& original) {
    const int kind = pick(10);
    if (kind >= 8) return mutate_text(original);
    toml::table root = toml::parse(original);
    std::vector<Leaf> leaves;
    std::vector<toml::table*> tables;
    collect_leaves(root, leaves, tables);
    if (leaves.empty()) return mutate_text(original);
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
    return text_of(root);
  }

 private:
  std::string mutate_text(std::string text) {
    if (text.empty()) return "x";
    const size_t at = static_cast<size_t>(pick(static_cast<int>(text.size())));
    switch (pick(3)) {
      case 0: return text.substr(0, at);  // cut short
      case 1: return text.insert(at, 1, "=[]\"#\x01\xff"[pick(7)]);  // a stray byte
      default: {  // a line doubled (a duplicate key or table)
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

std::vector<std::string> config_mutants(const std::vector<std::string>& originals, int count, unsigned seed) {
  Mutator mutator(seed);
  std::vector<std::string> mutants;
  for (int k = 0; k < count; ++k) mutants.push_back(mutator.mutate(originals[static_cast<size_t>(k) % originals.size()]));
  return mutants;
}

}  // namespace millfire::test
