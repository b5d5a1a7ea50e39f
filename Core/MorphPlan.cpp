#include "MorphPlan.h"

#include "Charts.h"
#include "Neighborhoods.h"
#include "NodeSampling.h"
#include "Parallel.h"
#include "RigidPlacement.h"
#include "ShapeFunctions.h"
#include "ShellStrain.h"
#include "SparseSystem.h"
#include "SurfaceGeometry.h"
#include "Validation.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <cmath>
#include <numeric>

namespace pointmorph
{

namespace
{
constexpr std::size_t AutomaticNodeLimit = 2048;
// Surfels per chunk of the plan's shape-function loop (progress and abort are polled between chunks).
constexpr std::size_t PlanChunk = 1024;
constexpr std::size_t MaxNeighbors = 256;
// Quadrature points per node when the nodes are a subset: 2 is the knee (measured: bar 4000/512 same arc
// error 3.5e-5 as with 4 in 0.25 s instead of 0.46 s; torus 12000/1024 same edge error, 24% faster;
// horse and cat edge deviation +5-6%, 17-30% faster).
constexpr std::size_t QuadraturePerNode = 2;
constexpr double FinalTolerance = 1e-6;
constexpr int MaxExtraFinalIterations = 20;
// Light loops (a frame's surfel evaluation, a right-hand side) go parallel only above this much work
// (surfels x neighbours, ~4000 surfels at K = 24): below it, starting and joining threads costs more than
// the loop saves (torus 12000 surfels: 1.35 ms per frame on two threads against 1.6 ms on one).
constexpr std::size_t ParallelWork = 100000;
// The frame cache (jets of every cached state and tangent, see cacheStateJets) is kept up to this size;
// larger plans evaluate frames from the node positions instead.
constexpr std::size_t FrameCacheBudgetBytes = std::size_t(256) << 20;
constexpr double Pi = 3.14159265358979323846;

bool report(const ProgressCallback& cb, double fraction, const char* stage)
{
  return !cb || cb(std::min(1.0, std::max(0.0, fraction)), stage);
}

Eigen::Matrix3d cross(const Eigen::Vector3d& v)
{
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Orthonormal frame (e1, n x e1, n) of a geometry: carries each surfel's detail offset.
Eigen::Matrix3d detailFrame(const SurfaceGeometry& g)
{
  Eigen::Matrix3d F;
  const Eigen::Vector3d e1 = g.a1.normalized();
  F.col(0) = e1;
  F.col(1) = g.normal.cross(e1);
  F.col(2) = g.normal;
  return F;
}
} // namespace

/// Per surfel (one per input point; each is also a quadrature point).
struct Surfel
{
  std::vector<std::size_t> nodes; // sorted node indices
  ShapeFunctions sf;
  double area = 0.0;
  bool valid = true;                                 // source geometry well defined
  Eigen::Matrix2d g0, b0;                            // source forms
  Eigen::Vector3d position0;                         // approximant at the source
  Eigen::Vector3d detail0 = Eigen::Vector3d::Zero(); // p_q - position0 in the source detail frame
};

struct StepState
{
  std::vector<Eigen::Vector3d> x; // node positions x(t_k)
  std::vector<Eigen::Vector3d> v; // path tangent dx/dt at t_k (K(x_k) v = d f / d t)
};

class MorphPlanImpl
{
public:
  GeometryOptions geometry;
  SolverOptions solver;
  bool solverSet = false;
  Points source;
  std::vector<std::size_t> nodeIndex;
  Points nodes0;
  std::vector<Surfel> surfels;
  SparseSystem system;
  PlanStatistics stats;

  // Target.
  bool hasTarget = false;
  Points target;
  std::vector<Eigen::Matrix2d> gT, bT;
  std::vector<Eigen::Vector3d> detailT;
  bool rigidTarget = false;
  double targetDiagonal = 0.0;
  RigidMotion rigidTargetMotion;

  // Solver-derived.
  std::vector<double> alpha, beta;
  std::vector<Eigen::Matrix3d> D;
  std::vector<StepState> states;
  bool statesReady = false;
  // Frame cache: per cached state k, per surfel, the jets of x_k and of v_k (2 x 18 doubles). A frame
  // between t_k and t_k+1 combines four jets with the Hermite weights instead of summing K neighbours.
  std::vector<std::vector<ApproximantJet>> stateJets;
  RigidMotion endAlignment; // y(1) -> target
  std::vector<double> areaWeights;
  std::vector<double> nodeMass;           // lumped: sum_q w_q phi_I(q)
  std::size_t K = 0;                      // neighbours per surfel (the same for all)
  std::vector<double> packed;             // per surfel, per neighbour: phi, d1, d2, d11, d12, d22
  std::vector<std::uint32_t> packedNodes; // per surfel: its K node indices (ascending)
  const double* coeffs(std::size_t q) const { return packed.data() + 6 * K * q; }
  const std::uint32_t* nodesOf(std::size_t q) const { return packedNodes.data() + K * q; }
  bool geometryAt(std::size_t q, const std::vector<Eigen::Vector3d>& x, SurfaceGeometry& g) const
  {
    return evaluateGeometry(coeffs(q), nodesOf(q), K, x, g);
  }
  std::vector<std::size_t> quadrature;     // surfels that are quadrature points
  std::vector<double> quadratureWeight;    // their areas (cluster sums when subsampled)
  std::vector<std::uint32_t> blockOffsets; // per quadrature point: value offset of each node pair
  std::vector<std::size_t> blockOffsetStart;
  std::vector<double> columnWork;                     // per node column: stiffness blocks added per assembly
  std::shared_ptr<const Factorization> scratchFactor; // reused for factors that are not cached

  Status chooseQuadrature(const ProgressCallback& progress);
  Status setPattern();

