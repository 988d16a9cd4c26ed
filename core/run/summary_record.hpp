#pragma once
// A run's summary as a binary record (io/binary_archive.hpp): what a sweep keeps of each
// finished run in OUT/runs/, and what its processes send one another.
#include "io/binary_archive.hpp"
#include "run/run_summary.hpp"

namespace millfire {

void put_summary(ArchiveWriter& out, const RunSummary& s);
RunSummary get_summary(ArchiveReader& in);

}  // namespace millfire
