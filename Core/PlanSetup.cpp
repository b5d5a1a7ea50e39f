// PointMorph Core, stage 1: the plan. From the source points and the GeometryOptions: simulation nodes
// (Pauly 2002 hierarchical clustering), the quadrature points (the same clustering), which surfels this
// process stores (its own points and the quadrature points), the surfels themselves (Surfels.cpp),
// quadrature weights and lumped node masses (sums over every point), and the stiffness pattern with
// CHOLMOD's symbolic analysis.
#include "MorphPlanImpl.h"

#include "Neighborhoods.h"
#include "NodeSampling.h"
#include "Parallel.h"

#include <Eigen/Dense>

#include <cmath>
#include <numeric>
#include <string>

namespace pointmorph
{

namespace
{
// Nodes by need never go below this many (a well-posed shell with K = 24 neighbours per surfel).
constexpr std::size_t MinimumNeedNodes = 64;
// Quadrature points per node when the nodes are a subset: 2 is the knee (measured: bar 4000/512 same arc
// error 3.5e-5 as with 4 in 0.25 s instead of 0.46 s; torus 12000/1024 same edge error, 24% faster;
// horse and cat edge deviation +5-6%, 17-30% faster).
constexpr std::size_t QuadraturePerNode = 2;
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
  if (plan.geometry.placement == NodePlacement::Need || plan.geometry.placement == NodePlacement::Automatic)
  {
    // The nodes follow the deformation: chosen by setTarget (placeNodesByNeed; prepareAutomaticModel,
    // ModelControl.cpp, which first decides whether the scene is articulated).
    return Status::success();
  }
  std::size_t wanted = plan.geometry.numberOfNodes;
  if (wanted == 0)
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
  return buildReadyModel(std::move(nodes), progress);
}

Status MorphPlanImpl::buildReadyModel(std::vector<std::size_t> nodes, const ProgressCallback& progress)
{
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
  const std::size_t m = plan.surfels.size();
  orientation.sign.clear();
  orientation.reference.clear();
  const std::vector<double>& given = orientation.given;
  if (given.size() != 3 * plan.source.size() || m == 0)
  {
    return;
  }
  std::vector<std::int8_t> sign(m, 1);
  std::vector<Eigen::Vector3d> reference(m, Eigen::Vector3d::Zero());
  const double trust = std::cos(MorphPlan::EstimatedNormalTrust);
  for (std::size_t q = 0; q < m; ++q)
  {
    const double* g = given.data() + 3 * plan.points[q];
    const Eigen::Vector3d r(g[0], g[1], g[2]);
    const double d = r.dot(plan.surfels[q].normal0);
    sign[q] = std::isfinite(d) && d < 0.0 ? -1 : 1;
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

// Which surfels this process stores: its output points and the quadrature candidates (serial: all, in
// point order). Returns, per source point, its surfel (or NoSurfel).
std::vector<std::uint32_t> MorphPlanImpl::storeSurfels(const std::vector<std::size_t>& candidates)
{
  const std::size_t n = plan.source.size();
  constexpr std::uint32_t NoSurfel = UINT32_MAX;
  std::vector<std::uint32_t> surfelOf(n, NoSurfel);
  const std::vector<std::size_t>& outputs = distribution.points;
  if (!distribution.reduce)
  {
    plan.points.resize(n);
    for (std::size_t q = 0; q < n; ++q)
    {
      plan.points[q] = surfelOf[q] = std::uint32_t(q);
    }
    plan.output = plan.points;
    return surfelOf;
  }
  std::vector<unsigned char> needed(n, 0);
  for (std::size_t p : outputs)
  {
    needed[p] = 1;
  }
  for (std::size_t p : candidates)
  {
    needed[p] = 1;
  }
  plan.points.clear();
  for (std::size_t p = 0; p < n; ++p)
  {
    if (needed[p])
    {
      surfelOf[p] = std::uint32_t(plan.points.size());
      plan.points.push_back(std::uint32_t(p));
    }
  }
  plan.output.resize(outputs.size());
  for (std::size_t j = 0; j < outputs.size(); ++j)
  {
    plan.output[j] = surfelOf[outputs[j]];
  }
  return surfelOf;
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
  const int K = std::min<int>(modelNeighbours(), int(plan.nodes0.size()));
  stats.neighbors = K;
  if (!report(progress, 0.05, "neighbourhoods"))
  {
    return Status::cancelled();
  }
  // Quadrature points: every point while the nodes are all the points; with fewer nodes, a clustered
  // subset (QuadraturePerNode per node) chosen by the source's shape alone, so before the surfels: a
  // process then stores only the surfels of its own points and of the quadrature points.
  std::size_t wanted = plan.geometry.numberOfQuadraturePoints;
  if (wanted == 0)
  {
    wanted = plan.nodes0.size() == n ? n : std::min(n, QuadraturePerNode * plan.nodes0.size());
  }
  wanted = std::min(wanted, n);
  std::vector<std::size_t> candidates;
  if (wanted == n)
  {
    candidates.resize(n);
    std::iota(candidates.begin(), candidates.end(), std::size_t(0));
  }
  else
  {
    // By the source's shape also with nodes by need: quadrature that followed the need as well was no
    // better on the partial bend (arc error 1.090e-4 against 1.086e-4) and worse on horse-01 at 1024
    // nodes (edge distortion 0.0069 against 0.0059), the parts with few nodes being under-integrated.
    candidates = selectNodesByClustering(plan.source, wanted);
  }
  const std::vector<std::uint32_t> surfelOf = storeSurfels(candidates);

  if (Status s = buildSurfels(candidates, surfelOf, K, progress); !s)
  {
    return s;
  }
  if (Status s = chooseQuadrature(candidates, surfelOf, wanted == n, progress); !s)
  {
    return s;
  }
  return setPattern();
}

// Quadrature points: the valid candidates. Every surfel weighs its own area when all points are
// quadrature points; with a subset, each weighs the areas of the points nearest to it (a global sum).
// The energy then costs O(nodes), not O(surfels), per assembly: the nodes' approximant cannot resolve
// more than a few quadrature points per node anyway.
Status MorphPlanImpl::chooseQuadrature(const std::vector<std::size_t>& candidates,
  const std::vector<std::uint32_t>& surfelOf, bool everyPoint, const ProgressCallback& progress)
{
  plan.quadrature.clear();
  for (std::size_t p : candidates)
  {
    if (plan.surfels[surfelOf[p]].valid)
    {
      plan.quadrature.push_back(surfelOf[p]);
    }
  }
  if (everyPoint)
  {
    plan.quadratureWeight.resize(plan.quadrature.size());
    for (std::size_t j = 0; j < plan.quadrature.size(); ++j)
    {
      plan.quadratureWeight[j] = plan.surfels[plan.quadrature[j]].area;
    }
  }
  else
  {
    Points reps(plan.quadrature.size());
    for (std::size_t j = 0; j < reps.size(); ++j)
    {
      reps[j] = plan.source[plan.points[plan.quadrature[j]]];
    }
    const PointIndex index(reps);
    plan.quadratureWeight.assign(plan.quadrature.size(), 0.0);
    // The nearest quadrature point of every output point in parallel, then the sums in point order
    // (the same sums whatever the thread count).
    std::vector<std::uint32_t> nearest(plan.output.size());
    parallelFor(plan.output.size(), 1024, [&](std::size_t begin, std::size_t end) {
      std::vector<std::size_t> idx;
      std::vector<double> d2;
      for (std::size_t j = begin; j < end; ++j)
      {
        index.nearest(plan.source[plan.outputPoint(j)], 1, idx, d2);
        nearest[j] = std::uint32_t(idx[0]);
      }
    });
    for (std::size_t j = 0; j < plan.output.size(); ++j)
    {
      if (counts(j))
      {
        plan.quadratureWeight[nearest[j]] += plan.surfels[plan.output[j]].area;
      }
    }
    reduce(plan.quadratureWeight.data(), plan.quadratureWeight.size(), ReduceOp::Sum);
  }
  if (!report(progress, 0.9, "quadrature"))
  {
    return Status::cancelled();
  }
  // Lumped node masses for the rigid-mode constraint: a sum over every point.
  plan.nodeMass.assign(plan.nodes0.size(), 0.0);
  for (std::size_t j = 0; j < plan.output.size(); ++j)
  {
    if (counts(j))
    {
      const std::size_t q = plan.output[j];
      const std::uint32_t* nodes = plan.nodesOf(q);
      for (std::size_t a = 0; a < plan.K; ++a)
      {
        plan.nodeMass[nodes[a]] += plan.surfels[q].area * plan.phi(q, a);
      }
    }
  }
  reduce(plan.nodeMass.data(), plan.nodeMass.size(), ReduceOp::Sum);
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
    const std::uint32_t* nodes = plan.nodesOf(plan.quadrature[j]);
    lists[j].assign(nodes, nodes + plan.K);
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
