#include "Shell/ShellEnergy.h"

namespace pointmorph
{

void ShellEnergyKernel::setPoint(const SurfaceGeometry& geo, const double* coefficients, std::size_t count,
  const Eigen::Matrix3d& D, double weightedAlpha, double weightedBeta, const ShellStrains& residual)
{
  this->Coefficients = coefficients;
  this->Count = count;
  this->D = D;
  this->A1 = geo.a1;
  this->A2 = geo.a2;
  this->Normal = geo.normal;
  this->WeightedAlpha = weightedAlpha;
  this->WeightedBeta = weightedBeta;
  this->Residual = residual;
  this->Km = weightedAlpha * (D * residual.membrane);
  this->Kb = weightedBeta * (D * residual.bending);
  // S1 = [a1^T; 0; a2^T], S2 = [0; a2^T; a1^T]: M_a = phi_a,1 S1 + phi_a,2 S2.
  this->S1m = geo.a1 * this->Km(0) + geo.a2 * this->Km(2);
  this->S2m = geo.a2 * this->Km(1) + geo.a1 * this->Km(2);
  // c_ij = phi_,ij - Gamma^k_ij phi_,k (Koiter), Voigt (c11, c22, 2 c12).
  for (std::size_t a = 0; a < count; ++a)
  {
    const double* ph = coefficients + 6 * a;
    this->C[a] = Eigen::Vector3d(ph[3] - geo.gamma[0](0, 0) * ph[1] - geo.gamma[1](0, 0) * ph[2],
      ph[5] - geo.gamma[0](1, 1) * ph[1] - geo.gamma[1](1, 1) * ph[2],
      2.0 * (ph[4] - geo.gamma[0](0, 1) * ph[1] - geo.gamma[1](0, 1) * ph[2]));
  }
}

ShellEnergies ShellEnergyKernel::energy() const
{
  return shellEnergies(this->Residual, this->D, this->WeightedAlpha, this->WeightedBeta);
}

void ShellEnergyKernel::prepareStiffness()
{
  const Eigen::Matrix3d& Dq = this->D;
  const double wa = this->WeightedAlpha, wb = this->WeightedBeta;
  Eigen::Matrix3d S1, S2;
  S1.row(0) = this->A1.transpose();
  S1.row(1).setZero();
  S1.row(2) = this->A2.transpose();
  S2.row(0).setZero();
  S2.row(1) = this->A2.transpose();
  S2.row(2) = this->A1.transpose();
  // Block (a, b) = sum_kl phi_a,k phi_b,l G_kl + (c_a^T D c_b) wb n n^T. With H_a,l = sum_k phi_a,k G_kl
  // precomputed per neighbour, a block is two scaled 3x3 sums and a rank-one term (about 60 flops).
  const Eigen::Matrix3d G11 = wa * S1.transpose() * Dq * S1;
  const Eigen::Matrix3d G12 = wa * S1.transpose() * Dq * S2;
  const Eigen::Matrix3d G21 = G12.transpose();
  const Eigen::Matrix3d G22 = wa * S2.transpose() * Dq * S2;
  this->NN = wb * this->Normal * this->Normal.transpose();
  for (std::size_t a = 0; a < this->Count; ++a)
  {
    const double p1a = this->Coefficients[6 * a + 1], p2a = this->Coefficients[6 * a + 2];
    this->H1[a] = p1a * G11 + p2a * G21;
    this->H2[a] = p1a * G12 + p2a * G22;
    this->DC[a] = Dq * this->C[a];
  }
}

} // namespace pointmorph
