// The vial's prescribed motion (docs/model.md section 2): for every model, the analytic
// velocity, acceleration, angular velocity and angular acceleration equal central finite
// differences of the pose (position c(t), orientation Q(t), with dQ/dt = [w]x Q).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/frame_terms.hpp"
#include "model/config.hpp"

namespace millfire::test {
namespace {

namespace fs = std::filesystem;

Eigen::Vector3d unskew(const Eigen::Matrix3d& s) {  // vector of the antisymmetric part
  const Eigen::Matrix3d a = 0.5 * (s - s.transpose());
  return {a(2, 1), a(0, 2), a(1, 0)};
}

// A smooth periodic test trajectory for the table model (one period, 1/f).
struct TableSample {
  double x, y, z, roll, pitch, yaw;
};
TableSample table_pose(double t, double f) {
  const double w = 2 * M_PI * f;
  return {20e-3 * std::sin(w * t), 4e-3 * std::cos(w * t),     3e-3 * std::sin(2 * w * t + 0.3),
          0.10 * std::sin(w * t),  0.05 * std::sin(2 * w * t), 0.20 * std::cos(w * t) + 0.1};
}

class TableFile {
 public:
  TableFile(double frequency, int samples) {
    path_ = fs::temp_directory_path() / ("millfire_test_table_" + std::to_string(::getpid()) + ".csv");
    std::ofstream out(path_);
    out << "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad\n";
    out.precision(17);
    for (int i = 0; i < samples; ++i) {
      const double t = i / (frequency * samples);
      const TableSample s = table_pose(t, frequency);
      out << t << ',' << s.x << ',' << s.y << ',' << s.z << ',' << s.roll << ',' << s.pitch << ',' << s.yaw << '\n';
    }
  }
  ~TableFile() { fs::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  fs::path path_;
};

MotionParams motion_params(const std::string& model) {
  MotionParams p;
  p.model = model;
  p.frequency = 14.58;
  p.stroke_amplitude = 25e-3;
  p.vertical_amplitude = 5e-3;
  p.vertical_phase = 0.4;
  return p;
}

// Largest error of each derivative over a cycle, relative to the largest magnitude.
void expect_consistent_with_finite_differences(const VialMotion& motion) {
  const double T = motion.period();
  const double h1 = T * 1e-5;  // first differences: truncation (h w)^2 / 6 ~ 1e-10
  const double h2 = T * 2e-4;  // second differences of the position: (2 h w)^2 / 12 ~ 5e-7
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> phase(0.0, 1.0);
  double v_scale = 0, a_scale = 0, w_scale = 0, dw_scale = 0;
  double v_err = 0, a_err = 0, a2_err = 0, w_err = 0, dw_err = 0, ortho_err = 0;
  for (int s = 0; s < 200; ++s) {
    const double t = (s < 100 ? phase(rng) : 3.0 + phase(rng)) * T;  // also a few periods on
    const RigidKinematics k = motion.at(t), kp = motion.at(t + h1), km = motion.at(t - h1);
    const RigidKinematics kp2 = motion.at(t + h2), km2 = motion.at(t - h2);
    v_scale = std::max(v_scale, k.velocity.norm());
    a_scale = std::max(a_scale, k.acceleration.norm());
    w_scale = std::max(w_scale, k.angular_velocity.norm());
    dw_scale = std::max(dw_scale, k.angular_acceleration.norm());
    v_err = std::max(v_err, ((kp.position - km.position) / (2 * h1) - k.velocity).norm());
    a_err = std::max(a_err, ((kp.velocity - km.velocity) / (2 * h1) - k.acceleration).norm());
    a2_err = std::max(a2_err, ((kp2.position - 2 * k.position + km2.position) / (h2 * h2) - k.acceleration).norm());
    const Eigen::Matrix3d dQ = (kp.orientation - km.orientation) / (2 * h1);
    w_err = std::max(w_err, (unskew(dQ * k.orientation.transpose()) - k.angular_velocity).norm());
    // dQ Q^T must be antisymmetric: Q stays a rotation.
    const Eigen::Matrix3d S = dQ * k.orientation.transpose();
    w_err = std::max(w_err, 0.5 * (S + S.transpose()).norm());
    dw_err = std::max(dw_err, ((kp.angular_velocity - km.angular_velocity) / (2 * h1) - k.angular_acceleration).norm());
    ortho_err = std::max(ortho_err, (k.orientation.transpose() * k.orientation - Eigen::Matrix3d::Identity()).norm());
    ortho_err = std::max(ortho_err, std::fabs(k.orientation.determinant() - 1));
  }
  ASSERT_GT(v_scale, 0);
  ASSERT_GT(a_scale, 0);
  EXPECT_LT(v_err, 1e-7 * v_scale) << motion.name();
  EXPECT_LT(a_err, 1e-7 * a_scale) << motion.name();
  EXPECT_LT(a2_err, 1e-4 * a_scale) << motion.name();
  EXPECT_LT(ortho_err, 1e-12) << motion.name();
  if (motion.name() == "harmonic") {
    EXPECT_EQ(w_scale, 0);  // pure translation
    EXPECT_EQ(dw_scale, 0);
  } else {
    ASSERT_GT(w_scale, 0);
    ASSERT_GT(dw_scale, 0);
    EXPECT_LT(w_err, 1e-7 * w_scale) << motion.name();
    EXPECT_LT(dw_err, 1e-7 * dw_scale) << motion.name();
  }
}

TEST(VialMotion, Spex8000DerivativesMatchFiniteDifferences) {
  expect_consistent_with_finite_differences(*make_vial_motion(motion_params("spex8000")));
}

TEST(VialMotion, HarmonicDerivativesMatchFiniteDifferences) {
  expect_consistent_with_finite_differences(*make_vial_motion(motion_params("harmonic")));
}

TEST(VialMotion, TableDerivativesMatchFiniteDifferences) {
  MotionParams p = motion_params("table");
  TableFile table(p.frequency, 48);
  p.table_file = table.path();
  expect_consistent_with_finite_differences(*make_vial_motion(p));
}

// The table passes through its samples (position and Q = Rz(yaw) Ry(pitch) Rx(roll)) and
// repeats with the period 1/f.
TEST(VialMotion, TableInterpolatesItsSamplesAndIsPeriodic) {
  MotionParams p = motion_params("table");
  const int samples = 48;
  TableFile table(p.frequency, samples);
  p.table_file = table.path();
  const auto motion = make_vial_motion(p);
  const double T = 1 / p.frequency;
  EXPECT_NEAR(motion->period(), T, 1e-15);
  for (int i = 0; i < samples; i += 5) {
    const double t = i * T / samples;
    const TableSample s = table_pose(t, p.frequency);
    const RigidKinematics k = motion->at(t);
    EXPECT_LT((k.position - Eigen::Vector3d(s.x, s.y, s.z)).norm(), 1e-12);
    const Eigen::Matrix3d Q =
        (Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(s.pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(s.roll, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    EXPECT_LT((k.orientation - Q).norm(), 1e-12);
    const RigidKinematics later = motion->at(t + 2 * T + 0.37 * T), same = motion->at(t + 0.37 * T);
    EXPECT_LT((later.position - same.position).norm(), 1e-12);
    EXPECT_LT((later.acceleration - same.acceleration).norm(), 1e-6 * same.acceleration.norm() + 1e-9);
  }
}

// docs/model.md section 2's amplitudes: the axial stroke R psi0 = stroke_amplitude (spex8000)
// and a (harmonic), so the peak axial speed is stroke * w; spex8000's vertical motion
// is Az sin(2wt + phi), at twice the frequency.
TEST(VialMotion, StrokeAmplitudesAreTheConfiguredOnes) {
  for (const char* model : {"spex8000", "harmonic"}) {
    const MotionParams p = motion_params(model);
    const auto motion = make_vial_motion(p);
    const double w = 2 * M_PI * p.frequency;
    EXPECT_NEAR(motion->period(), 1 / p.frequency, 1e-15);
    double peak_axial_speed = 0, z_min = 1, z_max = -1;
    for (int i = 0; i < 2000; ++i) {
      const RigidKinematics k = motion->at(i * motion->period() / 2000);
      peak_axial_speed = std::max(peak_axial_speed, std::fabs(k.axial_velocity()));
      z_min = std::min(z_min, k.position.z());
      z_max = std::max(z_max, k.position.z());
    }
    EXPECT_NEAR(peak_axial_speed, p.stroke_amplitude * w, 1e-3 * p.stroke_amplitude * w) << model;
    if (std::string(model) == "spex8000") {
      EXPECT_NEAR(0.5 * (z_max - z_min), p.vertical_amplitude, 1e-3 * p.vertical_amplitude);
      const double t = 0.123 * motion->period();
      EXPECT_NEAR(motion->at(t).position.z(), p.vertical_amplitude * std::sin(2 * w * t + p.vertical_phase), 1e-12);
    } else {
      EXPECT_EQ(z_max - z_min, 0);
    }
  }
}

// The frame terms are the lab quantities in vial components: G = Q^T g, W = Q^T w, ...
TEST(VialMotion, FrameTermsAreVialFrameComponents) {
  const auto motion = make_vial_motion(motion_params("spex8000"));
  const RigidKinematics k = motion->at(0.0123);
  const FrameTerms f = frame_terms(k);
  auto lab = [&](Vec3 v) { return Eigen::Vector3d(k.orientation * Eigen::Vector3d(v.x, v.y, v.z)); };
  EXPECT_LT((lab(f.gravity) - lab_gravity).norm(), 1e-12);
  EXPECT_LT((lab(f.origin_acceleration) - k.acceleration).norm(), 1e-12 * k.acceleration.norm());
  EXPECT_LT((lab(f.angular_velocity) - k.angular_velocity).norm(), 1e-12 * k.angular_velocity.norm());
  EXPECT_LT((lab(f.angular_acceleration) - k.angular_acceleration).norm(), 1e-12 * k.angular_acceleration.norm());
}

TEST(VialMotion, BadTableIsAConfigError) {
  MotionParams p = motion_params("table");
  p.table_file = (fs::temp_directory_path() / "millfire_no_such_table.csv").string();
  EXPECT_THROW(make_vial_motion(p), ConfigError);
}

}  // namespace
}  // namespace millfire::test
