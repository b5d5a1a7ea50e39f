// PointMorph Core: Kirchhoff-Love shell strains, their linearisation and the constitutive matrix.
//
// Corrected forms (docs/Design.md, "Corrected mechanics"): eps_ij = (g_ij - g0_ij)/2, kappa_ij = b_ij -
// b0_ij, and
//   d eps_ij   = (a_i . u_,j + a_j . u_,i) / 2,
//   d kappa_ij = n . (u_,ij - Gamma^k_ij u_,k)          (Koiter form; the paper's sign is wrong).
// Voigt order [11, 22, 2*12] throughout. The energy built from them, its force and stiffness are in
// ShellEnergy.h (the kernel the solver calls).
#pragma once
#include <Eigen/Core>

namespace pointmorph
{

using Voigt = Eigen::Vector3d;

/// [t11, t22, 2 t12] of a symmetric 2x2 tensor.
inline Voigt toVoigt(const Eigen::Matrix2d& t)
{
  return { t(0, 0), t(1, 1), 2.0 * t(0, 1) };
}

/// Membrane strain (g - g0) / 2 in Voigt form.
inline Voigt membraneStrain(const Eigen::Matrix2d& g, const Eigen::Matrix2d& g0)
{
  return toVoigt(0.5 * (g - g0));
}

/// Bending strain b - b0 in Voigt form.
inline Voigt bendingStrain(const Eigen::Matrix2d& b, const Eigen::Matrix2d& b0)
{
  return toVoigt(b - b0);
}

/**
 * D_q = Q^T D0 Q with D0 the isotropic plane-stress matrix [[1,nu,0],[nu,1,0],[0,0,(1-nu)/2]] and Q the
 * map from covariant Voigt components to those in an orthonormal frame of the reference metric g0
 * (g0 = L L^T, eps_hat = L^-1 eps L^-T). With nu = 0, e^T D e is the Frobenius norm of the strain,
 * independent of the chart's parameterisation. Computed in closed form from g0^-1 (about 20 flops):
 * frames and assemblies compute it where they need it (MaterialData keeps no copy per surfel).
 */
inline Eigen::Matrix3d constitutiveMatrix(const Eigen::Matrix2d& g0, double nu)
{
  // Q^T D0 Q in closed form. With G = g0^-1 = (a b; b c) and the Voigt strain e = (E00, E11, 2 E01),
  // the energy e^T D e is nu tr(G E)^2 + (1 - nu) tr(G E G E), whose coefficients are those below.
  // About 20 flops and one division (no Cholesky factor, no 3 x 3 products), so that frames compute it
  // per surfel instead of storing 72 bytes a surfel; and exactly symmetric.
  const double r = 1.0 / (g0(0, 0) * g0(1, 1) - g0(0, 1) * g0(1, 0));
  const double a = r * g0(1, 1), b = -0.5 * r * (g0(0, 1) + g0(1, 0)), c = r * g0(0, 0);
  const double ab = a * b, bc = b * c, bb = b * b, ac = a * c;
  const double d01 = nu * ac + (1.0 - nu) * bb;
  Eigen::Matrix3d D;
  D << a * a, d01, ab, d01, c * c, bc, ab, bc, nu * bb + 0.5 * (1.0 - nu) * (bb + ac);
  return D;
}

} // namespace pointmorph
