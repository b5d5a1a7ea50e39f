// PointMorph Core, private: the state of a MorphPlan, grouped by what invalidates it, and the stages
// of its data flow. Not installed, not included outside Core's MorphPlan*.cpp and stage files.
//
// Data flow, one file per stage:
//   PlanSetup.cpp       source + GeometryOptions -> PlanData (nodes, quadrature, stored surfels, pattern)
//   Surfels.cpp         the stored surfels' neighbourhoods, charts, shape functions and source forms
//   TargetForms.cpp     target -> TargetData (its forms in the source charts); material -> MaterialData
//   ShellEnergy.cpp     the energy of one quadrature point, its force and stiffness (the kernel)
//   Assembly.cpp        PlanData + TargetData + MaterialData at node positions x -> K(x), f(x)
//   Continuation.cpp    Gauss-Newton steps t_k = k/N, path tangents -> PathData
//   StepControl.cpp     steps by need for a path tolerance -> PathData
//   ModelControl.cpp    the automatic model: the node count chosen for the tolerance (a posteriori loop)
//   PathCaches.cpp      the frame cache's jets and the energy ranges over the path
//   FrameEvaluation.cpp PathData at any t -> Frame (Hermite interpolation, surfels, rigid placement)
//   MorphPlan.cpp       the public API: validation, invalidation, exceptions
#pragma once

#include "DeformationMeasure.h"
#include "MorphPlan.h"
#include "RigidPlacement.h"
#include "ShapeFunctions.h"
#include "SparseSystem.h"
#include "SurfaceGeometry.h"
#include "Validation.h"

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

// Light loops (a frame's surfel evaluation, a right-hand side) go parallel only above this much work
// (surfels x neighbours, ~4000 surfels at K = 24): below it, starting and joining threads costs more than
// the loop saves (torus 12000 surfels: 1.35 ms per frame on two threads against 1.6 ms on one).
constexpr std::size_t ParallelWork = 100000;
// The last continuation step jumps onto the target's nodes where they are downhill (landOnTarget), else
// iterates until its update is below FinalTolerance x diagonal (at most MaxExtraFinalIterations more),
// so that t = 1 lands on the target (Continuation.cpp, StepControl.cpp).
constexpr double FinalTolerance = 1e-6;
constexpr int MaxExtraFinalIterations = 20;
// The automatic model shares the tolerance: this part for the nodes (ModelControl.cpp), the rest for the
// continuation steps (StepControl.cpp).
constexpr double AutomaticNodeShare = 0.5;
// The fixed model's node count (numberOfNodes = 0 in Core, the filter's NumberOfNodes 2048): every point
// up to this many, else this many nodes by shape; also the automatic model's articulated model's.
constexpr std::size_t AutomaticNodeLimit = 2048;
// The automatic model gives up the steps by need at this many Gauss-Newton tries that did not converge
// (StepControl.cpp), and takes the articulated model: the bar, the strip and the dented torus have none
// at any tolerance; horse-01 and cat-01 (now articulated by their measure, so no loop) stall there at an
// update of about the convergence limit however short the step (9 and 11 such tries before the 1e-4 floor of
// the step, 130-190 factorisations).
constexpr int AutomaticStalls = 2;
// The automatic model's articulated branch (ModelControl.cpp, prepareAutomaticModel): where the target
// turns parts of the surface against each other by more than ArticulatedTurn (radians,
// DeformationMeasure::turn) while its metric changes (metricChange above ArticulatedMetric) at some
// places and not at others (metricMedian below ArticulatedConcentration x metricChange: joints between
// nearly rigid parts), the interpolated forms have no surface that realises them, Gauss-Newton converges
// only linearly and the steps by need stall. A metric that changes everywhere alike with the bend (a bar
// stretched 5% and bent 180 degrees: median 0.98 of the mean) stays compatible and on the loop, where
// its steps converge. Measured (docs/Design.md section 2, Benchmarks/AUTOMATIC_MODEL.md): turn 0.96-2.20,
// metric change 0.058-0.126 with median 0.16-0.38 of it on the six horse and cat poses, which all stall;
// the Table 1 sphere (turn 0.59, metric 0.22, median 1.12 of it), torus (0.34, 0.12, 0.78), the SMPL
// pair (0.22, 0.09, 1.02) and the stretched bars (1.34-1.79, 0.025-0.095, 0.97-0.98) converge, and the
// bar and strip turn 1.5-2.4 isometrically (metric change below 1e-3). Such scenes get
// AutomaticNodeLimit nodes by shape with ArticulatedNeighbours nearest nodes per surfel and
// ArticulatedSteps continuation steps of ArticulatedIterations Gauss-Newton iterations: the cheapest
// model within 1.1x the fixed model's edge distortion on horse-01 and cat-01 (Benchmarks/POSE_SWEEP.md;
// 24 neighbours cost 1.4x the set-up and 1.5x each factorisation there and buy 3-9% of the distortion; 2
// iterations per step leave the intermediate state 2.3x the distortion).
constexpr double ArticulatedTurn = 0.75;
constexpr double ArticulatedMetric = 0.01;
constexpr double ArticulatedConcentration = 0.5;
constexpr int ArticulatedNeighbours = 16;
constexpr int ArticulatedSteps = 2;
constexpr int ArticulatedIterations = 3;
// Steps by need in the articulated model (Continuation.cpp): the last iteration of each intermediate
// step measures its fidelity (the energy's actual decrease over the update against the quadratic
// model's, gaussNewtonStep); where it is off by more than ArticulatedSettle the state has not settled
// (the energy is still far from quadratic over the update) and the path is solved again with one step
// more, up to ArticulatedMaxSteps. Measured at the third iteration of t = 1/2 (Benchmarks/POSE_SWEEP.md):
// 1 - fidelity 0.003-0.009 on horse-08, -03, -01 and 0.021 on cat-01 (2 steps within 1.09x the fixed
// default's distortion) against 0.041 on cat-07 and 0.071 on cat-05 (1.23x and 1.55x with 2 steps).
constexpr double ArticulatedSettle = 0.03;
// The measure is a guess made before any solve; the articulated model's first step checks it
// (Continuation.cpp): where the forms are incompatible the energy after the step's iterations stays a
// residual (on the six horse and cat poses 2.6e-3 to 5.3e-2 of the step's starting energy); where it
// falls below ArticulatedResidual of it the minimiser has zero residual, the forms are compatible and the
// scene goes to the node loop (bars bent 180 degrees while a part of them stretches, which the measure
// takes for poses: 5.6e-5 to 1.6e-4).
constexpr double ArticulatedResidual = 6e-4;
constexpr int ArticulatedMaxSteps = 3;

