#include "measure/stroke_axis.hpp"

namespace millfire {

StrokeAxis stroke_axis(const VialMotion& motion, int samples_per_cycle) {
  StrokeAxis s;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  const int n = std::max(1, samples_per_cycle);
  for (int i = 0; i < n; ++i) {
    const RigidKinematics k = motion.at(motion.period() * i / n);
    sum += k.orientation;
    position += k.position;
  }
  s.mean_position = position / n;
  // Nearest rotation to the mean matrix (polar decomposition through the SVD).
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0) {
    Eigen::Matrix3d u = svd.matrixU();
    u.col(2) *= -1;
    r = u * svd.matrixV().transpose();
  }
  s.mean_orientation = r;
  return s;
}

}  // namespace millfire
