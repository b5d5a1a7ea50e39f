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

} // namespace pointmorph