inline bool report(const ProgressCallback& cb, double fraction, const char* stage)
{
  return !cb || cb(std::min(1.0, std::max(0.0, fraction)), stage);
}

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

struct StepState
{
  std::vector<Eigen::Vector3d> x; // node positions x(t_k)
  std::vector<Eigen::Vector3d> v; // path tangent dx/dt at t_k (K(x_k) v = d f / d t)
};

/// The continuation's cached path. Cleared whenever the target or the solver options change.
struct PathData
{
  bool ready = false;
  std::vector<StepState> states;
  std::vector<double> times;        // t of each state (k / N for the fixed continuation)
  std::vector<double> segmentError; // with a tolerance: estimated interpolation error of each segment
  std::vector<double> stateError;   // with a tolerance: the last Gauss-Newton update of each state
  // Frame cache: per cached state k, per surfel, the jets of x_k and of v_k (2 x 18 doubles). A frame
  // between t_k and t_k+1 combines four jets with the Hermite weights instead of summing K neighbours.
  std::vector<std::vector<ApproximantJet>> stateJets;
  RigidMotion endAlignment;                 // y(1) -> target
  double stretchingRange[2] = { 0.0, 0.0 }; // min and 99th percentile over the cached states
  double bendingRange[2] = { 0.0, 0.0 };
  std::shared_ptr<const Factorization> scratchFactor; // reused for factors that are not cached
};

/// The frames' normals, set by orient() from the caller's directions (setReferenceNormals) whenever the
/// model is built; does not touch the path.
/// sign: +1 or -1 per surfel, so that its chart normal agrees with the caller's reference at t = 0 (the
/// chart's own sign is arbitrary per surfel); empty: every sign +1.
/// reference: the caller's unit normals (zero where unusable). A frame's normal is the reference turned
/// by the rotation that takes the surfel's chart normal at t = 0 to its chart normal at t, so that t = 0
/// gives the caller's normals exactly. The chart normal alone is the normal of a plane fitted to the K
/// nearest nodes, which on parts thinner than the node spacing (fingers, ears) mixes both sides and
/// turns sideways: measured on the SMPL man at t = 0, 647 of 6890 points more than 60 degrees from the
/// mesh's normals, 24 backwards. Without a reference: the signed chart normal.
struct OrientationData
{
  std::vector<double>
    given;                // the caller's directions, 3n (kept only where a plan rebuilt by need re-orients)
  bool estimated = false; // given are estimates (MorphPlan::setReferenceNormals)
  std::vector<std::int8_t> sign; // +1 or -1 per surfel
  std::vector<Eigen::Vector3d> reference;
  double at(std::size_t q) const { return sign.empty() ? 1.0 : sign[q]; }
  /// The normal of surfel q whose signed (unit) chart normal is chart now and was chart0 at t = 0: the
  /// reference turned by the smallest rotation taking chart0 to chart, by Rodrigues' formula with the
  /// unnormalised axis k = chart0 x chart (|k| = sin, c = cos): R r = c r + k x r + k (k.r) / (1 + c).
  /// Per surfel and frame, so no square root and no normalisation: on a 40 000-point sphere with given
  /// normals, frames took 1.02-1.23x those without (pvpython, noisy), against 1.29x with Eigen's
  /// FromTwoVectors. A chart turned by 180 degrees has no smallest rotation: its own normal then.
  Eigen::Vector3d follow(std::size_t q, const Eigen::Vector3d& chart, const Eigen::Vector3d& chart0) const
  {
    if (reference.empty() || reference[q].isZero(0.0))
    {
      return chart;
    }
    const Eigen::Vector3d& r = reference[q];
    const double c = chart0.dot(chart);
    if (!(1.0 + c > 1e-12))
    {
      return chart;
    }
    const Eigen::Vector3d k = chart0.cross(chart);
    return c * r + k.cross(r) + k * (k.dot(r) / (1.0 + c));
  }
};

