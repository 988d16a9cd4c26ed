// Mutated configs never crash the validator and never get past it silently wrong: 1500
// mutants of the shipped configs (seeded), each a value replaced by an edge (0, -1, nan,
// inf, 5e-324, 1e300, a string, a list, a table), a key deleted, misspelt or added, or the
// text cut, doubled or given a stray byte, must either parse or be refused with a
// ConfigError whose message is one line that starts "config error:". Two in 25 go
// through `millfire check` too (exit code 0 or 2, one line on stderr), and a few of the
// small case's mutants that pass are run for 2 ms (exit 0, or 4 with one line if they
// diverge). The counts are printed; docs/reliability.md quotes them.
#include <toml++/toml.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"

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

TEST(ConfigFuzz, EveryMutantParsesOrGetsOneCleanLine) {
  const std::vector<std::string> shipped = {"paper_case.toml", "small_test.toml", "scaling_5e4.toml",
                                            "scaling_5e5.toml", "scaling_2e6.toml"};
  std::vector<std::string> originals;
  for (const auto& name : shipped) originals.push_back(read_text_file(source_file("configs/" + name)));
  ScratchDir scratch;
  Mutator mutator(20261215);
  constexpr int mutants = 1500;
  int valid = 0, refused = 0, crashes = 0, cli_checked = 0, cli_bad = 0, runs = 0, runs_bad = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < mutants; ++k) {
    const size_t which = static_cast<size_t>(k) % originals.size();
    const std::string text = mutator.mutate(originals[which]);
    bool ok = false;
    RunConfig parsed;
    try {
      parsed = parse_config(text, "mutant.toml");
      ok = true;
      ++valid;
    } catch (const ConfigError& e) {
      const std::string message = e.what();
      ++refused;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "mutant " << k << ": " << message;
      EXPECT_EQ(message.rfind("config error:", 0), 0u) << "mutant " << k << ": " << message;
    } catch (const std::exception& e) {
      ++crashes;
      ADD_FAILURE() << "mutant " << k << " of " << shipped[which] << ": not a ConfigError: " << e.what() << "\n"
                    << text;
    }
    if (k % 25 == 0 || k % 25 == 6) {  // the binary as a user meets it (the paper's case and the small one)
      const fs::path file = scratch.path() / "mutant.toml";
      write_text(file, text);
      const CommandResult r = run_cli("check " + quoted(file.string()), scratch.path());
      ++cli_checked;
      const bool clean = (r.exit_code == 0 && ok) ||
                         (r.exit_code == 2 && !ok && std::count(r.err.begin(), r.err.end(), '\n') == 1);
      if (!clean) ++cli_bad;
      EXPECT_TRUE(clean) << "mutant " << k << ": exit " << r.exit_code << ", stderr: " << r.err;
      // A small-case mutant that passed and stays small: run it briefly.
      const bool small = parsed.powder.count <= 2000 && parsed.run.time_step >= 1e-6;
      if (ok && which == 1 && small && runs < 8) {
        const fs::path run = scratch.path() / ("run" + std::to_string(runs));
        const CommandResult rr = run_cli("run " + quoted(file.string()) + " --until 0.002 --quiet --set render.enabled=false"
                                         " --set settling.max_time_s=0.002 --out " + quoted(run.string()),
                                         scratch.path());
        ++runs;
        const bool sound = rr.exit_code == 0 ||
                           (rr.exit_code == 4 && std::count(rr.err.begin(), rr.err.end(), '\n') == 1);
        if (!sound) ++runs_bad;
        EXPECT_TRUE(sound) << "mutant " << k << " run: exit " << rr.exit_code << ", stderr: " << rr.err;
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("config fuzz: %d mutants (seed 20261215): %d valid, %d refused with one line, %d crashes; "
              "%d through `millfire check` (%d not clean), %d run for 2 ms (%d not sound); %.1f s\n",
              mutants, valid, refused, crashes, cli_checked, cli_bad, runs, runs_bad, seconds);
  EXPECT_GT(refused, mutants / 3);
  EXPECT_GT(valid, mutants / 20);
  EXPECT_GT(runs, 3);
}

}  // namespace
}  // namespace millfire::test
