// PointMorph Core, stage 1b: the surfels this process stores (its own points and the quadrature
// points; serial: every point). Per surfel: its K nearest nodes, its PCA chart, the MLS shape functions
// with full derivatives (packed straight into the plan's stream, double precision for the quadrature
// points and single for the rest), its area, source forms and detail offset; then the statistics over
// every point (global sums). Called by ShellSetup.cpp's buildModel once the nodes and the quadrature
// points are chosen.
#include "Shell/ShellModel.h"

#include "Geometry/Charts.h"
#include "Geometry/Neighborhoods.h"
#include "Numerics/Parallel.h"

#include <Eigen/Dense>

#include <cmath>
#include <string>

namespace pointmorph
{

namespace
{
// Surfels per chunk of the plan's shape-function loop (progress and abort are polled between chunks).
constexpr std::size_t PlanChunk = 1024;
constexpr double Pi = 3.14159265358979323846;
} // namespace

Status ShellModel::buildSurfels(const std::vector<std::size_t>& candidates,
  const std::vector<std::uint32_t>& surfelOf, int K, const ProgressCallback& progress)
{
  const std::size_t n = plan.source.size();
  const std::size_t m = plan.points.size();
  const PointIndex nodeTree(plan.nodes0);
  std::unique_ptr<PointIndex> surfelTree;
  const bool allNodes = plan.nodes0.size() == n;
  if (plan.geometry.areas.empty() && !allNodes)
  {
    surfelTree = std::make_unique<PointIndex>(plan.source);
  }

  plan.K = std::size_t(K);
  plan.surfels.assign(m, Surfel());
  // Double precision for the quadrature candidates (what the solve reads), single for the rest.
  plan.slot.assign(m, 0);
  std::size_t full = 0, single = 0;
  {
    std::vector<unsigned char> quadrature(m, plan.geometry.singlePrecisionSurfels ? 0 : 1);
    for (std::size_t p : candidates)
    {
      quadrature[surfelOf[p]] = 1;
    }
    for (std::size_t q = 0; q < m; ++q)
    {
      plan.slot[q] = quadrature[q] ? std::uint32_t(full++) : PlanData::Single | std::uint32_t(single++);
    }
  }
  plan.packed.assign(6 * plan.K * full, 0.0);
  plan.packedSingle.clear(); // written in full below
  plan.packedSingle.resize(6 * plan.K * single);
  plan.packedNodes.clear();
  plan.packedNodes.resize(plan.K * m);
  std::vector<double> growth(m, 1.0), condition(m, 0.0);
  std::vector<unsigned char> pseudoInverse(m, 0);
  for (std::size_t begin = 0; begin < m; begin += PlanChunk)
  {
    const std::size_t end = std::min(m, begin + PlanChunk);
    parallelFor(end - begin, 8, [&](std::size_t chunkBegin, std::size_t chunkEnd) {
      // Scratch per worker and chunk, not per surfel: allocation was a third of the 1M set-up.
      std::vector<std::size_t> idx;
      std::vector<double> d2;
      std::vector<Eigen::Vector2d> local;
      std::vector<double> rounded;
      ShapeFunctions sf;
      for (long long qq = (long long)(begin + chunkBegin); qq < (long long)(begin + chunkEnd); ++qq)
      {
        const std::size_t q = std::size_t(qq);
        const Eigen::Vector3d& point = plan.source[plan.points[q]];
        Surfel& s = plan.surfels[q];
        nodeTree.nearest(point, K, idx, d2);
        std::sort(idx.begin(), idx.end()); // ascending node index: a < b implies I_a < I_b in assembly
        std::uint32_t* nodesOfQ = plan.packedNodes.data() + plan.K * q;
        std::copy(idx.begin(), idx.end(), nodesOfQ);
        double rK = 0.0;
        for (double d : d2)
        {
          rK = std::max(rK, std::sqrt(d));
        }
        if (plan.geometry.areas.empty())
        {
          double rArea = rK;
          if (surfelTree)
          {
            rArea = surfelTree->kthDistance(point, K + 1);
          }
          // K neighbours within rArea (plus the point itself when it is a node): area per point.
          s.area = Pi * rArea * rArea / double(K + (surfelTree ? 1 : 0));
        }
        else
        {
          s.area = plan.geometry.areas[plan.points[q]];
        }
        const Chart chart = computeChart(point, plan.nodes0, idx);
        local.resize(idx.size());
        for (std::size_t a = 0; a < idx.size(); ++a)
        {
          local[a] = chart.local(plan.nodes0[idx[a]]);
        }
        // 5% beyond the K-th neighbour so that it keeps a (small) weight.
        const double r0 = 1.05 * std::max(rK, 1e-300);
        shapeFunctionsWithSupportGuard(
          local, r0, Eigen::Vector2d::Zero(), plan.geometry.basis, plan.geometry.conditionLimit, sf);
        growth[q] = sf.radius / r0;
        condition[q] = sf.condition;
        pseudoInverse[q] = sf.pseudoInverse ? 1 : 0;
        // Packed straight into the plan's stream (the per-frame kernels' layout); the forms below come
        // from the stored (possibly rounded) values.
        if (plan.single(q))
        {
          rounded.resize(6 * plan.K);
          packShapeFunctions(sf, rounded.data());
          std::copy(rounded.begin(), rounded.end(),
            plan.packedSingle.begin() + std::ptrdiff_t(6 * plan.K * (plan.slot[q] & ~PlanData::Single)));
        }
        else
        {
          packShapeFunctions(sf, plan.packed.data() + 6 * plan.K * plan.slot[q]);
        }
        SurfaceGeometry geo;
        s.valid = plan.geometryAt(q, plan.nodes0, geo);
        s.g0 = geo.g;
        s.b0 = geo.b;
        s.position0 = geo.position;
        s.normal0 = geo.normal;
        if (s.valid)
        {
          s.detail0 = detailFrame(geo).transpose() * (point - geo.position);
        }
        else
        {
          s.g0.setIdentity();
          s.b0.setZero();
        }
      }
    });
    if (!report(progress, 0.05 + 0.8 * double(end) / double(m), "shape functions"))
    {
      return Status::cancelled();
    }
  }
  plan.outputWeight.resize(plan.output.size());
  for (std::size_t j = 0; j < plan.output.size(); ++j)
  {
    plan.outputWeight[j] = counts(j) ? plan.surfels[plan.output[j]].area : 0.0;
  }
  // Statistics over the points (each counted by one process).
  double sums[4] = { 0.0, 0.0, 0.0, 0.0 }; // valid, pseudo-inverse charts, support growth, points
  double maxCondition = 0.0;
  for (std::size_t j = 0; j < plan.output.size(); ++j)
  {
    if (counts(j))
    {
      const std::size_t q = plan.output[j];
      sums[0] += plan.surfels[q].valid ? 1 : 0;
      sums[1] += pseudoInverse[q];
      sums[2] += growth[q];
      sums[3] += 1;
      maxCondition = std::max(maxCondition, condition[q]);
    }
  }
  reduce(sums, 4, ReduceOp::Sum);
  reduce(&maxCondition, 1, ReduceOp::Max);
  const std::size_t valid = std::size_t(sums[0]);
  stats.pseudoInverseCharts = int(sums[1]);
  stats.maxMomentCondition = maxCondition;
  stats.meanSupportGrowth = sums[2] / double(n);
  if (valid < n / 2 + 1)
  {
    return Status::invalid("the surface approximant is degenerate at " + std::to_string(n - valid) + " of " +
      std::to_string(n) +
      " points (nearly coincident or collinear neighbourhoods): raise NeighborhoodSize "
      "or remove duplicate points");
  }
  return Status::success();
}

} // namespace pointmorph
