// PointMorph Core, stage 1: the plan. From the source points and the GeometryOptions: simulation nodes
// (Pauly 2002 hierarchical clustering), K nearest nodes per surfel, PCA charts, quadratic-basis MLS
// shape functions with full derivatives, source forms and detail offsets, quadrature points and
// weights, lumped node masses, and the stiffness pattern with CHOLMOD's symbolic analysis.
#include "MorphPlanImpl.h"

#include "Charts.h"
#include "Neighborhoods.h"
#include "NodeSampling.h"
#include "Parallel.h"

#include <Eigen/Dense>

#include <cmath>
#include <string>

namespace pointmorph
{

namespace
{
constexpr std::size_t AutomaticNodeLimit = 2048;
// Nodes by need never go below this many (a well-posed shell with K = 24 neighbours per surfel).
constexpr std::size_t MinimumNeedNodes = 64;
// Surfels per chunk of the plan's shape-function loop (progress and abort are polled between chunks).
constexpr std::size_t PlanChunk = 1024;
// Quadrature points per node when the nodes are a subset: 2 is the knee (measured: bar 4000/512 same arc
// error 3.5e-5 as with 4 in 0.25 s instead of 0.46 s; torus 12000/1024 same edge error, 24% faster;
// horse and cat edge deviation +5-6%, 17-30% faster).
constexpr std::size_t QuadraturePerNode = 2;
constexpr double Pi = 3.14159265358979323846;
} // namespace

// Plan: nodes, neighbourhoods, charts, shape functions, source forms, sparsity and symbolic analysis.
Status MorphPlanImpl::buildPlan(const ProgressCallback& progress)
{
  const std::size_t n = plan.source.size();
  Eigen::Vector3d lo = plan.source[0], hi = plan.source[0];
  for (const auto& p : plan.source)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  stats.diagonal = (hi - lo).norm();
  stats.surfels = n;
  if (plan.geometry.placement == NodePlacement::Need)
  {
    return Status::success(); // the nodes follow the deformation: chosen by setTarget (placeNodesByNeed)
  }
  std::size_t wanted = plan.geometry.numberOfNodes;
  if (plan.geometry.placement == NodePlacement::Automatic)
  {
    wanted = firstAutomaticNodes(); // the node count follows the tolerance: ModelControl.cpp
  }
  else if (wanted == 0)
  {
    wanted = std::min(n, AutomaticNodeLimit);
  }
  return buildModel(selectNodesByClustering(plan.source, wanted), progress);
}

// Nodes by need: the target is known, so each cluster's rigid-fit residual says how far it is from
// moving rigidly. Rebuilds the model only when the nodes differ from the current ones (a new target
// that asks for the same nodes keeps the shape functions, quadrature and symbolic analysis).
Status MorphPlanImpl::placeNodesByNeed(const ProgressCallback& progress)
{
  const std::size_t n = plan.source.size();
  NeedClustering rule;
  rule.floor = plan.geometry.needFloor;
  if (plan.geometry.numberOfNodes > 0)
  {
    rule.minCount = rule.maxCount = plan.geometry.numberOfNodes;
  }
  else
  {
    rule.maxCount = std::min(n, AutomaticNodeLimit);
    rule.minCount = std::min(n, MinimumNeedNodes);
    rule.stopBelow = plan.geometry.needStop * double(n);
  }
  std::vector<std::size_t> nodes = selectNodesByNeed(plan.source, target.points, rule);
  if (!plan.surfels.empty() && nodes == plan.nodeIndex)
  {
    return Status::success();
  }
  if (Status s = buildModel(std::move(nodes), progress); !s)
  {
    // A model left half built (cancelled, or degenerate) must not pass for one the next target keeps.
    plan.surfels.clear();
    plan.nodeIndex.clear();
    plan.nodes0.clear();
    return s;
  }
  prepareMaterial();
  orient();
  return Status::success();
}

void MorphPlanImpl::orient()
{
  const std::size_t n = plan.surfels.size();
  orientation.sign.clear();
  orientation.reference.clear();
  const std::vector<double>& given = orientation.given;
  if (given.size() != 3 * n || n == 0)
  {
    return;
  }
  std::vector<double> sign(n, 1.0);
  std::vector<Eigen::Vector3d> reference(n, Eigen::Vector3d::Zero());
  const double trust = std::cos(MorphPlan::EstimatedNormalTrust);
  for (std::size_t q = 0; q < n; ++q)
  {
    const Eigen::Vector3d r(given[3 * q], given[3 * q + 1], given[3 * q + 2]);
    const double d = r.dot(plan.surfels[q].normal0);
    sign[q] = std::isfinite(d) && d < 0.0 ? -1.0 : 1.0;
    const double length = r.norm();
    // An estimate is used only where the chart disagrees with it (MorphPlan::EstimatedNormalTrust).
    if (std::isfinite(length) && length > 0.0 && (!orientation.estimated || std::abs(d) / length < trust))
    {
      reference[q] = r / length;
    }
  }
  orientation.sign = std::move(sign);
  orientation.reference = std::move(reference);
}

// The model on given nodes: neighbourhoods, charts, shape functions, source forms, quadrature, pattern.
Status MorphPlanImpl::buildModel(std::vector<std::size_t> nodes, const ProgressCallback& progress)
{
  const std::size_t n = plan.source.size();
  plan.nodeIndex = std::move(nodes);
  plan.nodes0.resize(plan.nodeIndex.size());
  for (std::size_t i = 0; i < plan.nodeIndex.size(); ++i)
  {
    plan.nodes0[i] = plan.source[plan.nodeIndex[i]];
  }
  stats.nodes = plan.nodes0.size();
  const int K = std::min<int>(plan.geometry.neighborhoodSize, int(plan.nodes0.size()));
  stats.neighbors = K;
  if (!report(progress, 0.05, "neighbourhoods"))
  {
    return Status::cancelled();
  }

  const PointIndex nodeTree(plan.nodes0);
  std::unique_ptr<PointIndex> surfelTree;
  const bool allNodes = plan.nodes0.size() == n;
  if (plan.geometry.areas.empty() && !allNodes)
  {
    surfelTree = std::make_unique<PointIndex>(plan.source);
  }

  plan.surfels.assign(n, Surfel());
  std::vector<double> growth(n, 1.0);
  for (std::size_t begin = 0; begin < n; begin += PlanChunk)
  {
    const std::size_t end = std::min(n, begin + PlanChunk);
    parallelFor(end - begin, 8, [&](std::size_t chunkBegin, std::size_t chunkEnd) {
      for (long long qq = (long long)(begin + chunkBegin); qq < (long long)(begin + chunkEnd); ++qq)
      {
        const std::size_t q = std::size_t(qq);
        Surfel& s = plan.surfels[q];
        std::vector<std::size_t> idx;
        std::vector<double> d2;
        nodeTree.nearest(plan.source[q], K, idx, d2);
        std::sort(idx.begin(), idx.end()); // ascending node index: a < b implies I_a < I_b in assembly
        s.nodes = idx;
        double rK = 0.0;
        for (double d : d2)
        {
          rK = std::max(rK, std::sqrt(d));
        }
        if (plan.geometry.areas.empty())
        {
          std::vector<std::size_t> sidx;
          std::vector<double> sd2;
          double rArea = rK;
          if (surfelTree)
          {
            surfelTree->nearest(plan.source[q], K + 1, sidx, sd2);
            rArea = std::sqrt(sd2.back());
          }
          // K neighbours within rArea (plus the point itself when it is a node): area per point.
          s.area = Pi * rArea * rArea / double(K + (surfelTree ? 1 : 0));
        }
        else
        {
          s.area = plan.geometry.areas[q];
        }
        const Chart chart = computeChart(plan.source[q], plan.nodes0, s.nodes);
        std::vector<Eigen::Vector2d> local(s.nodes.size());
        for (std::size_t a = 0; a < s.nodes.size(); ++a)
        {
          local[a] = chart.local(plan.nodes0[s.nodes[a]]);
        }
        // 5% beyond the K-th neighbour so that it keeps a (small) weight.
        const double r0 = 1.05 * std::max(rK, 1e-300);
        shapeFunctionsWithSupportGuard(
          local, r0, Eigen::Vector2d::Zero(), plan.geometry.basis, plan.geometry.conditionLimit, s.sf);
        growth[q] = s.sf.radius / r0;
        SurfaceGeometry geo;
        s.valid = evaluateGeometry(s.sf, s.nodes, plan.nodes0, geo);
        s.g0 = geo.g;
        s.b0 = geo.b;
        s.position0 = geo.position;
        s.normal0 = geo.normal;
        if (s.valid)
        {
          s.detail0 = detailFrame(geo).transpose() * (plan.source[q] - geo.position);
        }
        else
        {
          s.g0.setIdentity();
          s.b0.setZero();
        }
      }
    });
    if (!report(progress, 0.05 + 0.8 * double(end) / double(n), "shape functions"))
    {
      return Status::cancelled();
    }
  }
  // Pack shape functions and node lists contiguously for the per-frame kernels; drop the loose copies.
  plan.K = std::size_t(K);
  plan.packed.clear();
  plan.packed.reserve(6 * plan.K * n);
  plan.packedNodes.resize(plan.K * n);
  for (std::size_t q = 0; q < n; ++q)
  {
    Surfel& s = plan.surfels[q];
    packShapeFunctions(s.sf, plan.packed);
    std::copy(s.nodes.begin(), s.nodes.end(), plan.packedNodes.begin() + std::ptrdiff_t(plan.K * q));
    s.sf.phi = std::vector<double>();
    s.sf.d1 = s.sf.d2 = s.sf.d11 = s.sf.d12 = s.sf.d22 = std::vector<double>();
  }
  std::size_t valid = 0;
  double growthSum = 0.0;
  plan.areaWeights.resize(n);
  for (std::size_t q = 0; q < n; ++q)
  {
    const Surfel& s = plan.surfels[q];
    stats.pseudoInverseCharts += s.sf.pseudoInverse ? 1 : 0;
    stats.maxMomentCondition = std::max(stats.maxMomentCondition, s.sf.condition);
    growthSum += growth[q];
    valid += s.valid ? 1 : 0;
    plan.areaWeights[q] = s.area;
  }
  stats.meanSupportGrowth = growthSum / double(n);
  if (valid < n / 2 + 1)
  {
    return Status::invalid("the surface approximant is degenerate at " + std::to_string(n - valid) + " of " +
      std::to_string(n) +
      " points (nearly coincident or collinear neighbourhoods): raise NeighborhoodSize "
      "or remove duplicate points");
  }
  if (Status s = chooseQuadrature(progress); !s)
  {
    return s;
  }
  return setPattern();
}

// Quadrature points: every surfel while the nodes are all the points; with fewer nodes, a clustered
// subset (QuadraturePerNode per node) whose weights are the areas of the surfels nearest to each.
// The energy then costs O(nodes), not O(surfels), per assembly: the nodes' approximant cannot resolve
// more than a few quadrature points per node anyway.
Status MorphPlanImpl::chooseQuadrature(const ProgressCallback& progress)
{
  const std::size_t n = plan.surfels.size();
  std::size_t wanted = plan.geometry.numberOfQuadraturePoints;
  if (wanted == 0)
  {
    wanted = plan.nodes0.size() == n ? n : std::min(n, QuadraturePerNode * plan.nodes0.size());
  }
  wanted = std::min(wanted, n);
  std::vector<std::size_t> candidates;
  plan.quadrature.clear();
  if (wanted == n)
  {
    for (std::size_t q = 0; q < n; ++q)
    {
      if (plan.surfels[q].valid)
      {
        plan.quadrature.push_back(q);
      }
    }
    plan.quadratureWeight.resize(plan.quadrature.size());
    for (std::size_t j = 0; j < plan.quadrature.size(); ++j)
    {
      plan.quadratureWeight[j] = plan.surfels[plan.quadrature[j]].area;
    }
  }
  else
  {
    // By the source's shape also with nodes by need: quadrature that followed the need as well was no
    // better on the partial bend (arc error 1.090e-4 against 1.086e-4) and worse on horse-01 at 1024
    // nodes (edge distortion 0.0069 against 0.0059), the parts with few nodes being under-integrated.
    for (std::size_t q : selectNodesByClustering(plan.source, wanted))
    {
      if (plan.surfels[q].valid)
      {
        plan.quadrature.push_back(q);
      }
    }
    Points reps(plan.quadrature.size());
    for (std::size_t j = 0; j < reps.size(); ++j)
    {
      reps[j] = plan.source[plan.quadrature[j]];
    }
    const PointIndex index(reps);
    plan.quadratureWeight.assign(plan.quadrature.size(), 0.0);
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t q = 0; q < n; ++q)
    {
      index.nearest(plan.source[q], 1, idx, d2);
      plan.quadratureWeight[idx[0]] += plan.surfels[q].area;
    }
  }
  if (!report(progress, 0.9, "quadrature"))
  {
    return Status::cancelled();
  }
  // Lumped node masses for the rigid-mode constraint.
  plan.nodeMass.assign(plan.nodes0.size(), 0.0);
  for (std::size_t q = 0; q < n; ++q)
  {
    const double* c = plan.coeffs(q);
    const std::uint32_t* nodes = plan.nodesOf(q);
    for (std::size_t a = 0; a < plan.K; ++a)
    {
      plan.nodeMass[nodes[a]] += plan.surfels[q].area * c[6 * a];
    }
  }
  double mean = 0.0;
  for (double m : plan.nodeMass)
  {
    mean += std::abs(m);
  }
  mean /= double(plan.nodeMass.size());
  for (double& m : plan.nodeMass)
  {
    m = std::max(m, 1e-3 * mean); // MLS weights may dip below zero at a rim; keep the metric positive
  }
  return Status::success();
}