/// The automatic model (NodePlacement::Automatic, ModelControl.cpp): what the node loop found.
struct AutomaticModelData
{
  bool choosing = false; // inside the loop: computeStates solves the current model only
  // The last two models' largest frame distance (absolute) at t = 0, 0.25, 0.5, 0.75, 1 (0 at the ends,
  // where every model is exact): the node part of a frame's EstimatedError, linear between.
  double modelError[5] = { 0.0, 0.0, 0.0, 0.0, 0.0 };
  double errorAt(double t) const;
  std::vector<std::size_t> levels; // node counts solved, the last one kept
  // The scene's deformation, measured on the points at setTarget (DeformationMeasure.h), and whether it
  // is articulated (ArticulatedTurn, ArticulatedMetric, ArticulatedConcentration; with
  // GeometryOptions::detectArticulation): then the model is the articulated one from the start, with no
  // node loop.
  DeformationMeasure measure;
  bool articulated = false;
  // The articulated model's step count (ArticulatedSteps, one more each time a state did not settle) and
  // whether the last solve asked for one more.
  int articulatedSteps = ArticulatedSteps;
  bool moreSteps = false;
  // The articulated model's first step found the forms compatible (ArticulatedResidual): the loop.
  bool compatible = false;
  // The path is the articulated model's (articulatedSteps fixed steps of ArticulatedIterations, on
  // AutomaticNodeLimit nodes with ArticulatedNeighbours neighbours): chosen for an articulated scene, or
  // where the steps by need stalled (Gauss-Newton creeps along a soft mode); its frames carry no
  // EstimatedError.
  bool fixedSteps = false;
  // The last model's path as the next one's start: its step times and, per state, the node positions
  // of the next model (its surfel positions at those points). Empty: steps chosen from scratch.
  std::vector<double> seedTimes;
  std::vector<std::vector<Eigen::Vector3d>> seedStates;
};

class MorphPlanImpl
{
public:
  Distribution distribution; // Distribution::points resolved into PlanData::output at build
  PlanData plan;
  OrientationData orientation;
  TargetData target;
  SolverOptions solver;
  MaterialData material;
  PathData path;
  PlanStatistics stats;
  AutomaticModelData automatic;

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

  // PlanSetup.cpp
  /// Nodes by shape and the model on them; with NodePlacement::Need only the diagonal (nodes at target).
  Status buildPlan(const ProgressCallback& progress);
  Status buildModel(std::vector<std::size_t> nodes, const ProgressCallback& progress);
  /// buildModel, then the material and the orientation; a model left half built (cancelled, or
  /// degenerate) is cleared, so that it does not pass for one the next target keeps.
  Status buildReadyModel(std::vector<std::size_t> nodes, const ProgressCallback& progress);
  Status placeNodesByNeed(const ProgressCallback& progress);
  void orient();
  bool modelBuilt() const { return !plan.surfels.empty(); }
  std::vector<std::uint32_t> storeSurfels(const std::vector<std::size_t>& candidates);
  // Surfels.cpp
  Status buildSurfels(const std::vector<std::size_t>& candidates, const std::vector<std::uint32_t>& surfelOf,
    int K, const ProgressCallback& progress);
  Status chooseQuadrature(const std::vector<std::size_t>& candidates,
    const std::vector<std::uint32_t>& surfelOf, bool everyPoint, const ProgressCallback& progress);
  Status setPattern();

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

