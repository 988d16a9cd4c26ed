// The CLI end to end on configs/small_test.toml: `millfire run` writes a complete run
// directory, and `millfire check` accepts (and reproduces) the resolved config.
#include <gtest/gtest.h>

#include "cli_support.hpp"
#include "test_paths.hpp"

namespace millfire::test {
namespace {

TEST(Cli, RunWritesACompleteRunDirectoryAndTheResolvedConfigRoundTrips) {
  ScratchDir scratch;
  const fs::path out = scratch.path() / "run";
  const CommandResult r =
      run_cli("run " + quoted(source_file("configs/small_test.toml")) + " --out " + quoted(out.string()) +
                  " --threads 2 --quiet",
              scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* name : {"summary.json", "trajectory.csv", "impacts.csv", "config.resolved.toml", "snapshots.pvd"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  const std::string summary = read_text(out / "summary.json");
  EXPECT_NE(summary.find("\"complete\": true"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"particles\": 300"), std::string::npos) << summary;
  for (const auto& entry : fs::recursive_directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
  // Rows were written: a header and at least one row per 0.1 ms of the 20 ms run.
  const std::string trajectory = read_text(out / "trajectory.csv");
  EXPECT_GE(std::count(trajectory.begin(), trajectory.end(), '\n'), 200);
  // Every snapshot the collection names exists.
  const std::string pvd = read_text(out / "snapshots.pvd");
  size_t at = 0, named = 0;
  while ((at = pvd.find("file=\"", at)) != std::string::npos) {
    at += 6;
    const std::string file = pvd.substr(at, pvd.find('"', at) - at);
    EXPECT_TRUE(fs::is_regular_file(out / file)) << file;
    ++named;
  }
  EXPECT_GE(named, 4u);

  const fs::path resolved = out / "config.resolved.toml";
  const CommandResult check = run_cli("check " + quoted(resolved.string()), scratch.path());
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_TRUE(check.err.empty()) << check.err;
  // Resolving the resolved config changes nothing.
  EXPECT_EQ(check.out, read_text(resolved));
}

TEST(Cli, UnknownBackendIsRefused) {
  ScratchDir scratch;
  const CommandResult r = run_cli("run " + quoted(source_file("configs/small_test.toml")) + " --out " +
                                      quoted((scratch.path() / "run").string()) + " --backend nosuch --quiet",
                                  scratch.path());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("nosuch"), std::string::npos) << r.err;
}

// libgomp reads its environment before main: the binary's defaults (a bounded spin, then
// sleep; unbound threads) hold only because it starts itself again with them set; a
// binding the environment names wins, and is not undone by a second start.
TEST(Cli, OpenmpDefaultsReachTheRuntimeUnlessTheEnvironmentSaysOtherwise) {
  ScratchDir scratch;
  const std::string bare = "env -u OMP_PROC_BIND -u OMP_PLACES -u GOMP_CPU_AFFINITY -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT";
  const CommandResult defaults = run_cli("backends", scratch.path(), bare);
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  if (defaults.out.find("openmp:") == std::string::npos) GTEST_SKIP() << "no OpenMP backend: " << defaults.out;
  EXPECT_NE(defaults.out.find("proc_bind false"), std::string::npos) << defaults.out;
  EXPECT_NE(defaults.out.find("OMP_WAIT_POLICY=passive"), std::string::npos) << defaults.out;
  EXPECT_NE(defaults.out.find("GOMP_SPINCOUNT=10000"), std::string::npos) << defaults.out;
  const CommandResult chosen = run_cli("backends", scratch.path(), bare + " OMP_PROC_BIND=close");
  EXPECT_NE(chosen.out.find("proc_bind close"), std::string::npos) << chosen.out;
  // As many threads as with the defaults: no second start inherited a pinned mask.
  const size_t at = defaults.out.find("up to ");
  const std::string threads = defaults.out.substr(at, defaults.out.find(" threads", at) - at);
  EXPECT_NE(chosen.out.find(threads + " threads"), std::string::npos) << chosen.out;
}

// The probe starts every backend compiled in and runs a kernel whose answer it checks.
TEST(Cli, ProbeRunsAKernelOnEveryBackend) {
  ScratchDir scratch;
  const CommandResult r = run_cli("backends --probe --threads 2", scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string list = r.out.substr(0, r.out.find('\n'));
  for (const char* backend : {"serial", "openmp", "cuda"}) {
    if (list.find(backend) == std::string::npos) continue;
    const std::string line = std::string("probe: ") + backend;
    const size_t at = r.out.find(line);
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_NE(r.out.substr(at, r.out.find('\n', at) - at).find(" ok "), std::string::npos) << r.out;
  }
}

// docs/config.md is `millfire keys` verbatim: a changed default or a new key without the
// regenerated reference fails here (regenerate: build/core/millfire keys > docs/config.md).
TEST(Cli, ConfigReferenceInDocsIsCurrent) {
  ScratchDir scratch;
  const CommandResult r = run_cli("keys", scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, read_text(source_file("docs/config.md")))
      << "docs/config.md is stale: regenerate it with `millfire keys > docs/config.md`";
}

}  // namespace
}  // namespace millfire::test
