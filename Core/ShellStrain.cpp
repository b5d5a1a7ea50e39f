#include "ShellStrain.h"

#include <Eigen/Dense>

namespace pointmorph
{

Eigen::Matrix3d constitutiveMatrix(const Eigen::Matrix2d& g0, double nu)
{
  Eigen::Matrix3d D0;
  D0 << 1.0, nu, 0.0, nu, 1.0, 0.0, 0.0, 0.0, 0.5 * (1.0 - nu);
  const Eigen::Matrix2d L = g0.llt().matrixL();
  const Eigen::Matrix2d Li = L.inverse();
  Eigen::Matrix3d Q;
  for (int c = 0; c < 3; ++c)
  {
    Voigt unit = Voigt::Zero();
    unit(c) = 1.0;
    Eigen::Matrix2d E;
    E << unit(0), 0.5 * unit(2), 0.5 * unit(2), unit(1);
    Q.col(c) = toVoigt(Li * E * Li.transpose());
  }
  return Q.transpose() * D0 * Q;
}

Eigen::Vector3d bendingCoefficients(const SurfaceGeometry& geo, const ShapeFunctions& sf, std::size_t a)
{
  const double p1 = sf.d1[a], p2 = sf.d2[a];
  const double c11 = sf.d11[a] - geo.gamma[0](0, 0) * p1 - geo.gamma[1](0, 0) * p2;
  const double c22 = sf.d22[a] - geo.gamma[0](1, 1) * p1 - geo.gamma[1](1, 1) * p2;
  const double c12 = sf.d12[a] - geo.gamma[0](0, 1) * p1 - geo.gamma[1](0, 1) * p2;
  return { c11, c22, 2.0 * c12 };
}

void strainBlocks(
  const SurfaceGeometry& geo, const ShapeFunctions& sf, std::size_t a, Eigen::Matrix3d& M, Eigen::Matrix3d& B)
{
  const double p1 = sf.d1[a], p2 = sf.d2[a];
  M.row(0) = p1 * geo.a1.transpose();
  M.row(1) = p2 * geo.a2.transpose();
  M.row(2) = p2 * geo.a1.transpose() + p1 * geo.a2.transpose();
  B = bendingCoefficients(geo, sf, a) * geo.normal.transpose();
}

} // namespace pointmorph
