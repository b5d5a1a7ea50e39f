// PointMorph Core, stage 2: what the shell is asked to become and what it is made of. The target's
// metric, curvature and detail offsets measured in the SOURCE charts (same shape functions, target node
// positions), the rigid-target test, and the per-surfel stiffnesses and constitutive matrices.
#include "Shell/ShellModel.h"

#include "Numerics/Parallel.h"
#include "Shell/ShellStrain.h"

#include <Eigen/Dense>

#include <string>

namespace pointmorph
{

// Target forms in the SOURCE charts: same shape functions, target node positions.
Status ShellModel::prepareTarget(const ProgressCallback& progress)
{
  const std::size_t m = plan.surfels.size();
  Points targetNodes(plan.nodes0.size());
  for (std::size_t i = 0; i < plan.nodeIndex.size(); ++i)
  {
    targetNodes[i] = target.points[plan.nodeIndex[i]];
  }
  {
    Eigen::Vector3d lo = target.points[0], hi = target.points[0];
    for (const auto& p : target.points)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    target.diagonal = (hi - lo).norm();
  }
  {
    // The best rigid fit over every point (each counted by one process).
    Points a(plan.output.size()), b(plan.output.size());
    for (std::size_t j = 0; j < a.size(); ++j)
    {
      a[j] = plan.source[plan.outputPoint(j)];
      b[j] = target.points[plan.outputPoint(j)];
    }
    target.rigidMotion = outputKabsch(a, b);
    target.rigid =
      rmsAfter(target.rigidMotion, a, b, plan.outputWeight, &distribution.reduce) <= 1e-9 * stats.diagonal;
  }
  target.gT.assign(m, Eigen::Matrix2d::Identity());
  target.bT.assign(m, Eigen::Matrix2d::Zero());
  target.detailT.assign(m, Eigen::Vector3d::Zero());
  std::vector<unsigned char> bad(m, 0);
  parallelFor(m, 256, [&](std::size_t chunkBegin, std::size_t chunkEnd) {
    for (long long qq = (long long)chunkBegin; qq < (long long)chunkEnd; ++qq)
    {
      const std::size_t q = std::size_t(qq);
      const Surfel& s = plan.surfels[q];
      SurfaceGeometry geo;
      if (!plan.geometryAt(q, targetNodes, geo))
      {
        bad[q] = s.valid ? 1 : 0;
        target.gT[q] = s.g0;
        target.bT[q] = s.b0;
        continue;
      }
      target.gT[q] = geo.g;
      target.bT[q] = geo.b;
      target.detailT[q] = detailFrame(geo).transpose() * (target.points[plan.points[q]] - geo.position);
    }
  });
  const std::size_t n = plan.source.size();
  double nbad = 0.0; // over every point
  for (std::size_t j = 0; j < plan.output.size(); ++j)
  {
    nbad += counts(j) && bad[plan.output[j]] ? 1 : 0;
  }
  reduce(&nbad, 1, ReduceOp::Sum);
  if (nbad > double(n / 2))
  {
    return Status::invalid("the target collapses the surface at " + std::to_string(std::size_t(nbad)) +
      " points (the correspondence may be wrong): check that target point i matches source point i");
  }
  if (!report(progress, 1.0, "target forms"))
  {
    return Status::cancelled();
  }
  return Status::success();
}

void ShellModel::prepareMaterial()
{
  const std::size_t n = plan.surfels.size(); // 0 while nodes by need wait for the target
  const Material& m = solver.material;
  const double nu = m.direct ? 0.0 : m.poissonRatio;
  const double hAuto = m.thickness > 0.0 ? m.thickness : 0.01 * stats.diagonal;
  // One value each unless the material varies from point to point.
  const bool uniform = m.direct || (m.youngsModulusScale.empty() && m.thicknessPerPoint.empty());
  const std::size_t values = n == 0 ? 0 : (uniform ? 1 : n);
  material.alpha.resize(values);
  material.beta.resize(values);
  material.nu = nu;
  for (std::size_t q = 0; q < values; ++q)
  {
    if (m.direct)
    {
      material.alpha[q] = m.alpha;
      material.beta[q] = m.beta;
    }
    else
    {
      const std::size_t p = plan.points[q];
      const double E = m.youngsModulus * (m.youngsModulusScale.empty() ? 1.0 : m.youngsModulusScale[p]);
      const double h = m.thicknessPerPoint.empty() ? hAuto : m.thicknessPerPoint[p];
      material.alpha[q] = E * h / (1.0 - nu * nu);
      material.beta[q] = E * h * h * h / (12.0 * (1.0 - nu * nu));
    }
  }
  stats.alphaOverBeta = values > 0 ? material.alpha[0] / material.beta[0] : 0.0;
}

} // namespace pointmorph
