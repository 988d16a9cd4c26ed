#include "run/checkpoint.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "io/binary_archive.hpp"
#include "io/exclusive_file.hpp"
#include "io/run_marker.hpp"
#include "io/sealed_record.hpp"
#include "io/staged_directory.hpp"
#include "model/config.hpp"

namespace millfire {

namespace fs = std::filesystem;

namespace {

constexpr int checkpoint_format = 11;  // 4: sealed (io/sealed_record.hpp); 5: the engine's fields by name; 6:
                                       // dissipation; 7: its frictional part; 8: the frame work; 9: the grains'
                                       // frictional parts and stress events; 10: the impacts' trapped grains;
                                       // 11: the bodies' temperatures with the heat
constexpr std::uintmax_t largest_checkpoint = std::uintmax_t{64} << 30;
constexpr const char* magic = "millfire checkpoint";

// A table of named arrays: the names, then the arrays in their order.
template <class T>
void put(ArchiveWriter& out, const std::map<std::string, T>& table) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.push_back(entry.first);
  out.put(names);
  for (const auto& entry : table) out.put(entry.second);
}
template <class T>
void get(ArchiveReader& in, std::map<std::string, T>& table) {
  std::vector<std::string> names;
  in.get(names);
  table.clear();
  for (const std::string& name : names) in.get(table[name]);
  if (table.size() != names.size()) throw ArchiveCorrupt("a field is named twice");
}

void put(ArchiveWriter& out, const EngineCheckpoint& e) {
  out.put(e.step);
  put(out, e.reals);
  put(out, e.integers);
  put(out, e.counters);
  const NeighborListState& n = e.neighbors;
  out.put(n.built_from), out.put(n.escaped);
  out.put(n.drift[0]), out.put(n.drift[1]), out.put(n.drift[2]);
  out.put(n.builds), out.put(n.escapes_checked), out.put(n.rows_moved), out.put(n.kept_by_escape_check);
}
void get(ArchiveReader& in, EngineCheckpoint& e) {
  in.get(e.step);
  get(in, e.reals);
  get(in, e.integers);
  get(in, e.counters);
  NeighborListState& n = e.neighbors;
  in.get(n.built_from), in.get(n.escaped);
  in.get(n.drift[0]), in.get(n.drift[1]), in.get(n.drift[2]);
  in.get(n.builds), in.get(n.escapes_checked), in.get(n.rows_moved), in.get(n.kept_by_escape_check);
}

// The impacts as columns.
void put(ArchiveWriter& out, const std::vector<ImpactEvent>& impacts) {
  std::vector<double> times_in, times_out, speeds_in, speeds_out, dissipated, powder_dissipated, tangential;
  std::vector<int> balls, walls, other_balls, trapped;
  for (const ImpactEvent& e : impacts) {
    times_in.push_back(e.time_in), times_out.push_back(e.time_out);
    speeds_in.push_back(e.normal_speed_in), speeds_out.push_back(e.normal_speed_out);
    dissipated.push_back(e.dissipated), powder_dissipated.push_back(e.powder_dissipated);
    tangential.push_back(e.tangential_dissipated);
    balls.push_back(e.ball), walls.push_back(e.wall), other_balls.push_back(e.other_ball);
    trapped.push_back(e.trapped_grains);
  }
  out.put(times_in), out.put(times_out), out.put(speeds_in), out.put(speeds_out), out.put(balls), out.put(walls);
  out.put(other_balls), out.put(dissipated), out.put(powder_dissipated), out.put(tangential), out.put(trapped);
}
void get(ArchiveReader& in, std::vector<ImpactEvent>& impacts) {
  std::vector<double> times_in, times_out, speeds_in, speeds_out, dissipated, powder_dissipated, tangential;
  std::vector<int> balls, walls, other_balls, trapped;
  in.get(times_in), in.get(times_out), in.get(speeds_in), in.get(speeds_out), in.get(balls), in.get(walls);
  in.get(other_balls), in.get(dissipated), in.get(powder_dissipated), in.get(tangential), in.get(trapped);
  const size_t n = times_in.size();
  if (times_out.size() != n || speeds_in.size() != n || speeds_out.size() != n || balls.size() != n ||
      walls.size() != n || other_balls.size() != n || dissipated.size() != n || powder_dissipated.size() != n ||
      tangential.size() != n || trapped.size() != n)
    throw ArchiveCorrupt("the impacts' columns differ in length");
  impacts.resize(n);
  for (size_t k = 0; k < n; ++k) {
    ImpactEvent& e = impacts[k];
    e.time_in = times_in[k], e.time_out = times_out[k];
    e.normal_speed_in = speeds_in[k], e.normal_speed_out = speeds_out[k];
    e.dissipated = dissipated[k], e.powder_dissipated = powder_dissipated[k];
    e.tangential_dissipated = tangential[k], e.trapped_grains = trapped[k];
    e.ball = balls[k], e.wall = walls[k], e.other_ball = other_balls[k];
  }
}

// FNV-1a, 64 bits.
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace

std::string checkpoint_writer_id() {
  return fmt::format("millfire {}.{}.{}, checkpoint format {}", MILLFIRE_VERSION_MAJOR, MILLFIRE_VERSION_MINOR,
                     MILLFIRE_VERSION_PATCH, checkpoint_format);
}

std::uint64_t config_fingerprint(const RunConfig& config) { return fnv1a(resolved_config_toml(config)); }

std::string checkpoint_bytes(const RunCheckpoint& c) {
  ArchiveWriter out;
  out.put(std::string(magic));
  out.put(c.written_by);
  out.put(c.config_fingerprint);
  out.put(c.config_source);
  out.put(c.end_time), out.put(c.render), out.put(c.backend);
  put(out, c.engine);
  out.put(c.settling.steps), out.put(c.settling.settling_time), out.put(c.settling.kinetic_energy_per_body);
  out.put(c.settling.converged), out.put(c.settle_wall_seconds);
  put(out, c.impacts);
  out.put(c.outputs);
  out.put(std::string(magic));  // the end: a file cut short lacks it
  return sealed(out.bytes());
}

namespace {

// A writer's name as millfire writes one ("millfire 1.2.3, checkpoint format 4"), or words
// that say it is not one: a damaged name is never printed raw.
std::string printable_writer(const std::string& writer) {
  const bool printable =
      writer.size() <= 80 && writer.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789., ") == std::string::npos;
  return printable ? writer : std::string("an unknown writer (its name is damaged)");
}

// A checkpoint whose header names another writer (an older format has no seal) is refused
// as that, not as damaged.
void refuse_another_version(const fs::path& file, const std::string& bytes) {
  std::string found, writer;
  try {
    ArchiveReader in(bytes);
    in.get(found);
    in.get(writer);
  } catch (const ArchiveCorrupt&) {
    return;
  }
  if (found != magic || writer == checkpoint_writer_id() || printable_writer(writer) != writer)
    return;  // damaged, or a writer's name that is not one (never printed raw)
  throw CheckpointRefused(
      fmt::format("{}: written by {}, and this is {}: resume it with that version, or run "
                  "the config again",
                  file.string(), writer, checkpoint_writer_id()));
}

}  // namespace

RunCheckpoint read_checkpoint(const fs::path& file) {
  std::string bytes;
  try {
    bytes = read_regular_file(file, largest_checkpoint);
  } catch (const std::exception& e) {
    throw CheckpointRefused(std::string(e.what()) + "; resume from an earlier copy or run the config again");
  }
  RunCheckpoint c;
  try {
    std::string body;
    try {  // the seal is checked before any byte is used: a flipped bit is refused, never resumed
      body = unsealed(bytes);
    } catch (const ArchiveCorrupt&) {
      refuse_another_version(file, bytes);  // the header alone, to say who wrote it
      throw;
    }
    ArchiveReader in(body);
    if (in.get<std::string>() != magic) throw ArchiveCorrupt("not a millfire checkpoint");
    in.get(c.written_by);
    if (c.written_by != checkpoint_writer_id())
      throw CheckpointRefused(
          fmt::format("{}: written by {}, and this is {}: resume it with that version, or run "
                      "the config again",
                      file.string(), printable_writer(c.written_by), checkpoint_writer_id()));
    in.get(c.config_fingerprint);
    in.get(c.config_source);
    in.get(c.end_time), in.get(c.render), in.get(c.backend);
    get(in, c.engine);
    in.get(c.settling.steps), in.get(c.settling.settling_time), in.get(c.settling.kinetic_energy_per_body);
    in.get(c.settling.converged), in.get(c.settle_wall_seconds);
    get(in, c.impacts);
    in.get(c.outputs);
    if (in.get<std::string>() != magic || !in.at_end()) throw ArchiveCorrupt("it does not end as a checkpoint ends");
  } catch (const ArchiveCorrupt& e) {
    throw CheckpointRefused(
        fmt::format("{}: damaged ({}); resume from an earlier copy or run the config again", file.string(), e.what()));
  }
  return c;
}

namespace {

// The run's summary.json says "complete": true.
bool summary_says_complete(const fs::path& dir) {
  try {
    return read_regular_file(dir / "summary.json", 1u << 20).find("\"complete\": true") != std::string::npos;
  } catch (const std::exception&) {
    return false;
  }
}

// A staging whose run wrote its last file (summary.json) and was killed before its commit
// takes the run directory's place now, as that commit would have. Returns whether one did.
bool commit_finished_stagings(const fs::path& run_dir) {
  for (const Staging& s : stagings_beside(run_dir)) {
    if (s.running || s.state == RunState::replaced) continue;
    if (!fs::exists(fs::symlink_status(s.path / "summary.json"))) continue;
    if (summary_says_complete(s.path)) fs::remove(s.path / checkpoint_file_name);
    commit_finished_staging(run_dir, s.path);
    return true;
  }
  return false;
}

}  // namespace

ResumePoint find_resume_point(const fs::path& run_dir) {
  remove_replaced_runs(run_dir);
  ResumePoint best;
  best.finished_staging = commit_finished_stagings(run_dir);
  std::vector<fs::path> candidates;
  if (fs::exists(fs::symlink_status(run_dir / checkpoint_file_name))) candidates.push_back(run_dir);
  for (const Staging& s : stagings_beside(run_dir)) {
    if (s.state == RunState::replaced || !fs::exists(fs::symlink_status(s.path / checkpoint_file_name))) continue;
    if (s.running)
      throw CheckpointRefused(
          fmt::format("--resume {}: process {} is still writing it; stop that run first", run_dir.string(), s.pid));
    candidates.push_back(s.path);
  }
  if (candidates.empty()) {
    if (best.finished_staging) return best;
    throw CheckpointRefused(
        summary_says_complete(run_dir)
            ? fmt::format("--resume {}: the run there is finished; nothing to go on with", run_dir.string())
            : fmt::format("--resume {}: no checkpoint there or beside it (a run writes one every "
                          "output.checkpoint_interval_s and when Ctrl-C or SIGTERM stops it)",
                          run_dir.string()));
  }
  bool found = false;
  for (const fs::path& dir : candidates) {
    RunCheckpoint c = read_checkpoint(dir / checkpoint_file_name);
    if (!found || c.engine.step > best.checkpoint.engine.step) {
      best.directory = dir;
      best.checkpoint = std::move(c);
      found = true;
    }
  }
  best.finished_staging = false;
  if (const auto links = links_within(best.directory); !links.empty())
    throw CheckpointRefused(
        fmt::format("--resume {}: {} in the run is a symbolic link, and millfire makes none; "
                    "remove it",
                    run_dir.string(), links.front()));
  return best;
}

}  // namespace millfire
