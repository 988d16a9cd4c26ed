// Mutated configs never crash the validator and never get past it silently wrong: 1500
// mutants of the shipped configs (seeded), each a value replaced by an edge (0, -1, nan,
// inf, 5e-324, 1e300, a string, a list, a table), a key deleted, misspelt or added, the
// text cut, doubled or given a stray byte, a header or value nested 20-80 levels, a camera
// with one key at an edge, or a table motion with a damaged table, must either parse (its
// cameras too) or be refused with a ConfigError whose message is one line that starts
// "config error:". Two in 25 go through `millfire check` too (exit code 0 or 2, one line on
// stderr), and a few of the small case's mutants that pass are run for 2 ms (exit 0, or 4
// with one line if they diverge). The counts are printed; docs/reliability.md quotes them.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "config_mutator.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "run/footage_observer.hpp"

namespace millfire::test {
namespace {

TEST(ConfigFuzz, EveryMutantParsesOrGetsOneCleanLine) {
  const std::vector<std::string> shipped = {"paper_case.toml", "small_test.toml", "scaling_5e4.toml",
                                            "scaling_5e5.toml", "scaling_2e6.toml"};
  std::vector<std::string> originals;
  for (const auto& name : shipped) originals.push_back(read_text_file(source_file("configs/" + name)));
  ScratchDir scratch;
  constexpr int mutants = 1500;
  const std::vector<ConfigMutant> texts = config_mutants(originals, mutants, 20261215);
  int valid = 0, refused = 0, crashes = 0, cli_checked = 0, cli_bad = 0, runs = 0, runs_bad = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < mutants; ++k) {
    const size_t which = static_cast<size_t>(k) % originals.size();
    const ConfigMutant& mutant = texts[static_cast<size_t>(k)];
    if (!mutant.motion_table.empty()) write_text(scratch.path() / "motion_table.csv", mutant.motion_table);
    const std::string text = with_paths_from(mutant.toml, scratch.path());  // the table beside the config
    bool ok = false;
    RunConfig parsed;
    try {
      parsed = parse_config(text, "mutant.toml");
      check_cameras(parsed);  // as `check` and `run` check them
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
      write_text(file, mutant.toml);
      const CommandResult r = run_cli("check " + quoted(file.string()), scratch.path());
      ++cli_checked;
      const bool clean =
          (r.exit_code == 0 && ok) || (r.exit_code == 2 && !ok && std::count(r.err.begin(), r.err.end(), '\n') == 1);
      if (!clean) ++cli_bad;
      EXPECT_TRUE(clean) << "mutant " << k << ": exit " << r.exit_code << ", stderr: " << r.err;
      // A small-case mutant that passed and stays small: run it briefly.
      const bool small = parsed.powder.count <= 2000 && parsed.run.time_step >= 1e-6;
      if (ok && which == 1 && small && runs < 8) {
        const fs::path run = scratch.path() / ("run" + std::to_string(runs));
        const CommandResult rr = run_cli("run " + quoted(file.string()) +
                                             " --until 0.002 --quiet --set render.enabled=false"
                                             " --set settling.max_time_s=0.002 --out " +
                                             quoted(run.string()),
                                         scratch.path());
        ++runs;
        const bool sound =
            rr.exit_code == 0 || (rr.exit_code == 4 && std::count(rr.err.begin(), rr.err.end(), '\n') == 1);
        if (!sound) ++runs_bad;
        EXPECT_TRUE(sound) << "mutant " << k << " run: exit " << rr.exit_code << ", stderr: " << rr.err;
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "config fuzz: %d mutants (seed 20261215): %d valid, %d refused with one line, %d crashes; "
      "%d through `millfire check` (%d not clean), %d run for 2 ms (%d not sound); %.1f s\n",
      mutants, valid, refused, crashes, cli_checked, cli_bad, runs, runs_bad, seconds);
  EXPECT_GT(refused, mutants / 3);
  EXPECT_GT(valid, mutants / 20);
  EXPECT_GT(runs, 3);
}

}  // namespace
}  // namespace millfire::test
