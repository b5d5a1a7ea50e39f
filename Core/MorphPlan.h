// PointMorph Core: the public interface of the physically based morph.
//
// Nothing in Core/ includes a VTK header (TTK's core/base rule): the VTK filter converts vtkPointSet
// to the plain arrays below, calls Core, and converts back.
#pragma once

#include "MorphOptions.h"
#include "Numerics/Reduction.h"
#include "Status.h"

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

namespace pointmorph
{

/**
 * How a plan is shared among processes (MorphPlan::build). Every process holds the whole source and
 * target positions (24 bytes a point each) and the small global problem (nodes, quadrature points,
 * continuation: replicated, the same arithmetic on every process); it builds and evaluates the surfels
 * (charts, shape functions, forms, frames: most of the memory and of a frame's time) only for its own
 * points and the quadrature points. Global sums (quadrature weights, node masses, rigid fits,
 * totals, energy ranges) go through reduce. The default, one process and every point, is the serial
 * plan: identical arithmetic, nothing reduced.
 */
struct Distribution
{
  /// The source points whose frames this process evaluates; a Frame's arrays follow this order (may be
  /// empty: a process with no piece). Without reduce (one process) it must be empty: every point, in order.
  std::vector<std::size_t> points;
  /// Per entry of points: 1 if this process counts the point in global sums (a point that two pieces
  /// share is counted by one of them). Empty: every entry counts.
  std::vector<unsigned char> counted;
  /// The global reduction (vtkMultiProcessController::AllReduce in the filter). Empty: one process.
  ReduceCallback reduce;
};

/// Solver diagnostics of one frame.
struct FrameDiagnostics
{
  int solves = 0;             ///< linear solves spent on this frame (0 if served from cache)
  int nearestCachedStep = 0;  ///< index of the cached continuation state it started from
  double residualNorm = 0.0;  ///< sqrt(residual energy / total area) of the frame
  bool rigidShortcut = false; ///< target is a rigid motion of the source: no elastic solve
  /// Estimated distance of the frame to the converged path, relative to the source's bounding-box
  /// diagonal (SolverOptions::tolerance > 0 only; -1 when not estimated).
  double estimatedError = -1.0;
};

/// One in-between shape. Arrays are per surfel (per input point; with a Distribution, per entry of its
/// points), 3 components where stated. Totals and ranges are global.
struct Frame
{
  double t = 0.0;
  std::vector<double> positions;        ///< 3n, placed rigidly (slerp of the end rotation)
  std::vector<double> displacement;     ///< 3n, positions - source
  std::vector<double> normals;          ///< 3n, unit: the shell's normal, placed like the positions
  std::vector<double> stretchingEnergy; ///< n, alpha/2 eps^T D eps, eps from the SOURCE forms
  std::vector<double> bendingEnergy;    ///< n, beta/2 kappa^T D kappa, kappa from the SOURCE forms
  std::vector<double> residualEnergy;   ///< n, energy density of the strain left against the target at t
  double totalStretchingEnergy = 0.0;   ///< area-weighted sum of stretchingEnergy
  double totalBendingEnergy = 0.0;      ///< area-weighted sum of bendingEnergy
  double totalResidualEnergy = 0.0;     ///< area-weighted sum of residualEnergy
  /// The energy densities' range over the whole path (not this frame): the smallest value and the 99th
  /// percentile of all points' values at all cached continuation states. The same in every frame of a
  /// path, so a colour map set from it means the same at every t; the percentile, not the maximum, so
  /// that a few hot spots do not leave the rest of the surface in one colour. Zero with computeEnergies
  /// off or for a rigid target (all energies are zero).
  double stretchingEnergyRange[2] = { 0.0, 0.0 };
  double bendingEnergyRange[2] = { 0.0, 0.0 };
  FrameDiagnostics diagnostics;
};

/// Set-up statistics of a plan (what was built, how well conditioned).
struct PlanStatistics
{
  std::size_t surfels = 0;
  std::size_t nodes = 0;
  int neighbors = 0;
  int pseudoInverseCharts = 0;   ///< charts whose moment matrix stayed ill-conditioned (pseudo-inverse)
  double maxMomentCondition = 0; ///< largest cond(A) over charts, after support growth
  double meanSupportGrowth = 1;  ///< mean factor by which supports were grown
  double diagonal = 0;           ///< bounding-box diagonal of the source
  double alphaOverBeta = 0;      ///< membrane to bending stiffness ratio (12 / h^2 for a uniform shell)
  std::size_t factorNonZeros = 0;
  double factorFlops = 0; ///< flops of one numeric factorisation
  /// Gauss-Newton iterations of the last step: to convergence, or up to and including the one that
  /// assembles on the target after the jump there (landOnTarget: 2 with the fixed steps).
  int iterationsAtEnd = 0;
  /// How far the path's end (the t = 1 frame) is from the target: the largest point distance over the
  /// diagonal, after the continuation (about 1e-15 when it converged; see MorphPlan::EndpointTolerance).
  double endpointError = 0;
  int factorizations = 0;    ///< numeric factorisations of the continuation
  int continuationSteps = 0; ///< accepted continuation steps (with a tolerance: chosen by need)
  int rejectedSteps = 0;     ///< steps tried and rejected (with a tolerance)
  /// The automatic model (NodePlacement::Automatic): the node counts it solved, the last one kept, and
  /// the largest frame distance between the last two (over the diagonal; 0 with one model; -1 with the
  /// articulated model, which it does not estimate).
  std::vector<std::size_t> modelLevels;
  double modelError = 0;
  /// The automatic model's measure of the deformation (DeformationMeasure.h, at setTarget): the mean
  /// metric change, its median over the points, and the turn (radians), and whether it took the
  /// articulated model (2048 nodes, 16 neighbours, 2 or 3 steps of 3 iterations, no estimate; for an
  /// articulated scene, or where the steps by need stalled at joints), or the fixed model (2048 nodes,
  /// the SolverOptions' steps and iterations, no estimate: where they stalled on a surface that strains
  /// everywhere alike, such as a flat sheet bent into a cap).
  double metricChange = 0;
  double metricMedian = 0;
  double turn = 0;
  bool articulatedModel = false;
  bool fixedModel = false;
  std::size_t frameCacheBytes =
    0; ///< memory of the frame cache (jets of the cached states), 0 if over budget
};

class MorphPlanImpl;

/**
 * @class MorphPlan
 * @brief Everything of the morph that does not depend on t, plus the cached continuation states.
 *
 * Invalidation follows what each part depends on (docs/Design.md, "Time and caching"):
 * - build(): the source and the GeometryOptions: nodes, neighbourhoods, charts, MLS shape functions,
 *   sparsity pattern and CHOLMOD symbolic analysis;
 * - setTarget(): the target: its forms in the source charts;
 * - setSolverOptions(): material, steps, iterations, update rule, anchors;
 * - frame(t): any t in [0,1]; continuation states x(t_k) are computed once and cached, a new t starts from
 *   the nearest cached state.
 */
class MorphPlan
{
public:
  /// Build the plan for a source point set (3n doubles, xyz interleaved).
  /// Returns nullptr and an error Status on bad input; the inputs are never modified. No call of this
  /// class throws: running out of memory, here or in a worker thread, comes back as an error Status.
  /// distribution: this process's share of a plan spread over several processes (see Distribution);
  /// every process then makes the same calls with the same whole source and target.
  static std::unique_ptr<MorphPlan> build(const std::vector<double>& source, const GeometryOptions& options,
    Status& status, const ProgressCallback& progress = {}, Distribution distribution = {});

