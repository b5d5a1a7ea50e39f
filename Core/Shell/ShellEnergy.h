// PointMorph Core: the thin-shell energy of one quadrature point, with its gradient and stiffness.
//
// One kernel for the whole energy (libshell's MaterialModel is the model): the assembly calls it for the
// load and the stiffness, the frame evaluation for the energy densities, and TestShellEnergy checks
// exactly this kernel against centred finite differences.
//
// The energy of quadrature point q with area weight w at node positions x (docs/Design.md, "Corrected
// mechanics"):
//   E_q(x) = w alpha/2 r_m^T D r_m + w beta/2 r_b^T D r_b,
//   r_m = (t (gT - g0) - (g(x) - g0)) / 2,   r_b = t (bT - b0) - (b(x) - b0)   (Voigt [11, 22, 2*12]),
// the strain left against the linearly interpolated target forms. With the linearised strains
//   d eps_ij = (a_i . u_,j + a_j . u_,i) / 2,  d kappa_ij = n . (u_,ij - Gamma^k_ij u_,k)  (Koiter),
// i.e. d eps = sum_a M_a u_a and d kappa = sum_a c_a n^T u_a, the force on node a is
//   f_a = -dE_q/dx_a = M_a^T (w alpha D r_m) + n (c_a . w beta D r_b)
// and the Gauss-Newton stiffness block is
//   K_ab = M_a^T (w alpha D) M_b + (c_a^T w beta D c_b) n n^T.
// K is the exact Hessian of E_q where the residual vanishes (at the source for t = 0, at an exactly
// reachable target for t = 1) and drops the residual-times-curvature terms elsewhere: those terms make
// the Hessian indefinite on the way, and Gauss-Newton converges quadratically at zero residual anyway.
#pragma once

#include "Shell/ShellStrain.h"
#include "Geometry/SurfaceGeometry.h"

#include <Eigen/Core>

#include <cstddef>

namespace pointmorph
{

/// Most neighbours a kernel takes (GeometryOptions::neighborhoodSize is validated against it).
constexpr std::size_t MaxKernelNeighbors = 256;

// The strain and energy helpers are inline: the frame evaluation calls them per surfel, and out of line
// they made a frame of the bar 4000/512 35% slower (0.28 -> 0.38 ms).

/// Membrane and bending strain of one point, Voigt form.
struct ShellStrains
{
  Voigt membrane = Voigt::Zero();
  Voigt bending = Voigt::Zero();
};

/// Membrane and bending energy of one point.
struct ShellEnergies
{
  double membrane = 0.0;
  double bending = 0.0;
  double total() const { return membrane + bending; }
};

/// The strain left at forms (g, b) against the target forms interpolated to t between the rest
/// forms (g0, b0) and the target forms (gT, bT): r_m = (t (gT - g0) - (g - g0)) / 2,
/// r_b = t (bT - b0) - (b - b0). Zero at the source for t = 0 and at the target for t = 1.
inline ShellStrains residualStrains(const Eigen::Matrix2d& g, const Eigen::Matrix2d& b,
  const Eigen::Matrix2d& g0, const Eigen::Matrix2d& b0, const Eigen::Matrix2d& gT, const Eigen::Matrix2d& bT,
  double t)
{
  ShellStrains r;
  r.membrane = toVoigt(0.5 * (t * (gT - g0) - (g - g0)));
  r.bending = toVoigt(t * (bT - b0) - (b - b0));
  return r;
}

/// The paper's naive increment (UpdateRule::NaiveIncrement): the change dt of the interpolated
/// target forms, independent of the current shape (errors accumulate; kept for comparison).
inline ShellStrains incrementStrains(const Eigen::Matrix2d& g0, const Eigen::Matrix2d& b0,
  const Eigen::Matrix2d& gT, const Eigen::Matrix2d& bT, double dt)
{
  ShellStrains r;
  r.membrane = toVoigt(0.5 * dt * (gT - g0));
  r.bending = toVoigt(dt * (bT - b0));
  return r;
}

/// The strain of forms (g, b) against the rest forms: eps = (g - g0) / 2, kappa = b - b0.
inline ShellStrains strainsFromRest(
  const Eigen::Matrix2d& g, const Eigen::Matrix2d& b, const Eigen::Matrix2d& g0, const Eigen::Matrix2d& b0)
{
  ShellStrains r;
  r.membrane = membraneStrain(g, g0);
  r.bending = bendingStrain(b, b0);
  return r;
}

/// Energy densities alpha/2 r_m^T D r_m and beta/2 r_b^T D r_b (alpha and beta may carry an area weight).
inline ShellEnergies shellEnergies(const ShellStrains& r, const Eigen::Matrix3d& D, double alpha, double beta)
{
  ShellEnergies e;
  e.membrane = 0.5 * alpha * r.membrane.dot(D * r.membrane);
  e.bending = 0.5 * beta * r.bending.dot(D * r.bending);
  return e;
}

/**
 * @class ShellEnergyKernel
 * @brief Energy, force (minus the gradient) and Gauss-Newton stiffness of one quadrature point.
 *
 * setPoint() takes the geometry at the current node positions (with Christoffel symbols), the point's
 * packed shape-function coefficients (6 per neighbour: phi, phi_,1, phi_,2, phi_,11, phi_,12, phi_,22),
 * the residual strains (residualStrains or incrementStrains) and the weighted stiffnesses w alpha and
 * w beta. Neighbours [0, count) are prepared: force(a) and block(a, b) need a, b < count. The
 * column-parallel assembly prepares only the neighbours up to the last one of its own columns.
 * Stiffness blocks need prepareStiffness() first. The kernel keeps per-neighbour scratch of
 * MaxKernelNeighbors entries: make one per worker, not one per point.
 *
 * The kernel copies what it reads later (D, the tangents and the normal), so the geometry and D may
 * be temporaries that end with the setPoint() statement: a kept pointer to the caller's D once read a
 * dead stack slot in every assembly. Only the coefficients are kept by address; they belong to the
 * plan, which outlives every kernel.
 *
 * @sa residualStrains, shellEnergies, ShellModel::assemble
 */
class ShellEnergyKernel
{
public:
  void setPoint(const SurfaceGeometry& geometry, const double* coefficients, std::size_t count,
    const Eigen::Matrix3d& D, double weightedAlpha, double weightedBeta, const ShellStrains& residual);

