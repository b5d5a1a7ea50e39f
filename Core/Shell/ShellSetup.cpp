// PointMorph Core, Shell, set-up: the model of a source point set. Simulation nodes (Pauly 2002
// hierarchical clustering), the quadrature points (the same clustering), which surfels this process
// stores (its own points and the quadrature points), the surfels themselves (Surfels.cpp), quadrature
// weights and lumped node masses (sums over every point), and the stiffness pattern with CHOLMOD's
// symbolic analysis.
#include "Shell/ShellModel.h"

#include "Geometry/Neighborhoods.h"
#include "Geometry/NodeSampling.h"
#include "Numerics/Parallel.h"
#include "Shell/ShellEnergy.h" // MaxKernelNeighbors

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace pointmorph
{

namespace
{
// Quadrature points per node when the nodes are a subset: 2 is the knee (measured: bar 4000/512 same arc
// error 3.5e-5 as with 4 in 0.25 s instead of 0.46 s; torus 12000/1024 same edge error, 24% faster;
// horse and cat edge deviation +5-6%, 17-30% faster).
constexpr std::size_t QuadraturePerNode = 2;
} // namespace

void ShellModel::measureSource()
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
}

Status ShellModel::buildByShape(int neighbours, const ProgressCallback& progress)
{
  std::size_t wanted = plan.geometry.numberOfNodes;
  if (wanted == 0)
  {
    wanted = std::min(plan.source.size(), AutomaticNodeLimit);
  }
  return buildModel(selectNodesByClustering(plan.source, wanted), neighbours, progress);
}

// Which surfels this process stores: its output points and the quadrature candidates (serial: all, in
// point order). Returns, per source point, its surfel (or NoSurfel).
std::vector<std::uint32_t> ShellModel::storeSurfels(const std::vector<std::size_t>& candidates)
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

// K nearest nodes span about K points / nodes points. As the nodes near the points the supports shrink to
// K points, and on an uneven sampling the approximant then follows the points' own roughness: cat-05 with
// every point a node (7207, K = 24) bent 1.20x as far from the interpolated dihedral angles as with 2048
// nodes (K = 24 nodes span some 84 points there), and changed edges 1.20x and areas 1.14x as much; with
// K = 40 1.02x, 1.02x and 1.02x, with K = 48 the same, at 4096 nodes K = 32 (56 points) 1.01x / 1.00x /
// 1.00x against K = 24 (42 points) 1.02x / 1.02x / 1.01x (Benchmarks/FIDELITY.md, node study). So a support
// holds at least SupportPoints points. At most points / SupportShare: a small input keeps supports that
// are a small part of its surface (its charts must stay local).
int ShellModel::supportNeighbours(int neighbours, std::size_t nodes, std::size_t points)
{
  constexpr double SupportPoints = 40.0;
  constexpr std::size_t SupportShare = 16;
  int K = neighbours;
  if (points > 0 && nodes > 0)
  {
    const int dense = int(std::ceil(SupportPoints * double(nodes) / double(points)));
    K = std::max(K, std::min(dense, int(std::min<std::size_t>(points / SupportShare, MaxKernelNeighbors))));
  }
  return std::min<int>(K, int(nodes));
}

// The model on given nodes: neighbourhoods, charts, shape functions, source forms, quadrature, pattern.
Status ShellModel::buildModel(
  std::vector<std::size_t> nodes, int neighbours, const ProgressCallback& progress)
{
  const std::size_t n = plan.source.size();
  plan.nodeIndex = std::move(nodes);
  plan.nodes0.resize(plan.nodeIndex.size());
  for (std::size_t i = 0; i < plan.nodeIndex.size(); ++i)
  {
    plan.nodes0[i] = plan.source[plan.nodeIndex[i]];
  }
  stats.nodes = plan.nodes0.size();
  const int K = supportNeighbours(neighbours, plan.nodes0.size(), n);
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
Status ShellModel::chooseQuadrature(const std::vector<std::size_t>& candidates,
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

Status ShellModel::setPattern()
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
  plan.scratchFactor.reset();
  return Status::success();
}

} // namespace pointmorph