  ~MorphPlan();
  MorphPlan(const MorphPlan&) = delete;
  MorphPlan& operator=(const MorphPlan&) = delete;

  /// Target positions, same count as the source, corresponding by index. Clears the cached states.
  Status setTarget(const std::vector<double>& target, const ProgressCallback& progress = {});

  /// Material, continuation and placement. Clears the cached states if anything changed; a no-op (the
  /// cached path stays) when the options equal the current ones.
  Status setSolverOptions(const SolverOptions& options);

  /// The frames' normals: 3n doubles, one direction per source point (need not be unit). A frame's
  /// normal is the reference turned by the rotation of the surfel's chart normal from t = 0 to t, so
  /// t = 0 gives the references themselves; where a reference is zero or not finite, the chart normal
  /// with the chart's own sign. Empty: the chart normals with the charts' own orientation (consistent
  /// within a chart only). Kept until the next build(); the path stays cached.
  /// estimated: the references are estimates (the filter's, from the triangles around each point), less
  /// accurate than the chart normal on a smooth, well-sampled surface (a 32 x 32 sphere: 1.8e-2 rad
  /// against 3.5e-4); they then replace the chart normal only where the two differ by more than
  /// EstimatedNormalTrust (30 degrees), which is where the chart fit mixes both sides of a thin part.
  Status setReferenceNormals(const std::vector<double>& normals, bool estimated = false);
  /// A path whose end is farther than this from the target (PlanStatistics::endpointError, over the
  /// diagonal) did not converge there: Gauss-Newton stopped in another minimum of the shell energy (a
  /// target that passes through itself, or a rotation too large for the steps). The filter warns.
  static constexpr double EndpointTolerance = 1e-6;
  /// See setReferenceNormals: the angle (radians) beyond which an estimated reference overrules the chart.
  static constexpr double EstimatedNormalTrust = 0.5235987755982988; // 30 degrees

  /// Compute (or fetch from the cache) the frame at t in [0,1].
  Status frame(double t, Frame& out, const ProgressCallback& progress = {});

  const PlanStatistics& statistics() const;
  const GeometryOptions& geometryOptions() const;
  const SolverOptions& solverOptions() const;
  bool hasTarget() const;

  /// Indices (into the source points) of the simulation nodes.
  const std::vector<std::size_t>& nodeIndices() const;

  /// Node positions x_I of the continuation state at step k (0..steps), unplaced; for tests.
  Status stepState(int k, std::vector<double>& nodePositions, const ProgressCallback& progress = {});

  /// Assembled stiffness K (dense, 3N x 3N) and rigid modes (3N x 6) at the source; for tests only
  /// (small N).
  void denseStiffnessAtSource(std::vector<double>& K, std::vector<double>& rigidModes) const;

  /// The energy E(x) at node positions x (3N doubles) and time t, the load f = -dE/dx, and (if stiffness
  /// is given) the dense Gauss-Newton stiffness (3N x 3N, column-major), exactly as the continuation
  /// assembles them (residual update rule); for the finite-difference tests (small N). Needs a target.
  Status systemAt(const std::vector<double>& nodePositions, double t, double& energy,
    std::vector<double>& load, std::vector<double>* stiffness = nullptr) const;

private:
  explicit MorphPlan(std::unique_ptr<MorphPlanImpl> impl);
  std::unique_ptr<MorphPlanImpl> Impl;
};

/// One-call convenience: build, set target, solver options, frame(t).
Status morphFrame(const std::vector<double>& source, const std::vector<double>& target,
  const GeometryOptions& geometry, const SolverOptions& solver, double t, Frame& out);

/// The linear blend of positions (the baseline a physical morph must beat).
std::vector<double> linearBlend(
  const std::vector<double>& source, const std::vector<double>& target, double t);

} // namespace pointmorph