  Status buildPlan(const ProgressCallback& progress);
  Status prepareTarget(const ProgressCallback& progress);
  void prepareMaterial();
  Status computeStates(const ProgressCallback& progress);
  // The continuation's progress callback, polled inside each Gauss-Newton iteration (between assembly,
  // factorisation and solve) so that an abort is honoured within one of those pieces.
  const ProgressCallback* polling = nullptr;
  double pollingFraction = 0.0;
  bool cancelRequested() const { return polling && *polling && !(*polling)(pollingFraction, "continuation"); }
  Status tangent(
    const std::vector<Eigen::Vector3d>& at, const Factorization& factor, std::vector<Eigen::Vector3d>& v);
  Status gaussNewtonStep(std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive,
    std::shared_ptr<const Factorization>* assembled, std::vector<Eigen::Vector3d>* assembledAt = nullptr,
    double* stepSize = nullptr);
  Status assemble(const std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive, bool matrix,
    Eigen::VectorXd& f);
  void projectRigid(const std::vector<Eigen::Vector3d>& x, Eigen::VectorXd& dx) const;
  static void removeRigidLoad(const std::vector<Eigen::Vector3d>& x, Eigen::VectorXd& f);
  void evaluateFrame(const std::vector<Eigen::Vector3d>& x, double t, Frame& out) const;
  template <class JetAt>
  void evaluateSurfels(const JetAt& jetAt, double t, Frame& out) const;
  void cacheStateJets();
  void clearStates()
  {
    statesReady = false;
    states.clear();
    stateJets.clear();
    stats.frameCacheBytes = 0;
  }
  Status frame(double t, Frame& out, const ProgressCallback& progress);
};

// ---------------------------------------------------------------------------------------------------
// Plan: nodes, neighbourhoods, charts, shape functions, source forms, sparsity and symbolic analysis.
Status MorphPlanImpl::buildPlan(const ProgressCallback& progress)
{
  const std::size_t n = source.size();
  Eigen::Vector3d lo = source[0], hi = source[0];
  for (const auto& p : source)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  stats.diagonal = (hi - lo).norm();
  stats.surfels = n;

  std::size_t wanted = geometry.numberOfNodes;
  if (wanted == 0)
  {
    wanted = std::min(n, AutomaticNodeLimit);
  }
  nodeIndex = selectNodesByClustering(source, wanted);
  nodes0.resize(nodeIndex.size());
  for (std::size_t i = 0; i < nodeIndex.size(); ++i)
  {
    nodes0[i] = source[nodeIndex[i]];
  }
  stats.nodes = nodes0.size();
  const int K = std::min<int>(geometry.neighborhoodSize, int(nodes0.size()));
  stats.neighbors = K;
  if (!report(progress, 0.05, "neighbourhoods"))
  {
    return Status::cancelled();
  }

  const PointIndex nodeTree(nodes0);
  std::unique_ptr<PointIndex> surfelTree;
  const bool allNodes = nodes0.size() == n;
  if (geometry.areas.empty() && !allNodes)
  {
    surfelTree = std::make_unique<PointIndex>(source);
  }

  surfels.assign(n, Surfel());
  std::vector<double> growth(n, 1.0);
  for (std::size_t begin = 0; begin < n; begin += PlanChunk)
  {
    const std::size_t end = std::min(n, begin + PlanChunk);
    parallelFor(end - begin, 8, [&](std::size_t chunkBegin, std::size_t chunkEnd) {
      for (long long qq = (long long)(begin + chunkBegin); qq < (long long)(begin + chunkEnd); ++qq)
      {
        const std::size_t q = std::size_t(qq);
        Surfel& s = surfels[q];
        std::vector<std::size_t> idx;
        std::vector<double> d2;
        nodeTree.nearest(source[q], K, idx, d2);
        std::sort(idx.begin(), idx.end()); // ascending node index: a < b implies I_a < I_b in assembly
        s.nodes = idx;
        double rK = 0.0;
        for (double d : d2)
        {
          rK = std::max(rK, std::sqrt(d));
        }
        if (geometry.areas.empty())
        {
          std::vector<std::size_t> sidx;
          std::vector<double> sd2;
          double rArea = rK;
          if (surfelTree)
          {
            surfelTree->nearest(source[q], K + 1, sidx, sd2);
            rArea = std::sqrt(sd2.back());
          }
          // K neighbours within rArea (plus the point itself when it is a node): area per point.
          s.area = Pi * rArea * rArea / double(K + (surfelTree ? 1 : 0));
        }
        else
        {
          s.area = geometry.areas[q];
        }
        const Chart chart = computeChart(source[q], nodes0, s.nodes);
        std::vector<Eigen::Vector2d> local(s.nodes.size());
        for (std::size_t a = 0; a < s.nodes.size(); ++a)
        {
          local[a] = chart.local(nodes0[s.nodes[a]]);
        }
        // 5% beyond the K-th neighbour so that it keeps a (small) weight.
        const double r0 = 1.05 * std::max(rK, 1e-300);
        shapeFunctionsWithSupportGuard(
          local, r0, Eigen::Vector2d::Zero(), geometry.basis, geometry.conditionLimit, s.sf);
        growth[q] = s.sf.radius / r0;
        SurfaceGeometry geo;
        s.valid = evaluateGeometry(s.sf, s.nodes, nodes0, geo);
        s.g0 = geo.g;
        s.b0 = geo.b;
        s.position0 = geo.position;
        if (s.valid)
        {
          s.detail0 = detailFrame(geo).transpose() * (source[q] - geo.position);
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
  this->K = std::size_t(K);
  packed.clear();
  packed.reserve(6 * this->K * n);
  packedNodes.resize(this->K * n);
  for (std::size_t q = 0; q < n; ++q)
  {
    Surfel& s = surfels[q];
    packShapeFunctions(s.sf, packed);
    std::copy(s.nodes.begin(), s.nodes.end(), packedNodes.begin() + std::ptrdiff_t(this->K * q));
    s.sf.phi = std::vector<double>();
    s.sf.d1 = s.sf.d2 = s.sf.d11 = s.sf.d12 = s.sf.d22 = std::vector<double>();
  }
  std::size_t valid = 0;
  double growthSum = 0.0;
  areaWeights.resize(n);
  for (std::size_t q = 0; q < n; ++q)
  {
    const Surfel& s = surfels[q];
    stats.pseudoInverseCharts += s.sf.pseudoInverse ? 1 : 0;
    stats.maxMomentCondition = std::max(stats.maxMomentCondition, s.sf.condition);
    growthSum += growth[q];
    valid += s.valid ? 1 : 0;
    areaWeights[q] = s.area;
  }
  stats.meanSupportGrowth = growthSum / double(n);
  if (valid < n / 2 + 1)
  {
    return Status::invalid("the surface approximant is degenerate at " + std::to_string(n - valid) + " of " +
      std::to_string(n) +
      " points (nearly coincident or collinear neighbourhoods): raise NeighborhoodSize "
      "or remove duplicate points");
  }
  return Status::success();
}

// Quadrature points: every surfel while the nodes are all the points; with fewer nodes, a clustered
// subset (QuadraturePerNode per node) whose weights are the areas of the surfels nearest to each.
// The energy then costs O(nodes), not O(surfels), per assembly: the nodes' approximant cannot resolve
// more than a few quadrature points per node anyway.
Status MorphPlanImpl::chooseQuadrature(const ProgressCallback& progress)
{
  const std::size_t n = surfels.size();
  std::size_t wanted = geometry.numberOfQuadraturePoints;
  if (wanted == 0)
  {
    wanted = nodes0.size() == n ? n : std::min(n, QuadraturePerNode * nodes0.size());
  }
  wanted = std::min(wanted, n);
  std::vector<std::size_t> candidates;
  quadrature.clear();
  if (wanted == n)
  {
    for (std::size_t q = 0; q < n; ++q)
    {
      if (surfels[q].valid)
      {
        quadrature.push_back(q);
      }
    }
    quadratureWeight.resize(quadrature.size());
    for (std::size_t j = 0; j < quadrature.size(); ++j)
    {
      quadratureWeight[j] = surfels[quadrature[j]].area;
    }
  }
  else
  {
    for (std::size_t q : selectNodesByClustering(source, wanted))
    {
      if (surfels[q].valid)
      {
        quadrature.push_back(q);
      }
    }
    Points reps(quadrature.size());
    for (std::size_t j = 0; j < reps.size(); ++j)
    {
      reps[j] = source[quadrature[j]];
    }
    const PointIndex index(reps);
    quadratureWeight.assign(quadrature.size(), 0.0);
    std::vector<std::size_t> idx;
    std::vector<double> d2;
    for (std::size_t q = 0; q < n; ++q)
    {
      index.nearest(source[q], 1, idx, d2);
      quadratureWeight[idx[0]] += surfels[q].area;
    }
  }
  if (!report(progress, 0.9, "quadrature"))
  {
    return Status::cancelled();
  }
  // Lumped node masses for the rigid-mode constraint.
  nodeMass.assign(nodes0.size(), 0.0);
  for (std::size_t q = 0; q < n; ++q)
  {
    const double* c = coeffs(q);
    const std::uint32_t* nodes = nodesOf(q);
    for (std::size_t a = 0; a < K; ++a)
    {
      nodeMass[nodes[a]] += surfels[q].area * c[6 * a];
    }
  }
  double mean = 0.0;
  for (double m : nodeMass)
  {
    mean += std::abs(m);
  }
  mean /= double(nodeMass.size());
  for (double& m : nodeMass)
  {
    m = std::max(m, 1e-3 * mean); // MLS weights may dip below zero at a rim; keep the metric positive
  }
  return Status::success();
}

Status MorphPlanImpl::setPattern()
{
  std::vector<std::vector<std::size_t>> lists(quadrature.size());
  for (std::size_t j = 0; j < quadrature.size(); ++j)
  {
    lists[j] = surfels[quadrature[j]].nodes;
  }
  if (Status s = system.setPattern(nodes0.size(), lists, solver.solver); !s)
  {
    return s;
  }
  if (system.matrixNonZeros() >= std::size_t(UINT32_MAX))
  {
    return Status::numerical("the stiffness matrix is too large: lower NumberOfNodes or NeighborhoodSize");
  }
  // Value offsets of every node pair of every quadrature point, found once instead of per assembly.
  blockOffsetStart.resize(quadrature.size() + 1);
  blockOffsetStart[0] = 0;
  for (std::size_t j = 0; j < quadrature.size(); ++j)
  {
    const std::size_t K = lists[j].size();
    blockOffsetStart[j + 1] = blockOffsetStart[j] + K * (K + 1) / 2;
  }
  blockOffsets.resize(blockOffsetStart.back());
  // Work per node column (blocks (a, b), a <= b, land in column nodes[b]): splits the assembly.
  columnWork.assign(nodes0.size(), 0.0);
  for (const auto& list : lists)
  {
    for (std::size_t b = 0; b < list.size(); ++b)
    {
      columnWork[list[b]] += double(b + 1);
    }
  }
  parallelFor(quadrature.size(), 64, [&](std::size_t chunkBegin, std::size_t chunkEnd) {
    for (long long jj = (long long)chunkBegin; jj < (long long)chunkEnd; ++jj)
    {
      const auto& list = lists[std::size_t(jj)];
      std::size_t p = blockOffsetStart[std::size_t(jj)];
      for (std::size_t b = 0; b < list.size(); ++b)
      {
        for (std::size_t a = 0; a <= b; ++a)
        {
          blockOffsets[p++] = std::uint32_t(system.blockOffset(list[a], list[b]));
        }
      }
    }
  });
  scratchFactor.reset();
  return Status::success();
}

// ---------------------------------------------------------------------------------------------------
// Target forms in the SOURCE charts: same shape functions, target node positions.
Status MorphPlanImpl::prepareTarget(const ProgressCallback& progress)
{
  const std::size_t n = source.size();
  Points targetNodes(nodes0.size());
  for (std::size_t i = 0; i < nodeIndex.size(); ++i)
  {
    targetNodes[i] = target[nodeIndex[i]];
  }
  {
    Eigen::Vector3d lo = target[0], hi = target[0];
    for (const auto& p : target)
    {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    targetDiagonal = (hi - lo).norm();
  }
  rigidTargetMotion = kabsch(source, target, areaWeights);
  rigidTarget = rmsAfter(rigidTargetMotion, source, target, areaWeights) <= 1e-9 * stats.diagonal;
  gT.assign(n, Eigen::Matrix2d::Identity());
  bT.assign(n, Eigen::Matrix2d::Zero());
  detailT.assign(n, Eigen::Vector3d::Zero());
  std::vector<unsigned char> bad(n, 0);
  parallelFor(n, 256, [&](std::size_t chunkBegin, std::size_t chunkEnd) {
    for (long long qq = (long long)chunkBegin; qq < (long long)chunkEnd; ++qq)
    {
      const std::size_t q = std::size_t(qq);
      const Surfel& s = surfels[q];
      SurfaceGeometry geo;
      if (!geometryAt(q, targetNodes, geo))
      {
        bad[q] = s.valid ? 1 : 0;
        gT[q] = s.g0;
        bT[q] = s.b0;
        continue;
      }
      gT[q] = geo.g;
      bT[q] = geo.b;
      detailT[q] = detailFrame(geo).transpose() * (target[q] - geo.position);
    }
  });
  const std::size_t nbad = std::size_t(std::count(bad.begin(), bad.end(), 1));
  if (nbad > n / 2)
  {
    return Status::invalid("the target collapses the surface at " + std::to_string(nbad) +
      " points (the correspondence may be wrong): check that target point i matches source point i");
  }
  if (!report(progress, 1.0, "target forms"))
  {
    return Status::cancelled();
  }
  return Status::success();
}

void MorphPlanImpl::prepareMaterial()
{
  const std::size_t n = source.size();
  const Material& m = solver.material;
  const double nu = m.direct ? 0.0 : m.poissonRatio;
  const double hAuto = m.thickness > 0.0 ? m.thickness : 0.01 * stats.diagonal;
  alpha.resize(n);
  beta.resize(n);
  D.resize(n);
  for (std::size_t q = 0; q < n; ++q)
  {
    if (m.direct)
    {
      alpha[q] = m.alpha;
      beta[q] = m.beta;
    }
    else
    {
      const double E = m.youngsModulus * (m.youngsModulusScale.empty() ? 1.0 : m.youngsModulusScale[q]);
      const double h = m.thicknessPerPoint.empty() ? hAuto : m.thicknessPerPoint[q];
      alpha[q] = E * h / (1.0 - nu * nu);
      beta[q] = E * h * h * h / (12.0 * (1.0 - nu * nu));
    }
    D[q] = constitutiveMatrix(surfels[q].g0, nu);
  }
  stats.alphaOverBeta = alpha[0] / beta[0];
}

// ---------------------------------------------------------------------------------------------------
// Assembly of K (optional) and the right-hand side f at configuration x, over the quadrature points.
Status MorphPlanImpl::assemble(const std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive,
  bool matrix, Eigen::VectorXd& f)
{
  const std::size_t nq = quadrature.size(), N = nodes0.size();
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
    const double total = std::accumulate(columnWork.begin(), columnWork.end(), 0.0);
    double sum = 0.0;
    int w = 1;
    for (std::size_t J = 0; J < N && w < workers; ++J)
    {
      sum += columnWork[J];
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
      system.setZeroColumns(J0, J1);
    }
    Eigen::Vector3d c[MaxNeighbors], Dc[MaxNeighbors];
    Eigen::Matrix3d H1[MaxNeighbors], H2[MaxNeighbors];
    for (std::size_t j = 0; j < nq && J0 < J1; ++j)
    {
      const std::size_t q = quadrature[j];
      const std::uint32_t* nodes = nodesOf(q);
      // Neighbours are sorted by node index: [b0, b1) are the ones in this worker's columns.
      const std::size_t b0 = std::size_t(std::lower_bound(nodes, nodes + K, std::uint32_t(J0)) - nodes);
      if (b0 == K || nodes[b0] >= J1)
      {
        continue;
      }
      const std::size_t b1 = std::size_t(std::lower_bound(nodes + b0, nodes + K, std::uint32_t(J1)) - nodes);
      const Surfel& s = surfels[q];
      SurfaceGeometry geo;
      if (!s.valid || !geometryAt(q, x, geo))
      {
        continue;
      }
      const double* cf = coeffs(q);
      const Eigen::Matrix3d& Dq = D[q];
      // Residual against the interpolated target forms.
      Voigt rm, rb;
      if (naive)
      {
        rm = toVoigt(0.5 * (t - tPrevious) * (gT[q] - s.g0));
        rb = toVoigt((t - tPrevious) * (bT[q] - s.b0));
      }
      else
      {
        rm = toVoigt(0.5 * (t * (gT[q] - s.g0) - (geo.g - s.g0)));
        rb = toVoigt(t * (bT[q] - s.b0) - (geo.b - s.b0));
      }
      const double w = quadratureWeight[j];
      const double wa = w * alpha[q], wb = w * beta[q];
      const Voigt m = wa * (Dq * rm), k = wb * (Dq * rb);
      // S1 = [a1^T; 0; a2^T], S2 = [0; a2^T; a1^T]: M_a = phi_a,1 S1 + phi_a,2 S2, B_a = c_a n^T.
      const Eigen::Vector3d s1m = geo.a1 * m(0) + geo.a2 * m(2);
      const Eigen::Vector3d s2m = geo.a2 * m(1) + geo.a1 * m(2);
      // c_ij = phi_,ij - Gamma^k_ij phi_,k (Koiter), Voigt (c11, c22, 2 c12); blocks (a, b) with a <= b
      // need a up to b1.
      for (std::size_t a = 0; a < b1; ++a)
      {
        const double* ph = cf + 6 * a;
        c[a] = Eigen::Vector3d(ph[3] - geo.gamma[0](0, 0) * ph[1] - geo.gamma[1](0, 0) * ph[2],
          ph[5] - geo.gamma[0](1, 1) * ph[1] - geo.gamma[1](1, 1) * ph[2],
          2.0 * (ph[4] - geo.gamma[0](0, 1) * ph[1] - geo.gamma[1](0, 1) * ph[2]));
      }
      for (std::size_t a = b0; a < b1; ++a)
      {
        const double* ph = cf + 6 * a;
        f.segment<3>(Eigen::Index(3 * nodes[a])) += ph[1] * s1m + ph[2] * s2m + geo.normal * c[a].dot(k);
      }
      if (!matrix)
      {
        continue;
      }
      Eigen::Matrix3d S1, S2;
      S1.row(0) = geo.a1.transpose();
      S1.row(1).setZero();
      S1.row(2) = geo.a2.transpose();
      S2.row(0).setZero();
      S2.row(1) = geo.a2.transpose();
      S2.row(2) = geo.a1.transpose();
      // Block (a, b) = sum_kl phi_a,k phi_b,l G_kl + (c_a^T D c_b) wb n n^T.
      // With H_a,l = sum_k phi_a,k G_kl precomputed per neighbour, a block is two scaled 3x3 sums
      // and a rank-one term (about 60 flops).
      const Eigen::Matrix3d G11 = wa * S1.transpose() * Dq * S1;
      const Eigen::Matrix3d G12 = wa * S1.transpose() * Dq * S2;
      const Eigen::Matrix3d G21 = G12.transpose();
      const Eigen::Matrix3d G22 = wa * S2.transpose() * Dq * S2;
      const Eigen::Matrix3d nn = wb * geo.normal * geo.normal.transpose();
      for (std::size_t a = 0; a < b1; ++a)
      {
        const double p1a = cf[6 * a + 1], p2a = cf[6 * a + 2];
        H1[a] = p1a * G11 + p2a * G21;
        H2[a] = p1a * G12 + p2a * G22;
      }
      const std::uint32_t* offsets = blockOffsets.data() + blockOffsetStart[j];
      for (std::size_t b = b0; b < b1; ++b)
      {
        const double p1b = cf[6 * b + 1], p2b = cf[6 * b + 2];
        Dc[b] = Dq * c[b];
        const std::size_t J = nodes[b];
        const std::uint32_t* pairOffsets = offsets + b * (b + 1) / 2; // pairs (a, b), a = 0..b
        for (std::size_t a = 0; a <= b; ++a)
        {
          const Eigen::Matrix3d blk = p1b * H1[a] + p2b * H2[a] + c[a].dot(Dc[b]) * nn;
          system.addBlockAt(pairOffsets[a], nodes[a], J, blk);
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
void MorphPlanImpl::projectRigid(const std::vector<Eigen::Vector3d>& x, Eigen::VectorXd& dx) const
{
  const std::size_t N = nodes0.size();
  const Eigen::Vector3d c = weightedCentroid(x, nodeMass);
  Eigen::Matrix<double, 6, 1> Cdx = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> CT = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t I = 0; I < N; ++I)
  {
    const Eigen::Matrix3d X = cross(x[I] - c);
    const Eigen::Vector3d u = dx.segment<3>(Eigen::Index(3 * I));
    const double m = nodeMass[I];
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
void MorphPlanImpl::removeRigidLoad(const std::vector<Eigen::Vector3d>& x, Eigen::VectorXd& f)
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

Status MorphPlanImpl::gaussNewtonStep(std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive,
  std::shared_ptr<const Factorization>* assembled, std::vector<Eigen::Vector3d>* assembledAt,
  double* stepSize)
{
  Eigen::VectorXd f, dx;
  std::shared_ptr<const Factorization> fresh;
  if (Status s = assemble(x, t, tPrevious, naive, true, f); !s)
  {
    return s;
  }
  removeRigidLoad(x, f);
  if (cancelRequested())
  {
    return Status::cancelled();
  }
  // Factorise into the scratch factor's storage whenever nobody else still holds it (no reallocation,
  // no page faults: measured 5% memset and a third of the bar's time in the kernel before).
  fresh = std::move(scratchFactor);
  if (Status s = system.factorize(fresh); !s)
  {
    return s;
  }
  stats.factorNonZeros = system.factorNonZeros(*fresh);
  stats.factorFlops = system.factorFlops();
  ++stats.factorizations;
  if (cancelRequested())
  {
    scratchFactor = fresh;
    return Status::cancelled();
  }
  if (Status s = system.solve(*fresh, f, dx); !s)
  {
    return s;
  }
  if (assembled)
  {
    *assembled = fresh;
  }
  scratchFactor = fresh;
  if (assembledAt)
  {
    *assembledAt = x;
  }
  projectRigid(x, dx);
  if (!dx.allFinite())
  {
    return Status::numerical("the Gauss-Newton update is not finite: the system is singular; raise "
                             "NeighborhoodSize or Thickness");
  }
  double largest = 0.0;
  for (std::size_t I = 0; I < x.size(); ++I)
  {
    largest = std::max(largest, dx.segment<3>(Eigen::Index(3 * I)).norm());
  }
  // Divergence guard (found by the fuzz driver): no step of a morph between two shapes of size D moves a
  // node by more than a few D; a larger one means the iteration has left the basin.
  if (largest > 10.0 * std::max(stats.diagonal, targetDiagonal))
  {
    return Status::numerical("the Gauss-Newton iteration diverged (a step moved a node " +
      std::to_string(largest / stats.diagonal) +
      " diagonals): check the correspondence, or raise "
      "IncrementalSteps or Thickness");
  }
  for (std::size_t I = 0; I < x.size(); ++I)
  {
    x[I] += dx.segment<3>(Eigen::Index(3 * I));
  }
  if (stepSize)
  {
    *stepSize = largest;
  }
  return Status::success();
}

// Path tangent at `at`: differentiating J^T W (r*(t) - r(x)) = 0 in t gives K dx/dt = J^T W dr*/dt,
// the naive-increment right-hand side for a unit step. One solve with the factor assembled at `at`.
Status MorphPlanImpl::tangent(
  const std::vector<Eigen::Vector3d>& at, const Factorization& factor, std::vector<Eigen::Vector3d>& v)
{
  Eigen::VectorXd f, dx;
  if (Status s = assemble(at, 1.0, 0.0, true, false, f); !s)
  {
    return s;
  }
  removeRigidLoad(at, f);
  if (Status s = system.solve(factor, f, dx); !s)
  {
    return s;
  }
  projectRigid(at, dx);
  v.resize(at.size());
  for (std::size_t I = 0; I < at.size(); ++I)
  {
    v[I] = dx.segment<3>(Eigen::Index(3 * I));
  }
  return dx.allFinite() ? Status::success() : Status::numerical("the path tangent is not finite");
}

Status MorphPlanImpl::computeStates(const ProgressCallback& progress)
{
  if (statesReady)
  {
    return Status::success();
  }
  const int N = solver.incrementalSteps;
  const bool naive = solver.update == UpdateRule::NaiveIncrement;
  states.assign(std::size_t(N) + 1, StepState());
  struct Polling
  {
    MorphPlanImpl& plan;
    Polling(MorphPlanImpl& p, const ProgressCallback& cb)
      : plan(p)
    {
      plan.polling = &cb;
    }
    ~Polling() { plan.polling = nullptr; }
  } polling(*this, progress);
  states[0].x = nodes0;
  if (!rigidTarget)
  {
    for (int k = 1; k <= N; ++k)
    {
      const double t = double(k) / N, tPrev = double(k - 1) / N;
      // The first iteration from x_{k-1} is the tangent step x_{k-1} + dt v_{k-1} plus a correction of
      // x_{k-1}'s own residual; its factor, assembled exactly at x_{k-1}, also gives v_{k-1}, and
      // iterationsPerStep - 1 corrections follow.
      // Tried and dropped: starting step k from the second-order extrapolation x_{k-1} + dt (3 v_{k-1} -
      // v_{k-2}) / 2 with v_k from the step's last factor. On the bar 4000/512 it was 7x closer to the exact
      // arcs at the same 12 factorisations (4 steps: 10 factorisations, 2.5x closer), but a tangent from a
      // factor assembled off the path is wrong in the soft (bending) modes, and with a guard (predict only
      // after a converged step) it still failed the hard cases: 5% target noise mid-frame 0.09 against
      // 0.0017, alpha/beta 1e-2 and 1 did not land (endpoint 0.24 of the diagonal).
      const int iterations = naive ? 1 : solver.iterationsPerStep + (k == N ? solver.finalIterations : 0);
      std::vector<Eigen::Vector3d> x = states[std::size_t(k) - 1].x;
      // At t = 1 the target is exactly reachable: iterate on until the update is below
      // FinalTolerance x diagonal (at most MaxExtraFinalIterations more), so that the last frame lands on
      // the target even where a fixed count does not converge (cat-07 at the defaults: 2e-2 otherwise).
      const bool finalStep = k == N && !naive;
      double step = std::numeric_limits<double>::infinity();
      for (int it = 0;; ++it)
      {
        const bool more = it < iterations ||
          (finalStep && step > FinalTolerance * stats.diagonal && it < iterations + MaxExtraFinalIterations);
        if (!more)
        {
          break;
        }
        std::shared_ptr<const Factorization> factor;
        std::vector<Eigen::Vector3d> at;
        const bool startTangent = it == 0; // this factor is assembled at x_{k-1}
        const bool keep = !naive && (startTangent || finalStep);
        if (Status s =
              gaussNewtonStep(x, t, tPrev, naive, keep ? &factor : nullptr, keep ? &at : nullptr, &step);
            !s)
        {
          return s;
        }
        if (keep && startTangent)
        {
          if (Status s = tangent(at, *factor, states[std::size_t(k) - 1].v); !s)
          {
            return s;
          }
        }
        if (keep && finalStep)
        {
          // The end tangent from this iteration's factor (assembled within one update of x_N); the
          // last iteration's wins. A solve is cheap; holding the factor would force a new allocation.
          if (Status s = tangent(at, *factor, states.back().v); !s)
          {
            return s;
          }
        }
        if (finalStep)
        {
          stats.iterationsAtEnd = it + 1;
        }
        pollingFraction = (k - 1 + std::min(1.0, (it + 1.0) / iterations)) / N;
        if (!report(progress, pollingFraction, "continuation"))
        {
          clearStates();
          return Status::cancelled();
        }
      }
      states[std::size_t(k)].x = std::move(x);
    }
  }
  else
  {
    for (int k = 1; k <= N; ++k)
    {
      states[std::size_t(k)].x = nodes0;
    }
  }
  // End alignment: the solved t = 1 shape onto the target (no anchors) - computed from surfel positions.
  Frame end;
  evaluateFrame(states.back().x, 1.0, end);
  Points y(source.size());
  for (std::size_t q = 0; q < y.size(); ++q)
  {
    y[q] = Eigen::Vector3d(end.positions[3 * q], end.positions[3 * q + 1], end.positions[3 * q + 2]);
  }
  endAlignment = kabsch(y, target, areaWeights);
  cacheStateJets();
  statesReady = true;
  // Frames need no factor (Hermite interpolation of the cached path): give its memory back.
  scratchFactor.reset();
  return Status::success();
}

// The frame cache. The jet (approximant and its derivatives) is linear in the node values, so the jet of
// the Hermite interpolant h00 x_k + h01 x_k+1 + h10 v_k + h11 v_k+1 is the same combination of the four
// cached jets: a frame costs 4 x 18 multiply-adds per surfel instead of 6 K x 3 (K = 24: 72 against 432)
// and reads 576 bytes per surfel instead of the 1248 bytes of its shape functions. Identical to the
// direct evaluation up to rounding. Skipped above FrameCacheBudgetBytes (1M surfels at 5 steps would need
// 1.7 GB); frames are then evaluated from the interpolated node positions.
void MorphPlanImpl::cacheStateJets()
{
  stateJets.clear();
  stats.frameCacheBytes = 0;
  const std::size_t n = surfels.size();
  const std::size_t bytes = states.size() * 2 * n * sizeof(ApproximantJet);
  if (!solver.frameCache || rigidTarget || bytes > FrameCacheBudgetBytes)
  {
    return;
  }
  stateJets.resize(states.size());
  for (std::size_t k = 0; k < states.size(); ++k)
  {
    const StepState& state = states[k];
    std::vector<ApproximantJet>& jets = stateJets[k];
    jets.resize(2 * n);
    parallelFor(n, ParallelWork / std::max<std::size_t>(K, 1), [&](std::size_t begin, std::size_t end) {
      for (std::size_t q = begin; q < end; ++q)
      {
        evaluateJet(coeffs(q), nodesOf(q), K, state.x, jets[2 * q]);
        if (state.v.empty())
        {
          jets[2 * q + 1].columns.setZero();
        }
        else
        {
          evaluateJet(coeffs(q), nodesOf(q), K, state.v, jets[2 * q + 1]);
        }
      }
    });
  }
  stats.frameCacheBytes = bytes;
}

// Unplaced surfel positions and energies of node configuration x (positions written to out.positions).
void MorphPlanImpl::evaluateFrame(const std::vector<Eigen::Vector3d>& x, double t, Frame& out) const
{
  evaluateSurfels(
    [&](std::size_t q, ApproximantJet& jet) { evaluateJet(coeffs(q), nodesOf(q), K, x, jet); }, t, out);
}

// The same from any source of per-surfel jets: jetAt(q, jet) fills surfel q's jet.
template <class JetAt>
void MorphPlanImpl::evaluateSurfels(const JetAt& jetAt, double t, Frame& out) const
{
  const std::size_t n = surfels.size();
  out.positions.assign(3 * n, 0.0);
  const bool energies = solver.computeEnergies;
  out.stretchingEnergy.assign(energies ? n : 0, 0.0);
  out.bendingEnergy.assign(energies ? n : 0, 0.0);
  out.residualEnergy.assign(energies ? n : 0, 0.0);
  parallelFor(
    n, ParallelWork / std::max<std::size_t>(K, 1), [&](std::size_t chunkBegin, std::size_t chunkEnd) {
      for (long long qq = (long long)chunkBegin; qq < (long long)chunkEnd; ++qq)
      {
        const std::size_t q = std::size_t(qq);
        const Surfel& s = surfels[q];
        ApproximantJet jet;
        jetAt(q, jet);
        SurfaceGeometry geo;
        const bool ok = geometryFromJet(jet, geo, false) && s.valid; // position is set even where degenerate
        Eigen::Vector3d y;
        if (solver.detailOffsets && ok)
        {
          y = geo.position + detailFrame(geo) * ((1.0 - t) * s.detail0 + t * detailT[q]);
        }
        else
        {
          y = source[q] + (geo.position - s.position0);
        }
        out.positions[3 * q] = y.x();
        out.positions[3 * q + 1] = y.y();
        out.positions[3 * q + 2] = y.z();
        if (energies && ok)
        {
          const Voigt eps = membraneStrain(geo.g, s.g0), kap = bendingStrain(geo.b, s.b0);
          const Voigt rm = toVoigt(0.5 * (t * (gT[q] - s.g0) - (geo.g - s.g0)));
          const Voigt rb = toVoigt(t * (bT[q] - s.b0) - (geo.b - s.b0));
          out.stretchingEnergy[q] = 0.5 * alpha[q] * eps.dot(D[q] * eps);
          out.bendingEnergy[q] = 0.5 * beta[q] * kap.dot(D[q] * kap);
          out.residualEnergy[q] = 0.5 * alpha[q] * rm.dot(D[q] * rm) + 0.5 * beta[q] * rb.dot(D[q] * rb);
        }
      }
    });
}

Status MorphPlanImpl::frame(double t, Frame& out, const ProgressCallback& progress)
{
  if (!hasTarget)
  {
    return Status::invalid("no target set: connect a target point set with the same number of points");
  }
  if (!std::isfinite(t))
  {
    return Status::invalid("the requested time is not finite");
  }
  t = std::min(1.0, std::max(0.0, t));
  const std::size_t n = source.size();
  out = Frame();
  out.t = t;
  if (rigidTarget)
  {
    // A rigid motion of the source: no elastic solve at all.
    const RigidMotion m = interpolate(rigidTargetMotion, t);
    out.positions.resize(3 * n);
    for (std::size_t q = 0; q < n; ++q)
    {
      const Eigen::Vector3d y = m.apply(source[q]);
      for (int c = 0; c < 3; ++c)
      {
        out.positions[3 * q + c] = y[c];
      }
    }
    const bool energies = solver.computeEnergies;
    out.stretchingEnergy.assign(energies ? n : 0, 0.0);
    out.bendingEnergy.assign(energies ? n : 0, 0.0);
    out.residualEnergy.assign(energies ? n : 0, 0.0);
    out.diagnostics.rigidShortcut = true;
  }
  else
  {
    if (Status s = computeStates(progress); !s)
    {
      return s;
    }
    const int N = solver.incrementalSteps;
    const bool naive = solver.update == UpdateRule::NaiveIncrement;
    const double kt = t * N;
    int k = int(std::floor(kt + 1e-12));
    k = std::min(std::max(k, 0), N);
    out.diagnostics.nearestCachedStep = int(std::lround(kt));
    // Between t_k and t_k+1: cubic Hermite interpolation of the path from the cached states and their
    // tangents (third order in the step; linear for the paper's naive increments, which have none).
    const bool between = k < N && kt - k > 1e-12;
    const StepState& A = states[std::size_t(k)];
    const StepState& B = states[std::size_t(std::min(k + 1, N))];
    const bool hermite = between && !A.v.empty() && !B.v.empty();
    const double s = between ? kt - k : 0.0, dt = 1.0 / N;
    const double h00 = hermite ? (2 * s - 3) * s * s + 1 : 1 - s, h01 = 1 - h00;
    const double h10 = hermite ? ((s - 2) * s + 1) * s * dt : 0.0, h11 = hermite ? (s - 1) * s * s * dt : 0.0;
    const int frameIterations = between && !naive ? solver.frameIterations : 0;
    if (!stateJets.empty() && frameIterations == 0)
    {
      const std::vector<ApproximantJet>& JA = stateJets[std::size_t(k)];
      const std::vector<ApproximantJet>& JB = stateJets[std::size_t(std::min(k + 1, N))];
      if (between)
      {
        evaluateSurfels(
          [&](std::size_t q, ApproximantJet& jet) {
            jet.columns = h00 * JA[2 * q].columns + h01 * JB[2 * q].columns + h10 * JA[2 * q + 1].columns +
              h11 * JB[2 * q + 1].columns;
          },
          t, out);
      }
      else
      {
        evaluateSurfels([&](std::size_t q, ApproximantJet& jet) { jet = JA[2 * q]; }, t, out);
      }
    }
    else
    {
      std::vector<Eigen::Vector3d> x = A.x;
      if (between)
      {
        for (std::size_t I = 0; I < x.size(); ++I)
        {
          x[I] = h00 * A.x[I] + h01 * B.x[I];
          if (hermite)
          {
            x[I] += h10 * A.v[I] + h11 * B.v[I];
          }
        }
      }
      for (int it = 0; it < frameIterations; ++it)
      {
        if (Status st = gaussNewtonStep(x, t, t, false, nullptr); !st)
        {
          return st;
        }
        ++out.diagnostics.solves;
        if (!report(progress, (it + 1.0) / frameIterations, "frame"))
        {
          return Status::cancelled();
        }
      }
      evaluateFrame(x, t, out);
    }
    // Rigid placement.
    Points y(n);
    for (std::size_t q = 0; q < n; ++q)
    {
      y[q] = Eigen::Vector3d(out.positions[3 * q], out.positions[3 * q + 1], out.positions[3 * q + 2]);
    }
    RigidMotion place;
    if (solver.anchors.empty())
    {
      // R(t) = slerp(I, R1, t) about the frame's centroid; centroid moved linearly source -> target.
      const Eigen::Vector3d cy = weightedCentroid(y, areaWeights);
      const RigidMotion r = interpolate(endAlignment, t);
      place.rotation = r.rotation;
      place.from = cy;
      const Eigen::Vector3d c0 = rigidTargetMotion.from, cT = rigidTargetMotion.to;
      place.to = (1.0 - t) * c0 + t * cT;
    }
    else
    {
      // The anchor region follows the interpolated rigid motion of source anchors -> target anchors.
      Points a0, aT, ay;
      for (std::size_t q = 0; q < n; ++q)
      {
        if (solver.anchors[q])
        {
          a0.push_back(source[q]);
          aT.push_back(target[q]);
          ay.push_back(y[q]);
        }
      }
      const RigidMotion pt = interpolate(kabsch(a0, aT), t);
      for (auto& p : a0)
      {
        p = pt.apply(p);
      }
      place = kabsch(ay, a0);
    }
    for (std::size_t q = 0; q < n; ++q)
    {
      const Eigen::Vector3d p = place.apply(y[q]);
      for (int c = 0; c < 3; ++c)
      {
        out.positions[3 * q + c] = p[c];
      }
    }
  }
  out.displacement.resize(3 * n);
  for (std::size_t q = 0; q < n; ++q)
  {
    for (int c = 0; c < 3; ++c)
    {
      out.displacement[3 * q + c] = out.positions[3 * q + c] - source[q][c];
    }
  }
  double area = 0.0;
  for (std::size_t q = 0; q < out.stretchingEnergy.size(); ++q)
  {
    out.totalStretchingEnergy += areaWeights[q] * out.stretchingEnergy[q];
    out.totalBendingEnergy += areaWeights[q] * out.bendingEnergy[q];
    out.totalResidualEnergy += areaWeights[q] * out.residualEnergy[q];
    area += areaWeights[q];
  }
  out.diagnostics.residualNorm = area > 0 ? std::sqrt(out.totalResidualEnergy / area) : 0.0;
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
  };
  if (!finite(out.positions) || !finite(out.stretchingEnergy) || !finite(out.bendingEnergy) ||
    !std::isfinite(out.totalResidualEnergy))
  {
    out = Frame();
    return Status::numerical("the frame is not finite (the solve broke down): raise IncrementalSteps or "
                             "Thickness, or check the correspondence");
  }
  return Status::success();
}

// ---------------------------------------------------------------------------------------------------
MorphPlan::MorphPlan(std::unique_ptr<MorphPlanImpl> impl)
  : Impl(std::move(impl))
{
}

MorphPlan::~MorphPlan() = default;

std::unique_ptr<MorphPlan> MorphPlan::build(const std::vector<double>& source, const GeometryOptions& options,
  Status& status, const ProgressCallback& progress)
{
  auto impl = std::make_unique<MorphPlanImpl>();
  impl->geometry = options;
  if ((status = readPoints(source, "source", impl->source)); !status)
  {
    return nullptr;
  }
  if ((status = checkGeometryOptions(options, impl->source.size())); !status)
  {
    return nullptr;
  }
  if ((status = checkSpansSurface(impl->source, "source")); !status)
  {
    return nullptr;
  }
  if ((status = impl->buildPlan(progress)); !status)
  {
    return nullptr;
  }
  if ((status = impl->chooseQuadrature(progress)); !status)
  {
    return nullptr;
  }
  if ((status = impl->setPattern()); !status)
  {
    return nullptr;
  }
  if (!report(progress, 1.0, "symbolic analysis"))
  {
    status = Status::cancelled();
    return nullptr;
  }
  impl->prepareMaterial();
  return std::unique_ptr<MorphPlan>(new MorphPlan(std::move(impl)));
}

Status MorphPlan::setTarget(const std::vector<double>& target, const ProgressCallback& progress)
{
  Points t;
  if (Status s = readPoints(target, "target", t); !s)
  {
    return s;
  }
  if (t.size() != Impl->source.size())
  {
    return Status::invalid("the source has " + std::to_string(Impl->source.size()) +
      " points and the target " + std::to_string(t.size()) +
      ": give both the same number of points corresponding by index, or name a "
      "correspondence id array");
  }
  Impl->hasTarget = false;
  Impl->clearStates();
  Impl->target = std::move(t);
  if (Status s = Impl->prepareTarget(progress); !s)
  {
    return s;
  }
  Impl->hasTarget = true;
  return Status::success();
}

Status MorphPlan::setSolverOptions(const SolverOptions& options)
{
  if (Status s = checkSolverOptions(options, Impl->source.size()); !s)
  {
    return s;
  }
  const bool solverChanged = options.solver != Impl->solver.solver;
  Impl->solver = options;
  Impl->clearStates();
  if (solverChanged)
  {
    if (Status s = Impl->setPattern(); !s)
    {
      return s;
    }
  }
  Impl->prepareMaterial();
  return Status::success();
}

Status MorphPlan::frame(double t, Frame& out, const ProgressCallback& progress)
{
  return Impl->frame(t, out, progress);
}

Status MorphPlan::stepState(int k, std::vector<double>& nodePositions, const ProgressCallback& progress)
{
  if (!Impl->hasTarget)
  {
    return Status::invalid("no target set");
  }
  if (Status s = Impl->computeStates(progress); !s)
  {
    return s;
  }
  if (k < 0 || k >= int(Impl->states.size()))
  {
    return Status::invalid("step index out of range");
  }
  const auto& x = Impl->states[std::size_t(k)].x;
  nodePositions.resize(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      nodePositions[3 * i + c] = x[i][c];
    }
  }
  return Status::success();
}

const PlanStatistics& MorphPlan::statistics() const
{
  return Impl->stats;
}
const GeometryOptions& MorphPlan::geometryOptions() const
{
  return Impl->geometry;
}
const SolverOptions& MorphPlan::solverOptions() const
{
  return Impl->solver;
}
bool MorphPlan::hasTarget() const
{
  return Impl->hasTarget;
}
const std::vector<std::size_t>& MorphPlan::nodeIndices() const
{
  return Impl->nodeIndex;
}

void MorphPlan::denseStiffnessAtSource(std::vector<double>& K, std::vector<double>& rigidModes) const
{
  MorphPlanImpl& p = *Impl;
  if (p.gT.empty())
  {
    p.gT.assign(p.surfels.size(), Eigen::Matrix2d::Identity());
    p.bT.assign(p.surfels.size(), Eigen::Matrix2d::Zero());
    for (std::size_t q = 0; q < p.surfels.size(); ++q)
    {
      p.gT[q] = p.surfels[q].g0;
      p.bT[q] = p.surfels[q].b0;
    }
  }
  Eigen::VectorXd f;
  p.assemble(p.nodes0, 0.0, 0.0, false, true, f);
  const Eigen::MatrixXd Kd = p.system.dense();
  K.assign(Kd.data(), Kd.data() + Kd.size());
  const std::size_t N = p.nodes0.size();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(Eigen::Index(3 * N), 6);
  for (std::size_t I = 0; I < N; ++I)
  {
    T.block<3, 3>(Eigen::Index(3 * I), 0).setIdentity();
    T.block<3, 3>(Eigen::Index(3 * I), 3) = -cross(p.nodes0[I]);
  }
  rigidModes.assign(T.data(), T.data() + T.size());
}

Status morphFrame(const std::vector<double>& source, const std::vector<double>& target,
  const GeometryOptions& geometry, const SolverOptions& solver, double t, Frame& out)
{
  Status status;
  auto plan = MorphPlan::build(source, geometry, status);
  if (!plan)
  {
    return status;
  }
  if (Status s = plan->setSolverOptions(solver); !s)
  {
    return s;
  }
  if (Status s = plan->setTarget(target); !s)
  {
    return s;
  }
  return plan->frame(t, out);
}

std::vector<double> linearBlend(
  const std::vector<double>& source, const std::vector<double>& target, double t)
{
  std::vector<double> out(source.size());
  for (std::size_t i = 0; i < source.size() && i < target.size(); ++i)
  {
    out[i] = (1.0 - t) * source[i] + t * target[i];
  }
  return out;
}

} // namespace pointmorph
