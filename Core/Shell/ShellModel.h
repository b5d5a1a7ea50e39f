// PointMorph Core, Shell: the meshless Kirchhoff-Love shell as a model both the morph and the
// registration build on. From a source point set and the GeometryOptions: the simulation nodes, the
// surfels (neighbourhoods, charts, MLS shape functions, source forms), the quadrature and the stiffness
// pattern (ShellSetup.cpp, Surfels.cpp); a target's forms in the source charts and the material
// (TargetForms.cpp); and, at node positions x, the energy against the forms interpolated to t, its load
// and its Gauss-Newton stiffness (Assembly.cpp, through ShellEnergyKernel). Not installed.
//
// The morph (MorphPlanImpl, in Core/Morph) derives from ShellModel and adds the path; the registration
// (Registration/RegistrationNonrigid.cpp) uses one as the regulariser of its non-rigid stage.
#pragma once

#include "Geometry/RigidPlacement.h"
#include "Geometry/ShapeFunctions.h"
#include "Geometry/SurfaceGeometry.h"
#include "Geometry/Validation.h"
#include "MorphPlan.h" // Distribution, PlanStatistics, the options
#include "Numerics/SparseSystem.h"

#include <Eigen/Core>
#include <Eigen/Geometry> // cross

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace pointmorph
{

// The fixed model's node count (numberOfNodes = 0 in Core, the filter's NumberOfNodes 2048): every point
// up to this many, else this many nodes by shape; also the automatic model's articulated model's.
constexpr std::size_t AutomaticNodeLimit = 2048;

/// The cross-product matrix [v]x.
inline Eigen::Matrix3d cross(const Eigen::Vector3d& v)
{
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Orthonormal frame (e1, n x e1, n) of a geometry: carries each surfel's detail offset.
inline Eigen::Matrix3d detailFrame(const SurfaceGeometry& g)
{
  Eigen::Matrix3d F;
  const Eigen::Vector3d e1 = g.a1.normalized();
  F.col(0) = e1;
  F.col(1) = g.normal.cross(e1);
  F.col(2) = g.normal;
  return F;
}

/// An allocator whose resize() leaves new values uninitialised (new T, not new T()): for the plan's
/// largest streams, which the surfel loop writes in full; zero-filling them first was 5% of the 1M set-up.
template <class T>
struct UninitializedAllocator : std::allocator<T>
{
  template <class U>
  struct rebind
  {
    using other = UninitializedAllocator<U>;
  };
  UninitializedAllocator() = default;
  template <class U>
  UninitializedAllocator(const UninitializedAllocator<U>&) noexcept
  {
  }
  template <class U>
  void construct(U* p) noexcept
  {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args)
  {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

/// Per surfel: what a frame and an assembly read besides the packed shape functions (PlanData).
struct Surfel
{
  double area = 0.0;
  bool valid = true;         // source geometry well defined
  Eigen::Matrix2d g0, b0;    // source forms
  Eigen::Vector3d position0; // approximant at the source
  Eigen::Vector3d normal0 =
    Eigen::Vector3d::UnitZ();                        // its chart normal (sign arbitrary; UnitZ if degenerate)
  Eigen::Vector3d detail0 = Eigen::Vector3d::Zero(); // p_q - position0 in the source detail frame
};

/// What build() makes from the source and the GeometryOptions. Rebuilt only when those change (the
/// sparsity pattern's symbolic analysis also when SolverOptions::solver changes).
///
/// Surfels are stored for the points this process outputs and for the quadrature points (serial: every
/// point, surfel q is point q). Every per-surfel array (here, in TargetData, MaterialData,
/// OrientationData) is indexed by the stored surfel q; points[q] is its source point; output[j] is the
/// stored surfel of the j-th output point (Distribution::points).
struct PlanData
{
  GeometryOptions geometry;
  Points source;                      // the whole source, every point
  std::vector<std::size_t> nodeIndex; // simulation nodes, indices into source
  Points nodes0;                      // their positions
  std::vector<Surfel> surfels;
  std::vector<std::uint32_t> points; // per surfel: its source point
  std::vector<std::uint32_t> output; // per output point: its surfel
  std::vector<double> outputWeight;  // per output point: its area in global sums (0: counted elsewhere)
  std::size_t K = 0;                 // neighbours per surfel (the same for all)
  // Shape functions per neighbour (phi, d1, d2, d11, d12, d22): in packed for the surfels a solve reads
  // (the quadrature points), in packedSingle for the others (GeometryOptions::singlePrecisionSurfels).
  std::vector<double> packed;
  std::vector<float, UninitializedAllocator<float>> packedSingle;
  std::vector<std::uint32_t> slot; // per surfel: its place in packed, or Single | its place in packedSingle
  static constexpr std::uint32_t Single = 0x80000000u;
  std::vector<std::uint32_t, UninitializedAllocator<std::uint32_t>>
    packedNodes;                        // per surfel: its K node indices (ascending)
  std::vector<std::size_t> quadrature;  // surfels that are quadrature points
  std::vector<double> quadratureWeight; // their areas (cluster sums when subsampled)
  std::vector<double> nodeMass;         // lumped: sum_q w_q phi_I(q), for the rigid-mode constraint
  SparseSystem system;
  std::vector<std::uint32_t> blockOffsets; // per quadrature point: value offset of each node pair
  std::vector<std::size_t> blockOffsetStart;
  std::vector<double> columnWork; // per node column: stiffness blocks added per assembly
  std::shared_ptr<const Factorization>
    scratchFactor; // reused for factors that are not cached (the pattern's)

  bool single(std::size_t q) const { return (slot[q] & Single) != 0; }
  /// The double-precision shape functions of surfel q (a quadrature point, or every surfel without
  /// singlePrecisionSurfels).
  const double* coeffs(std::size_t q) const { return packed.data() + 6 * K * slot[q]; }
  const float* singleCoeffs(std::size_t q) const { return packedSingle.data() + 6 * K * (slot[q] & ~Single); }
  const std::uint32_t* nodesOf(std::size_t q) const { return packedNodes.data() + K * q; }
  /// phi_a of surfel q.
  double phi(std::size_t q, std::size_t a) const
  {
    return single(q) ? double(singleCoeffs(q)[6 * a]) : coeffs(q)[6 * a];
  }
  void jetAt(std::size_t q, const std::vector<Eigen::Vector3d>& x, ApproximantJet& jet) const
  {
    if (single(q))
    {
      evaluateJet(singleCoeffs(q), nodesOf(q), K, x, jet);
    }
    else
    {
      evaluateJet(coeffs(q), nodesOf(q), K, x, jet);
    }
  }
  bool geometryAt(std::size_t q, const std::vector<Eigen::Vector3d>& x, SurfaceGeometry& g) const
  {
    ApproximantJet jet;
    jetAt(q, x, jet);
    return geometryFromJet(jet, g);
  }
  /// The source point of output point j.
  std::size_t outputPoint(std::size_t j) const { return points[output[j]]; }
};

/// The target and its forms in the source charts. Set by setTarget().
struct TargetData
{
  bool set = false;
  Points points;
  std::vector<Eigen::Matrix2d> gT, bT; // per surfel: target metric and curvature in the source chart
  std::vector<Eigen::Vector3d> detailT;
  bool rigid = false; // a rigid motion of the source: no elastic solve
  double diagonal = 0.0;
  RigidMotion rigidMotion; // best rigid fit source -> target
};

/// Stiffnesses per surfel. Set from SolverOptions::material. D (from the rest metric and nu) is kept:
/// computed per frame instead it saved 72 bytes a surfel but made every cached frame 20% slower (torus
/// 12000: 0.78 against 0.64 ms, sphere 10088: 0.66 against 0.53 ms).
struct MaterialData
{
  /// Membrane and bending stiffness per surfel, or one value each for a uniform material (no per-point
  /// scale or thickness: 16 bytes a surfel saved); read them through alphaAt and betaAt.
  std::vector<double> alpha, beta;
  double alphaAt(std::size_t q) const { return alpha.size() == 1 ? alpha[0] : alpha[q]; }
  double betaAt(std::size_t q) const { return beta.size() == 1 ? beta[0] : beta[q]; }
  /// The Poisson ratio of D (0 with Material::direct). D itself, constitutiveMatrix(surfel g0, nu), is
  /// computed where it is used: storing it cost 72 bytes a surfel, computing it costs about 20 flops.
  double nu = 0.0;
};

/**
 * @class ShellModel
 * @brief The shell of a source point set: its plan, a target's forms, its material, and the energy,
 * load and stiffness at any node positions.
 *
 * Build it with buildByShape() (nodes by shape) or buildModel() (given nodes), set target.gT and
 * target.bT (prepareTarget() from target.points, or directly), prepareMaterial() from
 * solver.material, then assemble() and energy() at node positions x.
 *
 * @sa ShellEnergyKernel, MorphPlanImpl
 */
class ShellModel
{
public:
  Distribution distribution; // Distribution::points resolved into PlanData::output at build
  PlanData plan;
  TargetData target;
  SolverOptions solver; // the material, the sparse solver (and, for the morph, the continuation)
  MaterialData material;
  PlanStatistics stats;

  /// A global reduction (Distribution::reduce); one process: nothing to combine.
  void reduce(double* values, std::size_t count, ReduceOp op) const
  {
    reduceWith(&distribution.reduce, values, count, op);
  }
  /// Whether output point j is counted in global sums here (Distribution::counted).
  bool counts(std::size_t j) const { return distribution.counted.empty() || distribution.counted[j] != 0; }
  /// The best rigid motion of the output points a -> b (weights PlanData::outputWeight), global.
  RigidMotion outputKabsch(const Points& a, const Points& b) const
  {
    return kabsch(a, b, plan.outputWeight, &distribution.reduce);
  }

  // ShellSetup.cpp
  /// The source's diagonal and point count in stats (plan.source set).
  void measureSource();
  /// The model on plan.geometry.numberOfNodes nodes by shape (0: every point up to AutomaticNodeLimit),
  /// with at most `neighbours` nearest nodes per surfel.
  Status buildByShape(int neighbours, const ProgressCallback& progress);
  /// K, the nearest nodes per surfel of a model of `nodes` nodes on `points` points: `neighbours`, raised
  /// where the nodes are dense so that a support holds at least SupportPoints points (ShellSetup.cpp says
  /// why), at most points / SupportShare and at most `nodes`.
  static int supportNeighbours(int neighbours, std::size_t nodes, std::size_t points);
  /// The model on given nodes: neighbourhoods, charts, shape functions, source forms, quadrature, pattern.
  Status buildModel(std::vector<std::size_t> nodes, int neighbours, const ProgressCallback& progress);
  bool modelBuilt() const { return !plan.surfels.empty(); }
  std::vector<std::uint32_t> storeSurfels(const std::vector<std::size_t>& candidates);
  Status chooseQuadrature(const std::vector<std::size_t>& candidates,
    const std::vector<std::uint32_t>& surfelOf, bool everyPoint, const ProgressCallback& progress);
  Status setPattern();
  // Surfels.cpp
  Status buildSurfels(const std::vector<std::size_t>& candidates, const std::vector<std::uint32_t>& surfelOf,
    int K, const ProgressCallback& progress);

  // TargetForms.cpp
  Status prepareTarget(const ProgressCallback& progress);
  void prepareMaterial();

  // Assembly.cpp
  Status assemble(const std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive, bool matrix,
    Eigen::VectorXd& f);
  /// Total energy sum_q E_q(x) at t (the function whose minus gradient assemble() returns as f).
  double energy(const std::vector<Eigen::Vector3d>& x, double t) const;
  void projectRigid(const std::vector<Eigen::Vector3d>& x, Eigen::VectorXd& dx) const;
  static void removeRigidLoad(const std::vector<Eigen::Vector3d>& x, Eigen::VectorXd& f);
};

} // namespace pointmorph
