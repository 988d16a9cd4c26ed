#include "io/vtp_writer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace millfire {

void write_vtp_snapshot(const std::filesystem::path& path, const HostState& s) {
  const size_t np = s.powder_radius.size(), nb = s.ball_radius.size(), n = np + nb;
  std::string out;
  out.reserve(n * 96 + 1024);
  auto append = [&](const std::string& x) { out += x; };
  auto append_vectors = [&](const std::vector<double>& v, size_t count) {  // one xyz row each
    for (size_t i = 0; i < count; ++i)
      append(fmt::format("{:.9g} {:.9g} {:.9g}\n", v[3 * i], v[3 * i + 1], v[3 * i + 2]));
  };
  append(
      fmt::format("<?xml version=\"1.0\"?>\n<!-- millfire snapshot, vial frame, SI units; time_s={:.9g} -->\n"
                  "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
                  "<FieldData><DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">{:.12g}"
                  "</DataArray></FieldData>\n"
                  "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\">\n<Points>\n"
                  "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
                  s.time, s.time, n, n));
  append_vectors(s.powder_position, np);
  append_vectors(s.ball_position, nb);
  append("</DataArray>\n</Points>\n<PointData Scalars=\"temperature\">\n");
  append("<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n");
  for (size_t i = 0; i < np; ++i) append(fmt::format("{:.9g}\n", s.powder_radius[i]));
  for (size_t b = 0; b < nb; ++b) append(fmt::format("{:.9g}\n", s.ball_radius[b]));
  append("</DataArray>\n<DataArray type=\"Float64\" Name=\"temperature\" format=\"ascii\">\n");
  for (size_t i = 0; i < np; ++i) append(fmt::format("{:.9g}\n", s.temperature[i]));
  for (size_t b = 0; b < nb; ++b)
    append(s.ball_temperature.size() == nb ? fmt::format("{:.9g}\n", s.ball_temperature[b]) : std::string("298\n"));
  append("</DataArray>\n<DataArray type=\"Float64\" Name=\"ignition_time\" format=\"ascii\">\n");
  for (size_t i = 0; i < np; ++i) append(fmt::format("{:.9g}\n", s.ignition_time[i]));
  for (size_t b = 0; b < nb; ++b) append("-1\n");
  if (s.powder_velocity.size() == 3 * np && s.ball_velocity.size() == 3 * nb) {
    append("</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    append_vectors(s.powder_velocity, np);
    append_vectors(s.ball_velocity, nb);
  }
  if (s.powder_spin.size() == 3 * np && s.ball_spin.size() == 3 * nb) {
    append(
        "</DataArray>\n<DataArray type=\"Float64\" Name=\"angular_velocity\" NumberOfComponents=\"3\" "
        "format=\"ascii\">\n");
    append_vectors(s.powder_spin, np);
    append_vectors(s.ball_spin, nb);
  }
  if (s.powder_dissipated.size() == 3 * np && s.ball_dissipated.size() == 3 * nb) {
    // Each body's shares of its contacts' dissipation (kernels/dissipation.hpp): a grain's is
    // its mechanical dose.
    append("</DataArray>\n<DataArray type=\"Float64\" Name=\"dose_J\" format=\"ascii\">\n");
    auto dose = [&](const std::vector<double>& d, size_t count) {
      for (size_t i = 0; i < count; ++i) append(fmt::format("{:.9g}\n", d[3 * i] + d[3 * i + 1] + d[3 * i + 2]));
    };
    dose(s.powder_dissipated, np);
    dose(s.ball_dissipated, nb);
  }
  if (s.powder_stress.size() == 2 * np) {
    // Each grain's closed stress events (kernels/stress_events.hpp); -1 for the balls.
    append("</DataArray>\n<DataArray type=\"Int32\" Name=\"stress_events\" format=\"ascii\">\n");
    for (size_t i = 0; i < np; ++i) append(fmt::format("{:.0f}\n", s.powder_stress[2 * i]));
    for (size_t b = 0; b < nb; ++b) append("-1\n");
  }
  append("</DataArray>\n<DataArray type=\"Int32\" Name=\"body\" format=\"ascii\">\n");
  for (size_t i = 0; i < np; ++i) append("0\n");
  for (size_t b = 0; b < nb; ++b) append("1\n");
  append("</DataArray>\n</PointData>\n<Verts>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (size_t i = 0; i < n; ++i) append(fmt::format("{}\n", i));
  append("</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (size_t i = 0; i < n; ++i) append(fmt::format("{}\n", i + 1));
  append("</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  write_file_atomically(path, out);
}

void write_pvd_collection(const std::filesystem::path& path,
                          const std::vector<std::pair<double, std::string>>& entries) {
  std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (auto& [t, file] : entries)
    out += fmt::format("<DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", t, file);
  out += "</Collection>\n</VTKFile>\n";
  write_file_atomically(path, out);
}

HostState read_vtp_snapshot(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open snapshot");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  auto section = [&](const std::string& opening) {
    const size_t a = text.find(opening);
    if (a == std::string::npos)
      throw std::runtime_error(path.string() + ": not a millfire snapshot (no " + opening + ")");
    const size_t b = text.find('>', a) + 1, e = text.find("</DataArray>", b);
    std::vector<double> values;
    std::istringstream s(text.substr(b, e - b));
    double x;
    while (s >> x) values.push_back(x);
    return values;
  };
  HostState h;
  const auto time = section("Name=\"TIME\"");
  const auto points = section("NumberOfComponents=\"3\"");
  const auto radius = section("Name=\"radius\""), temperature = section("Name=\"temperature\""),
             ignition = section("Name=\"ignition_time\""), body = section("Name=\"body\"");
  // Every array as long as the bodies, every value a number: a truncated or edited file is
  // refused here, never read past its end.
  const size_t n = body.size();
  auto damaged = [&](const std::string& what) {
    return std::runtime_error(path.string() + ": damaged snapshot: " + what);
  };
  if (time.size() != 1 || !std::isfinite(time[0])) throw damaged("no time");
  if (points.size() != 3 * n) throw damaged(fmt::format("{} bodies but {} coordinates", n, points.size()));
  for (const auto* a : {&radius, &temperature, &ignition})
    if (a->size() != n) throw damaged(fmt::format("{} bodies but an array of {} values", n, a->size()));
  const bool has_velocity = text.find("Name=\"velocity\"") != std::string::npos;
  const auto velocity = has_velocity ? section("Name=\"velocity\"") : std::vector<double>(3 * n);
  if (velocity.size() != 3 * n) throw damaged(fmt::format("{} bodies but {} velocity components", n, velocity.size()));
  for (const auto* a : {&points, &radius, &temperature, &ignition, &body, &velocity})
    if (!std::all_of(a->begin(), a->end(), [](double x) { return std::isfinite(x); }))
      throw damaged("a value that is not a finite number");
  h.time = time[0];
  for (size_t i = 0; i < n; ++i) {
    const bool ball = body[i] > 0.5;
    auto& pos = ball ? h.ball_position : h.powder_position;
    pos.insert(pos.end(), points.begin() + 3 * i, points.begin() + 3 * i + 3);
    if (has_velocity) {
      auto& vel = ball ? h.ball_velocity : h.powder_velocity;
      vel.insert(vel.end(), velocity.begin() + 3 * i, velocity.begin() + 3 * i + 3);
    }
    (ball ? h.ball_radius : h.powder_radius).push_back(radius[i]);
    if (!ball) {
      h.temperature.push_back(temperature[i]);
      h.ignition_time.push_back(ignition[i]);
    }
  }
  return h;
}

}  // namespace millfire
