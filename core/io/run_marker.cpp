#include "io/run_marker.hpp"

#include <zlib.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/exclusive_file.hpp"

namespace millfire {

namespace fs = std::filesystem;

namespace {

constexpr const char* format_line = "millfire run directory, format 1";
constexpr std::uintmax_t largest_marker = 64u << 20;

const char* state_name(RunState s) {
  return s == RunState::writing ? "writing" : s == RunState::whole ? "whole" : "replaced";
}

std::string checksum_of(const std::string& text) {
  const uLong crc =
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size()));
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08lx", crc & 0xffffffffUL);
  return hex;
}

// A listed name stays inside its directory: relative, no "..", no empty part.
bool inside(const std::string& name) {
  if (name.empty() || name.front() == '/') return false;
  std::istringstream parts(name);
  for (std::string part; std::getline(parts, part, '/');)
    if (part.empty() || part == "." || part == "..") return false;
  return name.back() != '/';
}

}  // namespace

std::optional<RunMarker> read_run_marker(const fs::path& dir) {
  std::string text;
  try {
    text = read_regular_file(dir / run_marker_name, largest_marker);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const size_t last = text.rfind("checksum ");
  if (last == std::string::npos || (last && text[last - 1] != '\n')) return std::nullopt;
  if (text.substr(last) != "checksum " + checksum_of(text.substr(0, last)) + "\n") return std::nullopt;
  std::istringstream lines(text.substr(0, last));
  std::string line;
  if (!std::getline(lines, line) || line != format_line) return std::nullopt;
  RunMarker m;
  if (!std::getline(lines, line)) return std::nullopt;
  if (line == "state writing")
    m.state = RunState::writing;
  else if (line == "state whole")
    m.state = RunState::whole;
  else if (line == "state replaced")
    m.state = RunState::replaced;
  else
    return std::nullopt;
  while (std::getline(lines, line)) {
    const bool file = line.rfind("file ", 0) == 0, kept = line.rfind("kept ", 0) == 0;
    if ((!file && !kept) || !inside(line.substr(5))) return std::nullopt;
    (file ? m.files : m.kept).push_back(line.substr(5));
  }
  return m;
}

void write_run_marker(const fs::path& dir, const RunMarker& marker) {
  std::string text = std::string(format_line) + "\nstate " + state_name(marker.state) + "\n";
  for (const std::string& f : marker.files) text += "file " + f + "\n";
  for (const std::string& f : marker.kept) text += "kept " + f + "\n";
  text += "checksum " + checksum_of(text) + "\n";
  write_file_atomically(dir / run_marker_name, text);
}

std::vector<std::string> files_within(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::none, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::file_status st = it->symlink_status(ec);
    if (fs::is_directory(st)) continue;  // not followed when a link: a link is a file here
    const std::string name = it->path().lexically_relative(dir).generic_string();
    if (name != run_marker_name) found.push_back(name);
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<std::string> links_within(const fs::path& dir) {
  std::vector<std::string> links;
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(dir, ec))) return {"."};
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::none, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->is_symlink(ec)) links.push_back(it->path().lexically_relative(dir).generic_string());
  return links;
}

std::vector<std::string> unlisted_files(const fs::path& dir, const RunMarker& marker) {
  const std::set<std::string> listed(marker.files.begin(), marker.files.end());
  std::vector<std::string> unlisted;
  for (const std::string& f : files_within(dir))
    if (!listed.count(f)) unlisted.push_back(f);
  return unlisted;
}

void record_in_run(const fs::path& dir, const std::vector<std::string>& files) {
  std::optional<RunMarker> m = read_run_marker(dir);
  if (!m) return;  // not a run millfire wrote: nothing of it is removed later anyway
  std::set<std::string> listed(m->files.begin(), m->files.end());
  for (const std::string& f : files)
    if (inside(f)) listed.insert(f);
  m->files.assign(listed.begin(), listed.end());
  write_run_marker(dir, *m);
}

void record_in_enclosing_run(const fs::path& file) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(file, ec);
  if (ec) return;
  for (fs::path dir = absolute.parent_path(); dir.has_relative_path(); dir = dir.parent_path())
    if (fs::exists(fs::symlink_status(dir / run_marker_name, ec))) {
      if (read_run_marker(dir)) record_in_run(dir, {absolute.lexically_relative(dir).generic_string()});
      return;
    }
}

bool remove_millfire_files(const fs::path& dir, const RunMarker& marker) {
  std::error_code ec;
  std::vector<std::string> removed = marker.files;
  if (marker.state == RunState::writing) {  // a staging: everything in it is
                                            // millfire's but the kept
    const std::set<std::string> kept(marker.kept.begin(), marker.kept.end());
    removed.clear();
    for (const std::string& f : files_within(dir))
      if (!kept.count(f)) removed.push_back(f);
  }
  std::set<fs::path> folders;
  for (const std::string& f : removed) {
    fs::remove(dir / f, ec);  // a link is removed, never what it points to
    for (fs::path p = fs::path(f).parent_path(); !p.empty(); p = p.parent_path()) folders.insert(dir / p);
  }
  // The deepest folders first: each goes only when empty.
  std::vector<fs::path> order(folders.begin(), folders.end());
  std::sort(order.begin(), order.end(), [](const fs::path& a, const fs::path& b) {
    return std::distance(a.begin(), a.end()) > std::distance(b.begin(), b.end());
  });
  for (const fs::path& p : order)
    if (fs::is_directory(fs::symlink_status(p, ec)) && fs::is_empty(p, ec)) fs::remove(p, ec);
  fs::remove(dir / run_marker_name, ec);
  if (fs::is_empty(dir, ec)) fs::remove(dir, ec);
  return !fs::exists(fs::symlink_status(dir, ec));
}

}  // namespace millfire
