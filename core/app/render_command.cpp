#include "app/render_command.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "io/run_marker.hpp"
#include "io/vtp_writer.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "model/toml_nesting.hpp"
#include "model/vial_motion.hpp"
#include "run/footage_observer.hpp"

namespace millfire {

namespace fs = std::filesystem;

int rerender_run(const RerenderOptions& o) {
  if (!footage_available())
    throw std::runtime_error("this build has no renderer (configure with MILLFIRE_ENABLE_RENDER=ON)");
  if (const auto links = links_within(o.run_dir); !links.empty())
    throw std::runtime_error(fmt::format("{}: {} is a symbolic link, and millfire makes none; remove it",
                                         o.run_dir.string(), links.front()));
  const fs::path config_file = o.run_dir / "config.resolved.toml";
  if (!fs::exists(config_file))
    throw std::runtime_error(
        fmt::format("{}: not a millfire run directory (no config.resolved.toml)", o.run_dir.string()));
  const fs::path collection = o.run_dir / "snapshots.pvd";
  if (!fs::exists(collection))
    throw std::runtime_error(
        fmt::format("{}: the run saved no snapshots (output.snapshot_interval_ms = 0, or it did "
                    "not finish)",
                    o.run_dir.string()));
  std::string text = read_text_file(config_file.string());
  if (!o.cameras_file.empty()) {                                               // replace the run's cameras
    const std::string cameras_text = read_text_file(o.cameras_file.string());  // a regular file, at most 1 MiB
    refuse_deep_toml_nesting(cameras_text, o.cameras_file.string());
    toml::table cams;
    try {
      cams = toml::parse(cameras_text, o.cameras_file.string());
    } catch (const toml::parse_error& e) {
      throw ConfigError(fmt::format("config error: {}: not valid TOML: {}", o.cameras_file.string(), e.description()));
    }
    const toml::array* list = cams["camera"].as_array();
    if (!list) list = cams["render"]["camera"].as_array();
    if (!list) throw ConfigError(fmt::format("config error: {}: needs [[camera]] entries", o.cameras_file.string()));
    toml::table root = toml::parse(text);
    root["render"].as_table()->insert_or_assign("camera", *list);
    std::ostringstream out;
    out << root;
    text = out.str();
  }
  RunConfig config = parse_config(text, config_file.string());
  config.render.enabled = true;
  config.render.movies = o.movies;
  config.render.start_time = 0;
  config.render.end_time = 1e30;
  const fs::path out = o.out_dir.empty() ? o.run_dir / "rerender" : o.out_dir;
  fs::create_directories(out);
  const auto motion = make_vial_motion(config.motion);
  auto footage = make_footage_observer(config, *motion, out);
  std::ifstream pvd(collection);
  const std::regex entry("file=\"([^\"]+)\"");
  int rendered = 0;
  for (std::string line; std::getline(pvd, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, entry)) continue;
    // A snapshot is one of the run's own: snapshots/NAME.vtp, never a path out of the run.
    const fs::path name = m[1].str();
    if (name.is_absolute() || name.parent_path() != "snapshots" || name.extension() != ".vtp")
      throw std::runtime_error(
          fmt::format("{}: entry \"{}\" is not one of the run's snapshots (snapshots/NAME.vtp); "
                      "the collection is damaged",
                      collection.string(), name.string()));
    const HostState state = read_vtp_snapshot(o.run_dir / m[1].str());
    const size_t grains = state.powder_radius.size(), balls = state.ball_radius.size();
    if (grains != static_cast<size_t>(config.powder.count) || balls != config.balls.size())
      throw std::runtime_error(fmt::format("{}: {} grains and {} ball(s), where the run's config has {} and {}",
                                           (o.run_dir / m[1].str()).string(), grains, balls, config.powder.count,
                                           config.balls.size()));
    footage->observe(state, motion->at(state.time));
    ++rendered;
  }
  if (rendered == 0)
    throw std::runtime_error(fmt::format("{}: lists no snapshot; the collection is damaged", collection.string()));
  footage->finish(out);
  if (o.out_dir.empty()) {  // the frames went into the run: its marker lists them
    std::vector<std::string> written;
    for (const std::string& f : files_within(out)) written.push_back("rerender/" + f);
    record_in_run(o.run_dir, written);
  }
  return rendered;
}

}  // namespace millfire
