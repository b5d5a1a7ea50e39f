#include "RigidPlacement.h"

#include <Eigen/SVD>

#include <cmath>

namespace pointmorph
{

Eigen::Vector3d weightedCentroid(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& w)
{
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const double wi = w.empty() ? 1.0 : w[i];
    c += wi * points[i];
    total += wi;
  }
  return total > 0.0 ? Eigen::Vector3d(c / total) : c;
}

RigidMotion kabsch(
  const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, const std::vector<double>& w)
{
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const double wi = w.empty() ? 1.0 : w[i];
    ca += wi * a[i];
    cb += wi * b[i];
    total += wi;
  }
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
  const std::vector<Eigen::Vector3d>& b, const std::vector<double>& w)
{
  double sum = 0.0, total = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    const double wi = w.empty() ? 1.0 : w[i];
    sum += wi * (m.apply(a[i]) - b[i]).squaredNorm();
    total += wi;
  }
  return total > 0.0 ? std::sqrt(sum / total) : 0.0;
}

} // namespace pointmorph
