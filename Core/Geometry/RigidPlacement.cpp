#include "Geometry/RigidPlacement.h"

#include <Eigen/SVD>

#include <cmath>

namespace pointmorph
{

Eigen::Vector3d weightedCentroid(
  const std::vector<Eigen::Vector3d>& points, const std::vector<double>& w, const ReduceCallback* reduce)
{
  Eigen::Vector4d sums = Eigen::Vector4d::Zero(); // c, total
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const double wi = w.empty() ? 1.0 : w[i];
    sums.head<3>() += wi * points[i];
    sums[3] += wi;
  }
  reduceWith(reduce, sums.data(), 4, ReduceOp::Sum);
  const Eigen::Vector3d c = sums.head<3>();
  return sums[3] > 0.0 ? Eigen::Vector3d(c / sums[3]) : c;
}

RigidMotion kabsch(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
  const std::vector<double>& w, const ReduceCallback* reduce)
{
  Eigen::Matrix<double, 7, 1> sums = Eigen::Matrix<double, 7, 1>::Zero(); // ca, cb, total
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const double wi = w.empty() ? 1.0 : w[i];
    sums.segment<3>(0) += wi * a[i];
    sums.segment<3>(3) += wi * b[i];
    sums[6] += wi;
  }
  reduceWith(reduce, sums.data(), 7, ReduceOp::Sum);
  Eigen::Vector3d ca = sums.segment<3>(0), cb = sums.segment<3>(3);
  const double total = sums[6];
  RigidMotion m;
  if (!(total > 0.0))
  {
    return m;
  }
  ca /= total;
  cb /= total;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const double wi = w.empty() ? 1.0 : w[i];
    H += wi * (a[i] - ca) * (b[i] - cb).transpose();
  }
  reduceWith(reduce, H.data(), 9, ReduceOp::Sum);
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d V = svd.matrixV();
  const Eigen::Matrix3d U = svd.matrixU();
  if ((V * U.transpose()).determinant() < 0.0)
  {
    V.col(2) *= -1.0;
  }
  m.rotation = V * U.transpose();
  m.from = ca;
  m.to = cb;
  return m;
}

RigidMotion interpolate(const RigidMotion& m, double t)
{
  RigidMotion r;
  const Eigen::Quaterniond q1(m.rotation);
  r.rotation = Eigen::Quaterniond::Identity().slerp(t, q1).toRotationMatrix();
  r.from = m.from;
  r.to = (1.0 - t) * m.from + t * m.to;
  return r;
}

double rmsAfter(const RigidMotion& m, const std::vector<Eigen::Vector3d>& a,
  const std::vector<Eigen::Vector3d>& b, const std::vector<double>& w, const ReduceCallback* reduce)
{
  double sums[2] = { 0.0, 0.0 }; // sum, total
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const double wi = w.empty() ? 1.0 : w[i];
    sums[0] += wi * (m.apply(a[i]) - b[i]).squaredNorm();
    sums[1] += wi;
  }
  reduceWith(reduce, sums, 2, ReduceOp::Sum);
  return sums[1] > 0.0 ? std::sqrt(sums[0] / sums[1]) : 0.0;
}

} // namespace pointmorph
