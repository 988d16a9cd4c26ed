#include "model/vial_motion.hpp"

#include <fmt/format.h>

#include <Eigen/Sparse>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "model/config.hpp"

namespace millfire {

Eigen::Isometry3d RigidKinematics::pose() const {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = orientation;
  p.translation() = position;
  return p;
}

namespace {

Eigen::Matrix3d rotation_z(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// Clamp arm pivoting about a vertical axis through a fulcrum at the lab origin, vial centre
// at arm length R, vial axis tangent to the arc: yaw psi = psi0 sin(wt) with R psi0 the
// axial stroke, plus z = Az sin(2wt + phi) for the figure-eight. In vial components the
// frame terms are A = (R psi'', R psi'^2, z''), W = (0, 0, psi'), dW = (0, 0, psi'').
class Spex8000Motion final : public VialMotion {
 public:
  explicit Spex8000Motion(const MotionParams& p)
      : w_(2 * M_PI * p.frequency), R_(p.arm_length), psi0_(p.stroke_amplitude / p.arm_length),
        Az_(p.vertical_amplitude), phi_(p.vertical_phase) {}
  RigidKinematics at(double t) const override {
    const double psi = psi0_ * std::sin(w_ * t), dpsi = psi0_ * w_ * std::cos(w_ * t),
                 ddpsi = -psi0_ * w_ * w_ * std::sin(w_ * t);
    const double arg = 2 * w_ * t + phi_;
    const Eigen::Vector3d radial(std::cos(psi), std::sin(psi), 0), tangent(-std::sin(psi), std::cos(psi), 0);
    RigidKinematics k;
    k.orientation = rotation_z(psi + M_PI / 2);
    k.position = R_ * radial + Eigen::Vector3d(0, 0, Az_ * std::sin(arg));
    k.velocity = R_ * dpsi * tangent + Eigen::Vector3d(0, 0, 2 * w_ * Az_ * std::cos(arg));
    k.acceleration =
        R_ * ddpsi * tangent - R_ * dpsi * dpsi * radial + Eigen::Vector3d(0, 0, -4 * w_ * w_ * Az_ * std::sin(arg));
    k.angular_velocity = Eigen::Vector3d(0, 0, dpsi);
    k.angular_acceleration = Eigen::Vector3d(0, 0, ddpsi);
    return k;
  }
  double period() const override { return 2 * M_PI / w_; }
  std::string name() const override { return "spex8000"; }

 private:
  double w_, R_, psi0_, Az_, phi_;
};

// Pure translation along the vial axis (lab x): x = a sin(wt).
class HarmonicMotion final : public VialMotion {
 public:
  explicit HarmonicMotion(const MotionParams& p) : w_(2 * M_PI * p.frequency), a_(p.stroke_amplitude) {}
  RigidKinematics at(double t) const override {
    RigidKinematics k;
    k.position.x() = a_ * std::sin(w_ * t);
    k.velocity.x() = a_ * w_ * std::cos(w_ * t);
    k.acceleration.x() = -a_ * w_ * w_ * std::sin(w_ * t);
    return k;
  }
  double period() const override { return 2 * M_PI / w_; }
  std::string name() const override { return "harmonic"; }

 private:
  double w_, a_;
};

class RestingMotion final : public VialMotion {
 public:
  explicit RestingMotion(const RigidKinematics& pose) {
    pose_.orientation = pose.orientation;
    pose_.position = pose.position;
  }
  RigidKinematics at(double) const override { return pose_; }
  double period() const override { return 1; }
  std::string name() const override { return "rest"; }

 private:
  RigidKinematics pose_;
};

// Periodic cubic spline through samples (t_k, y_k), t in [t_0, t_0 + period): continuous
// second derivative, so the frame acceleration is continuous.
class PeriodicSpline {
 public:
  PeriodicSpline(std::vector<double> t, std::vector<double> y, double period)
      : t_(std::move(t)), y_(std::move(y)), period_(period), m_(t_.size()) {
    const int n = static_cast<int>(t_.size());
    auto h = [&](int i) { return i + 1 < n ? t_[i + 1] - t_[i] : t_[0] + period_ - t_[n - 1]; };
    auto yy = [&](int i) { return y_[((i % n) + n) % n]; };
    Eigen::SparseMatrix<double> A(n, n);
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd rhs(n);
    for (int i = 0; i < n; ++i) {
      const int prev = (i + n - 1) % n, next = (i + 1) % n;
      const double hp = h(prev), hi = h(i);
      entries.emplace_back(i, prev, hp / 6);
      entries.emplace_back(i, i, (hp + hi) / 3);
      entries.emplace_back(i, next, hi / 6);
      rhs(i) = (yy(i + 1) - yy(i)) / hi - (yy(i) - yy(i - 1)) / hp;
    }
    A.setFromTriplets(entries.begin(), entries.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
    const Eigen::VectorXd m = lu.solve(rhs);
    for (int i = 0; i < n; ++i) m_[i] = m(i);
  }
  // Value and first two derivatives at t.
  void eval(double t, double& v, double& d1, double& d2) const {
    const int n = static_cast<int>(t_.size());
    double s = std::fmod(t - t_[0], period_);
    if (s < 0) s += period_;
    s += t_[0];
    int i = static_cast<int>(std::upper_bound(t_.begin(), t_.end(), s) - t_.begin()) - 1;
    if (i < 0) i = 0;
    const int j = (i + 1) % n;
    const double t1 = i + 1 < n ? t_[i + 1] : t_[0] + period_;
    const double h = t1 - t_[i], a = (t1 - s) / h, b = (s - t_[i]) / h;
    v = a * y_[i] + b * y_[j] + ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[j]) * h * h / 6;
    d1 = (y_[j] - y_[i]) / h + (-(3 * a * a - 1) * m_[i] + (3 * b * b - 1) * m_[j]) * h / 6;
    d2 = a * m_[i] + b * m_[j];
  }

 private:
  std::vector<double> t_, y_;
  double period_;
  std::vector<double> m_;
};

// The table's seven columns, every cell a finite number: a first line that is not numbers
// is its header, '#' starts a comment line; any other line that does not read as seven
// numbers is refused with its line, column and reason. A regular file of at most 1 MiB,
// as a config.
std::vector<std::vector<double>> read_motion_table(const std::string& file) {
  static const char* names[7] = {"t_s", "x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad"};
  namespace fs = std::filesystem;
  const auto refuse = [&](const std::string& why) {
    throw ConfigError(fmt::format("config error: motion.table_file = \"{}\": {}", file, why));
  };
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status)) refuse("cannot open it (check the path)");
  if (!fs::is_regular_file(status)) refuse("not a file; give the path of a CSV table");
  constexpr std::uintmax_t largest = 1 << 20;
  if (fs::file_size(file, ec) > largest) refuse("larger than any motion table (at most 1 MiB, as a config)");
  std::ifstream in(file, std::ios::binary);
  if (!in) refuse("cannot open it (check the path)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::vector<double>> columns(7);
  std::istringstream lines(text);
  std::string line;
  int line_no = 0;
  bool first = true;
  while (std::getline(lines, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    std::vector<double> row;
    std::string problem;
    for (size_t c = 0; c < cells.size() && c < 7 && problem.empty(); ++c) {
      const char* begin = cells[c].c_str();
      char* end = nullptr;
      const double x = std::strtod(begin, &end);
      const bool whole = end != begin && std::string(end).find_first_not_of(" \t") == std::string::npos;
      if (!whole)
        problem = fmt::format("column {} ({}) is not a number", c + 1, names[c]);
      else if (!std::isfinite(x))
        problem = fmt::format("column {} ({}) is {}, not a finite number", c + 1, names[c], x);
      row.push_back(x);
    }
    if (first && problem.rfind("column", 0) == 0 && problem.find("not a number") != std::string::npos) {
      first = false;  // the header
      continue;
    }
    first = false;
    if (problem.empty() && cells.size() != 7)
      problem =
          fmt::format("{} columns, where the table has 7: t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad", cells.size());
    if (!problem.empty())
      throw ConfigError(fmt::format("config error: motion.table_file line {}: {}", line_no, problem));
    for (int c = 0; c < 7; ++c) columns[c].push_back(row[c]);
  }
  return columns;
}

// A measured or computed periodic trajectory: samples of (t, position, roll-pitch-yaw)
// with Q = Rz(yaw) Ry(pitch) Rx(roll), interpolated by periodic cubic splines.
class TableMotion final : public VialMotion {
 public:
  TableMotion(const MotionParams& p) : period_(1.0 / p.frequency) {
    const std::vector<std::vector<double>> columns = read_motion_table(p.table_file);
    const auto& t = columns[0];
    if (t.size() < 4) throw ConfigError("config error: motion.table_file: need at least 4 samples over one period");
    for (size_t i = 1; i < t.size(); ++i)
      if (!(t[i] > t[i - 1])) throw ConfigError("config error: motion.table_file: times must increase");
    if (t.back() - t.front() >= period_)
      throw ConfigError(
          fmt::format("config error: motion.table_file: samples span {:g} s, more than one period "
                      "1/motion.frequency_hz = {:g} s; give one period without repeating the first sample",
                      t.back() - t.front(), period_));
    for (int c = 1; c < 7; ++c) splines_.emplace_back(t, columns[c], period_);
  }
  RigidKinematics at(double t) const override {
    double v[6], d1[6], d2[6];
    for (int c = 0; c < 6; ++c) splines_[c].eval(t, v[c], d1[c], d2[c]);
    const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(), ez = Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d Rz = rotation_z(v[5]);
    const Eigen::Matrix3d Ry = Eigen::AngleAxisd(v[4], ey).toRotationMatrix();
    const Eigen::Matrix3d Rx = Eigen::AngleAxisd(v[3], ex).toRotationMatrix();
    const Eigen::Vector3d pitch_axis = Rz * ey, roll_axis = Rz * Ry * ex;
    RigidKinematics k;
    k.orientation = Rz * Ry * Rx;
    k.position = {v[0], v[1], v[2]};
    k.velocity = {d1[0], d1[1], d1[2]};
    k.acceleration = {d2[0], d2[1], d2[2]};
    const Eigen::Vector3d w_yaw = d1[5] * ez, w_pitch = d1[4] * pitch_axis;
    k.angular_velocity = w_yaw + w_pitch + d1[3] * roll_axis;
    k.angular_acceleration = d2[5] * ez + d2[4] * pitch_axis + w_yaw.cross(w_pitch) + d2[3] * roll_axis +
                             (w_yaw + w_pitch).cross(d1[3] * roll_axis);
    return k;
  }
  double period() const override { return period_; }
  std::string name() const override { return "table"; }

 private:
  double period_;
  std::vector<PeriodicSpline> splines_;
};

}  // namespace

std::unique_ptr<VialMotion> make_vial_motion(const MotionParams& p) {
  if (p.model == "spex8000") return std::make_unique<Spex8000Motion>(p);
  if (p.model == "harmonic") return std::make_unique<HarmonicMotion>(p);
  if (p.model == "table") return std::make_unique<TableMotion>(p);
  throw ConfigError("config error: motion.model = \"" + p.model + "\": use spex8000, harmonic or table");
}

std::unique_ptr<VialMotion> make_resting_motion(const RigidKinematics& pose) {
  return std::make_unique<RestingMotion>(pose);
}

}  // namespace millfire