  // Continuation.cpp
  Status computeStates(const ProgressCallback& progress);
  /// The energy at t before and after one Gauss-Newton update, and the fall the quadratic model
  /// predicts for it (1/2 f . dx).
  struct EnergyChange
  {
    double before = 0.0, after = 0.0, predicted = 0.0;
    /// The actual fall against the predicted one; 1 where the prediction is below 1% of the energy
    /// left (converged).
    double fidelity() const { return predicted > 0.01 * after ? (before - after) / predicted : 1.0; }
  };
  /// One Gauss-Newton iteration at t from x (updated in place). Optional outputs: the factor and the
  /// configuration it was assembled at, the largest node update, and the energy change (two energy
  /// evaluations).
  Status gaussNewtonStep(std::vector<Eigen::Vector3d>& x, double t, double tPrevious, bool naive,
    std::shared_ptr<const Factorization>* assembled, std::vector<Eigen::Vector3d>* assembledAt = nullptr,
    double* stepSize = nullptr, EnergyChange* change = nullptr);
  Status tangent(
    const std::vector<Eigen::Vector3d>& at, const Factorization& factor, std::vector<Eigen::Vector3d>& v);
  /// At t = 1: replace x by the target's own nodes placed on x, where the t = 1 energy falls all the way
  /// there (Continuation.cpp says why). Returns whether it did.
  bool landOnTarget(std::vector<Eigen::Vector3d>& x) const;
  // StepControl.cpp
  /// The path's steps are chosen by need (a tolerance, the residual rule, a non-rigid target): its
  /// times are path.times, not k / N.
  bool stepsByNeed() const
  {
    return solver.tolerance > 0.0 && solver.update != UpdateRule::NaiveIncrement && !target.rigid &&
      !automatic.fixedSteps;
  }
  /// The fixed continuation's steps and Gauss-Newton iterations per step: the SolverOptions', or the
  /// articulated model's (ModelControl.cpp).
  int fixedStepCount() const
  {
    return automatic.fixedSteps ? automatic.articulatedSteps : solver.incrementalSteps;
  }
  int fixedIterations() const
  {
    return automatic.fixedSteps ? ArticulatedIterations : solver.iterationsPerStep;
  }
  /// K, the nearest nodes per surfel of the model being built: the GeometryOptions', at most
  /// ArticulatedNeighbours for the automatic model's articulated branch.
  int modelNeighbours() const
  {
    return automatic.fixedSteps ? std::min(plan.geometry.neighborhoodSize, ArticulatedNeighbours)
                                : plan.geometry.neighborhoodSize;
  }
  /// Whether the built model is the one of `nodes` nodes by shape with modelNeighbours() neighbours.
  bool modelIs(std::size_t nodes) const
  {
    return !plan.surfels.empty() && plan.nodes0.size() == nodes &&
      stats.neighbors == std::min<int>(modelNeighbours(), int(nodes));
  }
  Status computeAdaptiveStates(const ProgressCallback& progress);
  Status estimateSegmentError(const StepState& a, const StepState& b, double ta, double tb, double& error);
  // ModelControl.cpp
  /// The automatic model's first node count (build(): nodes by shape, so that setTarget can run).
  std::size_t firstAutomaticNodes() const;
  /// The node loop: solves the path on growing models until two agree to the tolerance.
  Status chooseModel(const ProgressCallback& progress);
  /// At setTarget: measure the deformation, decide whether the scene is articulated, and make the model
  /// that setTarget's forms need (the articulated one, or the loop's first).
  Status prepareAutomaticModel(const ProgressCallback& progress);
  /// Build (unless it is the current model) and prepare the articulated model; fixedSteps from then on.
  /// built: whether it was built now (then setTarget's forms must be prepared on it).
  Status useArticulatedModel(const ProgressCallback& progress, bool* built = nullptr);
  /// The articulated model's path (fixed steps), its level recorded, no estimate.
  Status solveArticulatedModel(const ProgressCallback& progress);
  // PathCaches.cpp
  void cacheStateJets();
  void computeEnergyRanges();
  void clearStates()
  {
    path.ready = false;
    path.states.clear();
    path.times.clear();
    path.segmentError.clear();
    path.stateError.clear();
    path.stateJets.clear();
    stats.frameCacheBytes = 0;
    stats.endpointError = 0;
  }
  // The continuation's progress callback, polled inside each Gauss-Newton iteration (between assembly,
  // factorisation and solve) so that an abort is honoured within one of those pieces.
  const ProgressCallback* polling = nullptr;
  double pollingFraction = 0.0;
  bool cancelRequested() const { return polling && *polling && !(*polling)(pollingFraction, "continuation"); }

  // FrameEvaluation.cpp
  Status frame(double t, Frame& out, const ProgressCallback& progress);
  void rigidFrame(double t, Frame& out) const;
  Status interpolatedFrame(double t, Frame& out, const ProgressCallback& progress);
  void placeRigidly(double t, Frame& out) const;
  Status finishFrame(Frame& out) const;
  void evaluateFrame(const std::vector<Eigen::Vector3d>& x, double t, Frame& out) const;
  template <class JetAt>
  void evaluateSurfels(const JetAt& jetAt, double t, Frame& out) const;
};

} // namespace pointmorph
