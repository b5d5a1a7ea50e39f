// PointMorph Core: the parameters of a morph, split by what they invalidate.
#pragma once

#include "Geometry/Basis.h"
#include "Numerics/LinearSolver.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pointmorph
{

/// How each continuation step forms its right-hand side.
enum class UpdateRule
{
  Residual,      ///< f from eps*(t) - eps(X) measured on the current shape: errors do not accumulate
  NaiveIncrement ///< the paper's reading: f from eps*(t_k) - eps*(t_k-1), one solve, errors accumulate
};

/// Where the simulation nodes go (NodeSampling.h).
enum class NodePlacement
{
  Shape, ///< by the source's shape alone, chosen at build()
  Need,  ///< by the deformation's need, chosen at setTarget() (the rigid-fit residual of each cluster)
  /// The model chosen for the scene (ModelControl.cpp). At setTarget the deformation is measured on the
  /// points (DeformationMeasure.h): an articulated scene (parts turn by more than 0.75 rad against each
  /// other while the metric changes at the joints only) gets the articulated model, 2048 nodes by shape
  /// (at most numberOfNodes) with at most 16 neighbours and steps of 3 iterations (at least 2, one per
  /// ArticulatedTurn of the measured turn; one more where the
  /// middle state does not settle, Continuation.cpp), with no estimatedError: there no path converges
  /// to a tolerance on positions. Its first step checks the measure: where the energy falls to nearly
  /// nothing (compatible forms after all) the scene goes to the node loop below. Any other scene gets the
  /// node count chosen for SolverOptions::tolerance (> 0) by an a posteriori loop, at the first frame after
  /// setTarget or setSolverOptions: the path is solved (steps by need) on 128 nodes by shape, then on
  /// twice as many (started from the coarser path), until two successive models' shapes agree to the
  /// tolerance at t = 0.25, 0.5, 0.75 (at most numberOfNodes, 0: 4096); where its steps by need stall
  /// all the same, it takes the articulated model. The filter's NumberOfNodes = 0. The nodes are chosen
  /// at setTarget (build() makes no model, as with Need).
  Automatic
};

/// Everything the plan's geometry depends on: changing any of these rebuilds the plan.
struct GeometryOptions
{
  std::size_t numberOfNodes = 0; ///< 0 = automatic (all points up to 2048, else 2048 clustered)
  NodePlacement placement = NodePlacement::Shape;
  /// With NodePlacement::Need (NodeSampling.h, selectNodesByNeed): a cluster of m points has the need
  /// m (needFloor + its rigid-fit residual source -> target over its radius); clusters are split until
  /// numberOfNodes, or (numberOfNodes = 0) until every need is below needStop x the point count.
  double needFloor = 1.0;
  double needStop = 5e-3;
  /// K nearest nodes per surfel (the quadratic basis needs >= 6, at most 256); raised where the nodes are
  /// nearly the points, so that a support holds at least 40 points (ShellModel::supportNeighbours).
  int neighborhoodSize = 24;
  /// With NodePlacement::Automatic: measure the scene at setTarget and give an articulated one the
  /// articulated model at once (ModelControl.cpp). false: always the node loop first (where its steps
  /// stall it still takes the articulated model); for comparisons and tests.
  bool detectArticulation = true;
  /// Quadrature points of the energy: 0 = automatic (every surfel when all points are nodes, else
  /// 2 per node chosen by clustering, weighted by the area they stand for).
  std::size_t numberOfQuadraturePoints = 0;
  Basis basis = Basis::Quadratic;
  double conditionLimit = 1e6; ///< grow the support until cond(A) is below this, then pseudo-invert
  /// Optional per-point area weights (n values, e.g. one third of the incident triangle areas).
  /// Empty: estimated from the K-nearest-neighbour radius.
  std::vector<double> areas;
  /// Optional triangles of the source's polygons: 3 source point ids each (any orientation). Where given,
  /// the fine level adds each triangle's own turn and stretch to its point graph (FineLevel.cpp, "The
  /// triangle term"): a mesh then bends as closely to its interpolated dihedral angles as ARAP-c.
  /// Empty: a point cloud.
  std::vector<std::uint32_t> triangles;
  /// Keep the shape functions of the surfels that are not quadrature points (those a frame reads and no
  /// solve does) in single precision: 576 instead of 1152 bytes a surfel at K = 24, half of a plan's
  /// memory at 1M surfels. The rest forms, detail offsets and target forms are computed from the rounded
  /// values, so that the approximant is consistent and t = 0 and t = 1 stay exact; the solve is untouched.
  /// What it costs is measured in docs/Design.md ("Memory per surfel").
  bool singlePrecisionSurfels = true;
};

/// Shell material. alpha = E h / (1 - nu^2), beta = E h^3 / (12 (1 - nu^2)), or given directly.
struct Material
{
  double youngsModulus = 1.0;
  double poissonRatio = 0.3;
  double thickness = 0.0; ///< 0 = automatic: 1% of the source's bounding-box diagonal
  bool direct = false;    ///< use alpha and beta below instead of E, nu, h
  double alpha = 1.0;
  double beta = 1e-4;
  /// Optional per-point scale of E (n values; heterogeneous materials). Empty = uniform.
  std::vector<double> youngsModulusScale;
  /// Optional per-point thickness (n values, absolute). Empty = uniform.
  std::vector<double> thicknessPerPoint;
};

/// Continuation, solver and placement: changing these clears the cached states only.
struct SolverOptions
{
  Material material;
  int incrementalSteps = 5; ///< continuation steps N, t_k = k / N (5: the knee of speed vs error)
  /// 0 (default): the fixed continuation above. > 0: steps by need, so that the distance of every frame
  /// to the converged path stays below tolerance x the source's bounding-box diagonal: each step is
  /// iterated to convergence (the last one lands on the target's nodes where they are downhill),
  /// the interpolation error of each Hermite segment is estimated at its
  /// midpoint, and the step grows or shrinks with (tolerance / estimate)^(1/4) (the cubic's error is
  /// fourth order in the step). Frames then carry FrameDiagnostics::estimatedError.
  /// On the bar bent by 180 degrees the worst frame is within the tolerance with the estimate 0.84-1.01x
  /// the measured error (TestAdaptiveContinuation, Benchmarks/REPORT.md); on articulated poses
  /// Gauss-Newton converges slowly in the soft modes and steps by need can fail (horse_ref -> horse-01 at
  /// 1e-2: steps below 1e-4 of the path); the automatic model takes its articulated model there.
  /// Any value other than 0 must be in (0, 0.1] (the rule "Tolerance", Validation.cpp).
  /// With NodePlacement::Automatic the node count is chosen for it too (the filter's Tolerance).
  double tolerance = 0.0;
  int iterationsPerStep = 2; ///< Gauss-Newton iterations per step
  /// Extra iterations at t = 1 beyond those the convergence test asks for, with the fixed steps only.
  /// The last step jumps onto the target's nodes where that is downhill, and then stops (neither these
  /// nor the rest of iterationsPerStep would move the end); else it iterates until its update is below
  /// 1e-6 of the diagonal (at most 20 more), and these come on top.
  int finalIterations = 0;
  /// A t between cached steps is served by cubic Hermite interpolation of the cached path (states x_k and
  /// tangents dx/dt solved at each state): no solve per frame. frameIterations > 0 adds that many
  /// Gauss-Newton iterations (each assembles and factorises) for frames that must be converged at t.
  int frameIterations = 0;
  /// Keep, for every cached state, the per-surfel jets (approximant and derivatives) of its positions
  /// and tangent, so that a frame combines four jets instead of summing K neighbours (bar, torus,
  /// sphere of the benchmark: frames 1.7-1.9x cheaper; 1.7 kB per surfel at 5 steps, skipped above
  /// frameCacheBudget). Off: less memory, the same frames to rounding.
  bool frameCache = true;
  /// The frame cache is kept only up to this many MiB (about 1.7 kB per surfel at 5 steps: the default
  /// 256 covers some 150 000 surfels); a larger one is skipped and frames are evaluated from the node
  /// positions (the same frames to rounding, about 1.8x the time per frame). 0: never kept.
  double frameCacheBudget = 256.0;
  UpdateRule update = UpdateRule::Residual;
  LinearSolver solver = LinearSolver::CholmodSupernodal;
  bool detailOffsets = true; ///< carry each surfel's offset from the node approximant in its frame
  /// Refine every frame between the ends at the scale of the point spacing (Morph/FineLevel.h): each
  /// short edge takes its interpolated vector turned by the shell's local rotation: one sparse solve per
  /// cached state on a factor kept with the path, the corrections interpolated between the states. Off:
  /// the shell's surfels as they are (the paper's frame).
  bool fineLevel = true;
  bool computeEnergies = true; ///< energy densities are computed only when asked
  /// Optional anchor mask (n values, nonzero = anchored): the rigid placement follows this region.
  std::vector<unsigned char> anchors;
};

/// Equality of every field (NaN never equals: such options go on to validation, which rejects them).
inline bool operator==(const GeometryOptions& a, const GeometryOptions& b)
{
  return a.numberOfNodes == b.numberOfNodes && a.placement == b.placement && a.needFloor == b.needFloor &&
    a.needStop == b.needStop && a.neighborhoodSize == b.neighborhoodSize &&
    a.detectArticulation == b.detectArticulation &&
    a.numberOfQuadraturePoints == b.numberOfQuadraturePoints && a.basis == b.basis &&
    a.conditionLimit == b.conditionLimit && a.areas == b.areas &&
    a.singlePrecisionSurfels == b.singlePrecisionSurfels;
}
inline bool operator==(const Material& a, const Material& b)
{
  return a.youngsModulus == b.youngsModulus && a.poissonRatio == b.poissonRatio &&
    a.thickness == b.thickness && a.direct == b.direct && a.alpha == b.alpha && a.beta == b.beta &&
    a.youngsModulusScale == b.youngsModulusScale && a.thicknessPerPoint == b.thicknessPerPoint;
}
inline bool operator==(const SolverOptions& a, const SolverOptions& b)
{
  return a.material == b.material && a.incrementalSteps == b.incrementalSteps && a.tolerance == b.tolerance &&
    a.iterationsPerStep == b.iterationsPerStep && a.finalIterations == b.finalIterations &&
    a.frameIterations == b.frameIterations && a.frameCache == b.frameCache &&
    a.frameCacheBudget == b.frameCacheBudget && a.update == b.update && a.solver == b.solver &&
    a.detailOffsets == b.detailOffsets && a.fineLevel == b.fineLevel &&
    a.computeEnergies == b.computeEnergies && a.anchors == b.anchors;
}
inline bool operator!=(const GeometryOptions& a, const GeometryOptions& b)
{
  return !(a == b);
}
inline bool operator!=(const Material& a, const Material& b)
{
  return !(a == b);
}
inline bool operator!=(const SolverOptions& a, const SolverOptions& b)
{
  return !(a == b);
}

} // namespace pointmorph