  /// Energy of the point (weighted): w alpha/2 r_m^T D r_m + w beta/2 r_b^T D r_b.
  ShellEnergies energy() const;

  /// Force on neighbour a, f_a = -dE/dx_a.
  Eigen::Vector3d force(std::size_t a) const
  {
    const double* ph = Coefficients + 6 * a;
    return ph[1] * S1m + ph[2] * S2m + Normal * C[a].dot(Kb);
  }

  /// Precompute the stiffness terms of neighbours [0, count) (after setPoint).
  void prepareStiffness();

  /// Stiffness block K_ab (a <= b; neighbours in the point's order) of the Gauss-Newton Hessian.
  Eigen::Matrix3d block(std::size_t a, std::size_t b) const
  {
    const double* pb = Coefficients + 6 * b;
    return pb[1] * H1[a] + pb[2] * H2[a] + C[a].dot(DC[b]) * NN;
  }

private:
  const double* Coefficients = nullptr; // the plan's packed coefficients
  std::size_t Count = 0;
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();                        // constitutive matrix, owned
  Eigen::Vector3d A1 = Eigen::Vector3d::Zero(), A2 = A1, Normal = A1; // tangents and normal, owned
  double WeightedAlpha = 0.0, WeightedBeta = 0.0;
  ShellStrains Residual;
  Voigt Km, Kb;                           // w alpha D r_m and w beta D r_b: the stress resultants
  Eigen::Vector3d S1m, S2m;               // S1^T Km and S2^T Km, so that M_a^T Km = phi_a,1 S1m + phi_a,2 S2m
  Eigen::Matrix3d NN;                     // w beta n n^T
  Eigen::Vector3d C[MaxKernelNeighbors];  // bending coefficients c_a (Voigt), B_a = c_a n^T
  Eigen::Vector3d DC[MaxKernelNeighbors]; // D c_a
  Eigen::Matrix3d H1[MaxKernelNeighbors], H2[MaxKernelNeighbors]; // sum_k phi_a,k G_k1 and G_k2
};

} // namespace pointmorph
