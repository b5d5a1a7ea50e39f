// PointMorph Core, Morph, private: the state of a MorphPlan, grouped by what invalidates it, and the
// stages of its data flow. Not installed, not included outside Core/Morph.
//
// Data flow, one file per stage (the shell's stages in Core/Shell, ShellModel.h):
//   Shell/ShellSetup.cpp   source + GeometryOptions -> PlanData (nodes, quadrature, stored surfels, pattern)
//   Shell/Surfels.cpp      the stored surfels' neighbourhoods, charts, shape functions and source forms
//   Shell/TargetForms.cpp  target -> TargetData (its forms in the source charts); material -> MaterialData
//   Shell/ShellEnergy.cpp  the energy of one quadrature point, its force and stiffness (the kernel)
//   Shell/Assembly.cpp     PlanData + TargetData + MaterialData at node positions x -> K(x), f(x)
//   PlanSetup.cpp       which nodes the morph's model takes (by shape, by need), and its orientation
//   Continuation.cpp    Gauss-Newton steps t_k = k/N, path tangents -> PathData
//   StepControl.cpp     steps by need for a path tolerance -> PathData
//   ModelControl.cpp    the automatic model: the node count chosen for the tolerance (a posteriori loop)
//   PathCaches.cpp      the frame cache's jets and the energy ranges over the path
//   FrameEvaluation.cpp PathData at any t -> Frame (Hermite interpolation, surfels, rigid placement)
//   FineLevel.cpp       the frame's mesh-scale level: one sparse solve on a factor kept with the path
//   MorphPlan.cpp       the public API: validation, invalidation, exceptions
#pragma once

#include "Geometry/DeformationMeasure.h"
#include "Morph/FineLevel.h"
#include "MorphPlan.h"
#include "Shell/ShellModel.h"

#include <Eigen/Core>
#include <Eigen/Geometry> // cross

#include <algorithm>
#include <array>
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
// The fine level's corrections are computed at most this far apart in t (FrameEvaluation.cpp,
// computeFineCorrections) on a path with an EstimatedError, and half that on one without (the
// articulated model's poses turn parts far between states, and the correction turns with them; the
// fixed model's path alike).
constexpr double FineCorrectionStep = 0.2;
constexpr double FineCorrectionStepWithoutEstimate = 0.1;
// The automatic model shares the tolerance: this part for the nodes (ModelControl.cpp), the rest for the
// continuation steps (StepControl.cpp).
constexpr double AutomaticNodeShare = 0.5;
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
  // With a tolerance, per segment: the nodes at its midpoint after the Gauss-Newton update from the
  // interpolation there (segmentError's size), so that the refined frames' error can be measured too.
  std::vector<std::vector<Eigen::Vector3d>> midStates;
  // Frame cache: per cached state k, per surfel, the jets of x_k and of v_k (2 x 18 doubles). A frame
  // between t_k and t_k+1 combines four jets with the Hermite weights instead of summing K neighbours.
  std::vector<std::vector<ApproximantJet>> stateJets;
  RigidMotion endAlignment;                 // y(1) -> target
  double stretchingRange[2] = { 0.0, 0.0 }; // min and 99th percentile over the cached states
  double bendingRange[2] = { 0.0, 0.0 };
  FineLevel fine; // the frames' mesh-scale level (SolverOptions::fineLevel), built at the first frame
  // Per correction time (fineTimes: the states' and between them, at most FineCorrectionStep apart), per
  // source point: the fine level's correction of the unplaced frame (refined minus unrefined; zero at the
  // ends), computed at the first frame that needs it.
  std::vector<std::vector<Eigen::Vector3d>> fineCorrection;
  std::vector<double> fineTimes;
  // With steps by need, per segment: the interpolated correction's largest distance at the midpoint from
  // the exact refinement there (part of EstimatedError).
  std::vector<double> fineSegmentError;
  // With steps by need, per continuation segment: the frame a user gets at a quarter, half and three
  // quarters of it (the interpolated path refined by the interpolated correction) against the refined
  // converged frame there, as shapes (after the rigid motion that best fits one onto the other); the
  // quarters only on segments longer than FineCorrectionStep (else -1). EstimatedError's path part.
  std::vector<std::array<double, 3>> refinedSegmentError;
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
  // With fixedSteps: the fixed model's steps, iterations and neighbours (the SolverOptions' and
  // GeometryOptions') instead of the articulated model's, on as many nodes (ModelControl.cpp,
  // solveFixedModel: where steps by need stall on a surface that strains everywhere alike).
  bool fixedModel = false;
  // The last model's path as the next one's start: its step times and, per state, the node positions
  // of the next model (its surfel positions at those points). Empty: steps chosen from scratch.
  std::vector<double> seedTimes;
  std::vector<std::vector<Eigen::Vector3d>> seedStates;
};

/**
 * @class MorphPlanImpl
 * @brief The state of a MorphPlan: its shell (ShellModel) and the path, the frames' orientation and the
 * automatic model on top of it.
 */
class MorphPlanImpl : public ShellModel
{
public:
  OrientationData orientation;
  PathData path;
  AutomaticModelData automatic;

