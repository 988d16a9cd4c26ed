#pragma once
// Named points in the steps that finish and commit a run's files, where a test can stop the
// process: with MILLFIRE_TEST_KILL_AT=NAME in the environment the process dies there by
// SIGKILL (as a power cut would); with MILLFIRE_TEST_TERM_AT=NAME its process group is sent
// SIGTERM there, the first time it passes (as `kill -TERM -- -PGID` would). Without them a
// point costs one comparison.
namespace millfire {

void kill_point(const char* name);

}  // namespace millfire
