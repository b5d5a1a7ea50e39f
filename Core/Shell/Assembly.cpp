// PointMorph Core: assembly of the Gauss-Newton system over the quadrature points, and the rigid-mode
// projections that make it solvable. The energy, force and stiffness of each point come from
// ShellEnergyKernel; this file only loops and scatters.
#include "Shell/ShellModel.h"

#include "Numerics/Parallel.h"
#include "Shell/ShellEnergy.h"

#include <Eigen/Dense>

#include <numeric>

namespace pointmorph
{

// Assembly of K (optional) and the load f = -dE/dx at configuration x, over the quadrature points.
Status ShellModel::assemble(const std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive,
  bool matrix, Eigen::VectorXd& f)
{
  const std::size_t nq = plan.quadrature.size(), N = plan.nodes0.size();
  f.setZero(Eigen::Index(3 * N));
  // Parallel by ownership of node columns: each worker owns a range of columns (balanced by their block
  // counts), walks all quadrature points in order and adds only the blocks and load entries of its own
  // columns. Every entry is summed by one thread in quadrature-point order, so the result is
  // bit-identical whatever the thread count, with no scratch storage: the chunked compute-then-scatter
  // this replaces kept a K(K+1)/2 x 9 buffer per quadrature point (22 MB on the bar 4000/512), and its
  // first touch alone took ~40 ms there. The per-point geometry (a tenth of the block work at K = 24)
  // is repeated by each worker that owns one of the point's nodes. A load alone is light: one thread.
  const int workers = matrix ? std::max(1, std::min(threadCount(), int(N))) : 1;
  std::vector<std::size_t> bounds(std::size_t(workers) + 1, N);
  bounds[0] = 0;
  if (workers > 1)
  {
    const double total = std::accumulate(plan.columnWork.begin(), plan.columnWork.end(), 0.0);
    double sum = 0.0;
    int w = 1;
    for (std::size_t J = 0; J < N && w < workers; ++J)
    {
      sum += plan.columnWork[J];
      while (w < workers && sum >= total * double(w) / double(workers))
      {
        bounds[std::size_t(w++)] = J + 1;
      }
    }
  }
  parallelWorkers(workers, [&](int worker, int) {
    const std::size_t J0 = bounds[std::size_t(worker)], J1 = bounds[std::size_t(worker) + 1];
    if (matrix)
    {
      plan.system.setZeroColumns(J0, J1);
    }
    ShellEnergyKernel kernel; // per-neighbour scratch, one per worker
    for (std::size_t j = 0; j < nq && J0 < J1; ++j)
    {
      const std::size_t q = plan.quadrature[j];
      const std::uint32_t* nodes = plan.nodesOf(q);
      // Neighbours are sorted by node index: [b0, b1) are the ones in this worker's columns, and the
      // blocks (a, b), a <= b, of those columns need the neighbours up to b1.
      const std::size_t b0 = std::size_t(std::lower_bound(nodes, nodes + plan.K, std::uint32_t(J0)) - nodes);
      if (b0 == plan.K || nodes[b0] >= J1)
      {
        continue;
      }
      const std::size_t b1 =
        std::size_t(std::lower_bound(nodes + b0, nodes + plan.K, std::uint32_t(J1)) - nodes);
      const Surfel& s = plan.surfels[q];
      SurfaceGeometry geo;
      if (!s.valid || !plan.geometryAt(q, x, geo))
      {
        continue;
      }
      const ShellStrains residual = naive
        ? incrementStrains(s.g0, s.b0, target.gT[q], target.bT[q], t - tPrevious)
        : residualStrains(geo.g, geo.b, s.g0, s.b0, target.gT[q], target.bT[q], t);
      const double w = plan.quadratureWeight[j];
      kernel.setPoint(geo, plan.coeffs(q), b1, constitutiveMatrix(s.g0, material.nu), w * material.alphaAt(q),
        w * material.betaAt(q), residual);
      for (std::size_t a = b0; a < b1; ++a)
      {
        f.segment<3>(Eigen::Index(3 * nodes[a])) += kernel.force(a);
      }
      if (!matrix)
      {
        continue;
      }
      kernel.prepareStiffness();
      const std::uint32_t* offsets = plan.blockOffsets.data() + plan.blockOffsetStart[j];
      for (std::size_t b = b0; b < b1; ++b)
      {
        const std::size_t J = nodes[b];
        const std::uint32_t* pairOffsets = offsets + b * (b + 1) / 2; // pairs (a, b), a = 0..b
        for (std::size_t a = 0; a <= b; ++a)
        {
          plan.system.addBlockAt(pairOffsets[a], nodes[a], J, kernel.block(a, b));
        }
      }
    }
  });
  return Status::success();
}

// Remove the rigid part of dx with lumped node masses m_I = sum_q w_q phi_I(q):
// sum_I m_I dx_I = 0 and sum_I m_I (x_I - c) x dx_I = 0. The constraint only fixes the frame in which
// the elastic solution is expressed (the final placement is Kabsch + slerp), so the lumped form, O(N)
// per solve, replaces the O(surfels K) surfel sum without changing the shapes.
void ShellModel::projectRigid(const std::vector<Eigen::Vector3d>& x, Eigen::VectorXd& dx) const
{
  const std::size_t N = plan.nodes0.size();
  const Eigen::Vector3d c = weightedCentroid(x, plan.nodeMass);
  Eigen::Matrix<double, 6, 1> Cdx = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> CT = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t I = 0; I < N; ++I)
  {
    const Eigen::Matrix3d X = cross(x[I] - c);
    const Eigen::Vector3d u = dx.segment<3>(Eigen::Index(3 * I));
    const double m = plan.nodeMass[I];
    Cdx.head<3>() += m * u;
    Cdx.tail<3>() += m * X * u;
    CT.block<3, 3>(0, 0) += m * Eigen::Matrix3d::Identity();
    CT.block<3, 3>(0, 3) -= m * X;
    CT.block<3, 3>(3, 0) += m * X;
    CT.block<3, 3>(3, 3) -= m * X * X;
  }
  const Eigen::Matrix<double, 6, 1> coef = CT.fullPivLu().solve(Cdx);
  for (std::size_t I = 0; I < N; ++I)
  {
    dx.segment<3>(Eigen::Index(3 * I)) -= coef.head<3>() - cross(x[I] - c) * coef.tail<3>();
  }
}