Status MorphPlanImpl::setPattern()
{
  std::vector<std::vector<std::size_t>> lists(plan.quadrature.size());
  for (std::size_t j = 0; j < plan.quadrature.size(); ++j)
  {
    lists[j] = plan.surfels[plan.quadrature[j]].nodes;
  }
  if (Status s = plan.system.setPattern(plan.nodes0.size(), lists, solver.solver); !s)
  {
    return s;
  }
  if (plan.system.matrixNonZeros() >= std::size_t(UINT32_MAX))
  {
    return Status::numerical("the stiffness matrix is too large: lower NumberOfNodes or NeighborhoodSize");
  }
  // Value offsets of every node pair of every quadrature point, found once instead of per assembly.
  plan.blockOffsetStart.resize(plan.quadrature.size() + 1);
  plan.blockOffsetStart[0] = 0;
  for (std::size_t j = 0; j < plan.quadrature.size(); ++j)
  {
    const std::size_t K = lists[j].size();
    plan.blockOffsetStart[j + 1] = plan.blockOffsetStart[j] + K * (K + 1) / 2;
  }
  plan.blockOffsets.resize(plan.blockOffsetStart.back());
  // Work per node column (blocks (a, b), a <= b, land in column nodes[b]): splits the assembly.
  plan.columnWork.assign(plan.nodes0.size(), 0.0);
  for (const auto& list : lists)
  {
    for (std::size_t b = 0; b < list.size(); ++b)
    {
      plan.columnWork[list[b]] += double(b + 1);
    }
  }
  parallelFor(plan.quadrature.size(), 64, [&](std::size_t chunkBegin, std::size_t chunkEnd) {
    for (long long jj = (long long)chunkBegin; jj < (long long)chunkEnd; ++jj)
    {
      const auto& list = lists[std::size_t(jj)];
      std::size_t p = plan.blockOffsetStart[std::size_t(jj)];
      for (std::size_t b = 0; b < list.size(); ++b)
      {
        for (std::size_t a = 0; a <= b; ++a)
        {
          plan.blockOffsets[p++] = std::uint32_t(plan.system.blockOffset(list[a], list[b]));
        }
      }
    }
  });
  path.scratchFactor.reset();
  return Status::success();
}

} // namespace pointmorph