  // PlanSetup.cpp
  /// Nodes by shape and the model on them; with NodePlacement::Need only the diagonal (nodes at target).
  Status buildPlan(const ProgressCallback& progress);
  /// buildModel, then the material and the orientation; a model left half built (cancelled, or
  /// degenerate) is cleared, so that it does not pass for one the next target keeps.
  Status buildReadyModel(std::vector<std::size_t> nodes, const ProgressCallback& progress);
  Status placeNodesByNeed(const ProgressCallback& progress);
  void orient();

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
  /// The automatic model's articulated path (fixed steps of its own count, iterations and neighbours).
  bool articulatedPath() const { return automatic.fixedSteps && !automatic.fixedModel; }
  /// The fixed continuation's steps and Gauss-Newton iterations per step: the SolverOptions', or the
  /// articulated model's (ModelControl.cpp).
  int fixedStepCount() const
  {
    return articulatedPath() ? automatic.articulatedSteps : solver.incrementalSteps;
  }
  int fixedIterations() const { return articulatedPath() ? ArticulatedIterations : solver.iterationsPerStep; }
  /// K, the nearest nodes per surfel of the model being built: the GeometryOptions', at most
  /// ArticulatedNeighbours for the automatic model's articulated branch.
  int modelNeighbours() const
  {
    return articulatedPath() ? std::min(plan.geometry.neighborhoodSize, ArticulatedNeighbours)
                             : plan.geometry.neighborhoodSize;
  }
  /// Whether the built model is the one of `nodes` nodes by shape with modelNeighbours() neighbours.
  bool modelIs(std::size_t nodes) const
  {
    return !plan.surfels.empty() && plan.nodes0.size() == nodes &&
      stats.neighbors == supportNeighbours(modelNeighbours(), nodes, plan.source.size());
  }
  Status computeAdaptiveStates(const ProgressCallback& progress);
  /// The segment's interpolation error: the Gauss-Newton update at its midpoint from the cubic Hermite
  /// interpolation there; `mid` gets the updated midpoint nodes.
  Status estimateSegmentError(const StepState& a, const StepState& b, double ta, double tb, double& error,
    std::vector<Eigen::Vector3d>& mid);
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
  /// The same for the articulated model (articulated) or the fixed model's steps on its nodes.
  Status useFixedStepsModel(const ProgressCallback& progress, bool articulated, bool* built);
  /// The articulated model's path (fixed steps), its level recorded, no estimate.
  Status solveArticulatedModel(const ProgressCallback& progress);
  /// The fixed model's path (AutomaticNodeLimit nodes, the options' steps and iterations), no estimate.
  Status solveFixedModel(const ProgressCallback& progress);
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
    path.midStates.clear();
    path.stateJets.clear();
    path.fineCorrection.clear();
    path.fineSegmentError.clear();
    path.refinedSegmentError.clear();
    path.fineTimes.clear();
    stats.frameCacheBytes = 0;
    stats.endpointError = 0;
  }
  /// The fine level itself (its neighbours, fits and factor) depends on the source, the target and the
  /// material alone, not on the shell's model or path: it is kept by clearStates (the automatic model's
  /// node loop refines its check frames on each model; on the Table 1 torus three builds of it were
  /// 0.3 s of a 1.3 s loop) and cleared here, where those change.
  void clearFineLevel() { path.fine.clear(); }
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
  /// The rigid motion placeRigidly gives the (unplaced) frame at t, and its turn alone (without anchors
  /// it does not depend on the frame: no centroid, no reduce).
  RigidMotion placement(double t, const Frame& out) const;
  Eigen::Matrix3d placementTurn(double t, const Frame& out) const;
  /// The fine level (FineLevel.h) on the unplaced frame, built at its first use; gathers every point's
  /// position through the reduce when the plan is spread over processes.
  Status refineFrame(double t, Frame& out, const ProgressCallback& progress);
  /// Whether a frame at t is refined at all, the fine level built (once per path), and a frame refined
  /// at its own t (one solve).
  bool refines(double t) const;
  Status buildFineLevel(const ProgressCallback& progress);
  Status refineExactly(double t, Frame& out, const ProgressCallback& progress);
  Status exactCorrection(double t, std::vector<Eigen::Vector3d>& correction);
  /// path.refinedSegmentError from path.midStates (FrameEvaluation.cpp).
  Status measureRefinedSegments(const ProgressCallback& progress);
  /// The Hermite interpolation of the states' corrections at t: its segment, weights and tangents' ends.
  struct CorrectionWeights
  {
    int k = 0, a0 = 0, a1 = 0, b0 = 0, b1 = 0;
    double s = 0.0, h00 = 1.0, h01 = 0.0, h10 = 0.0, h11 = 0.0, ia = 0.0, ib = 0.0;
  };
  CorrectionWeights correctionWeights(double t) const;
  Eigen::Vector3d correctionAt(const CorrectionWeights& w, std::size_t p) const;
  void gatherFrame(const Frame& out, Points& y) const;
  void addCorrection(Frame& out, const Points& after, const Points& before) const;
  Status computeFineCorrections(const ProgressCallback& progress);
  Status finishFrame(Frame& out) const;
  void evaluateFrame(const std::vector<Eigen::Vector3d>& x, double t, Frame& out) const;
  template <class JetAt>
  void evaluateSurfels(const JetAt& jetAt, double t, Frame& out) const;
};

} // namespace pointmorph