// Remove from a load f its components along the six rigid modes of configuration x (the null space of
// K(x)). K(x) dx = f is then consistent. Needed when a factor is reused at a nearby configuration
// (modified Newton): the residual there is orthogonal to ITS rigid modes, not to those of the factor,
// and the regularised solve would amplify the difference by 1/rho.
void ShellModel::removeRigidLoad(const std::vector<Eigen::Vector3d>& x, Eigen::VectorXd& f)
{
  const std::size_t N = x.size();
  const Eigen::Vector3d c = weightedCentroid(x);
  Eigen::Matrix<double, 6, 6> TT = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> Tf = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t I = 0; I < N; ++I)
  {
    Eigen::Matrix<double, 3, 6> T;
    T.leftCols<3>().setIdentity();
    T.rightCols<3>() = -cross(x[I] - c);
    TT += T.transpose() * T;
    Tf += T.transpose() * f.segment<3>(Eigen::Index(3 * I));
  }
  const Eigen::Matrix<double, 6, 1> coef = TT.ldlt().solve(Tf);
  for (std::size_t I = 0; I < N; ++I)
  {
    f.segment<3>(Eigen::Index(3 * I)) -= coef.head<3>() - cross(x[I] - c) * coef.tail<3>();
  }
}

double ShellModel::energy(const std::vector<Eigen::Vector3d>& x, double t) const
{
  double total = 0.0;
  for (std::size_t j = 0; j < plan.quadrature.size(); ++j)
  {
    const std::size_t q = plan.quadrature[j];
    const Surfel& s = plan.surfels[q];
    SurfaceGeometry geo;
    if (!s.valid || !plan.geometryAt(q, x, geo))
    {
      continue;
    }
    const double w = plan.quadratureWeight[j];
    total += shellEnergies(residualStrains(geo.g, geo.b, s.g0, s.b0, target.gT[q], target.bT[q], t),
      constitutiveMatrix(s.g0, material.nu), w * material.alphaAt(q), w * material.betaAt(q))
               .total();
  }
  return total;
}

} // namespace pointmorph
