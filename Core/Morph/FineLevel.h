// PointMorph Core, Morph: the mesh-scale level of a frame (stage 5b, after FrameEvaluation's surfels).
#pragma once

#include "Geometry/Validation.h" // Points
#include "Numerics/SparseCholesky.h"
#include "Status.h"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pointmorph
{

// The fine level's graph and weights (FineLevel.cpp says why these values).
constexpr int FineEdgeNeighbours = 12;     // each point's nearest source points joined by an edge
constexpr int FineRotationNeighbours = 96; // the source points a point's local rotation is fitted over
                                           // (wide: the shell's frame is noisy at the node spacing)
// ... at most this far: FineFitRadius x the distance of the FineFitCore-th nearest point (on a surface
// about all 96; along a strip two or three points wide, where 96 points would reach far along a bend,
// the nearer ones only), and at least FineFitCore points.
constexpr int FineFitCore = 16;
constexpr double FineFitRadius = 2.5;
// A neighbour whose distance changes by more than this factor between the source and the target is no
// neighbour on the surface (a gap that opens or closes: legs, lips, an armpit) and joins neither the
// fits nor the edges; unless more than FineKeepShare of a point's fit neighbours would go, which is a
// real stretch, and then all stay.
constexpr double FineKeepRatio = 2.0;
constexpr double FineKeepShare = 0.5;
constexpr double FineAnchorWeight = 1e-4; // the pull to the shell's frame, per median edge weight (weak:
                                          // the shell gives rotations, the edges the shape; FIDELITY.md)
constexpr double FineWeightCap = 100.0;   // the largest edge weight, per median edge weight
// Where the source's triangles are given, their term's share of the matrix: its trace per the point
// graph's (FineLevel.cpp, "The triangle term").
constexpr double FineTriangleWeight = 2.0;
// How far each point's turn R_i(t) goes from the shell's turn toward the kinematic one (FineLevel.cpp,
// turnsAt): half way for a point cloud, 0.7 of the way with the triangles.
constexpr double FineKinematicShare = 0.5;
constexpr double FineKinematicShareWithTriangles = 0.7;

/// The rotation nearest to M (the rotation of its polar decomposition, det +1; for det M < 0 the one that
/// flips the smallest singular direction). M of rank 2 (a neighbourhood on a plane) has one too.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M);
/// The same rotation by the Jacobi SVD: some 5x the cost, accurate to round-off for any M.
Eigen::Matrix3d polarRotation(const Eigen::Matrix3d& M);

/**
 * @class FineLevel
 * @brief A frame's points made to keep the mesh-scale shape the two inputs interpolate, turned by the
 * shell's own local rotations: one sparse least-squares solve per frame on a factor computed once per
 * path.
 *
 * The shell gives a frame y(t) (the node approximant plus each point's detail offset, placed rigidly).
 * Its large scale is the shell's path; below the node spacing the offsets, blended linearly over an
 * approximant whose supports change from point to point, do not bend as the surface does (docs/Design.md
 * section 4). The fine level keeps y's large scale and rebuilds the small one from edges. Every point i
 * is joined to its FineEdgeNeighbours nearest source points; edge ij has its source vector e0 and target
 * vector e1 (neighbours are points near each other in both inputs: FineKeepRatio). L_i, the rotation of
 * the polar decomposition of the best linear fit of the target's FineFitCore neighbourhood of i to the
 * source's, is how the surface there turns from source to target. Its path at t, R_i(t), lies on the
 * geodesic between two estimates (half way for a point cloud, 0.7 of the way to the second with
 * triangles: FineKinematicShare): the shell's, W_i(t) exp(t log(W_i(1)^T L_i)) with W_i(t) the rotation
 * of y's wider FineRotationNeighbours neighbourhood (wide, because the shell's frame is noisy at the
 * node spacing), and the as-rigid-as-possible one, exp(t log L_i) (Alexa 2000), with the logarithm's
 * branch (its angle plus a multiple of 2 pi) the one nearest the shell's: a turn past 180 degrees is
 * taken the way the shell takes it, as ARAP-c's spanning tree would take it, with no tree.
 * S_i, the stretch of i's neighbourhood (the symmetric part of its best linear map e0 -> L_i^T e1),
 * gives the edge at t: q_ij(t) = U_i(t) e0 + t (L_i^T e1 - S_i e0), U_i(t) = sqrt((1 - t) I + t S_i^2),
 * so that U^T U is the linearly interpolated metric and q(1) = L_i^T e1 exactly. This is the
 * as-rigid-as-possible interpolation with rotations per point, steered by the shell, and the shell's
 * metric in place of a linear stretch. The frame minimises
 *
 *   sum over edges w_ij |x_j - x_i - d_ij|^2 + lambda sum_i |x_i - y_i|^2,
 *
 * d_ij the direction of R_i q_ij^(i) + R_j q_ij^(j) with the length (1 - t) l0 + t l1,
 * with w_ij = k_ij / (|e0| |e1|) (every edge counts by its relative change, measured alike from both inputs;
 * k_ij the mean of its ends' membrane stiffness E h, relative) and lambda = FineAnchorWeight x the
 * median w. The matrix (the graph Laplacian plus lambda I) depends on the two inputs only: factorised once
 * per target. Weights 1 / |e0|^2, from the source alone, bent 1.00-1.04x as far from the interpolated
 * dihedral angles on the poses (cat-05 1.13x ARAP-c's against 1.09x, horse-01 1.29x both) with more
 * edge and area distortion, and refactorised at each t with 1 / l(t)^2 they gain nothing more
 * (Benchmarks/FIDELITY.md, "Symmetric edge weights").
 *
 * The lengths are linear in t, as in ARAP, not those of the linearly interpolated metric the shell's
 * energy uses, sqrt((1 - t) l0^2 + t l1^2). Measured against ARAP-c (rotation fits about each point) (edge /
 * edge' / bend / area, means over t = 0.25, 0.5, 0.75; Benchmarks/FIDELITY.md): horse-01 0.69 / 0.66 / 1.55
 * / 1.04 with linear lengths against 0.97 / 0.45 / 1.55 / 1.48 with the metric's; cat-05 0.82 / 0.78 / 1.57
 * / 1.18 against 1.07 / 0.61 / 1.62 / 1.68; the SMPL arm raised 150 degrees 1.25 / 0.85 / 1.85 / 1.33 against
 * 1.25 / 0.44 / 1.82 / 1.65. Imposed on every edge of the point graph, the metric's lengths keep its own
 * measure but change the areas by half again as much; linear lengths keep both measures of length below
 * ARAP-c's. A strip stretched uniformly by 1.2 is then 1.1 long at t = 0.5, not the metric's sqrt(1.22).
 * The plain blend (1 - t) e0 + t R^T e1, without the stretch and the set length, measured
 * 0.92 / 0.90 / 1.51 / 0.97 (horse-01), 0.95 / 0.95 / 1.52 / 1.11 (cat-05), 1.34 / 1.05 / 1.87 / 1.42
 * (arm), and bent a bar 6.6e-4 short (the default 3.3e-4).
 *
 * MorphPlanImpl refines the cached continuation states only and interpolates their corrections between
 * them (FrameEvaluation.cpp, refineFrame).
 *
 * Where the source's triangles are given (a mesh), each triangle adds its own as-rigid-as-possible term on
 * its three edges (FineLevel.cpp, "The triangle term"): its turn relative to its corners' R_i(t), its
 * stretch, cotangent weights, FineTriangleWeight of the matrix. Without them (a point cloud) the level
 * is the point graph's alone.
 *
 * At t = 0 and t = 1 every term is met exactly by the source and the target, so the endpoints stay exact
 * (the filter does not even solve there).
 *
 * @sa MorphPlanImpl::frame
 */
class FineLevel
{
public:
  /// The graph of the source points, the target's rotations and the factor. `stiffness`: per point, the
  /// material's membrane stiffness (any common scale; empty = uniform): an edge weighs the mean of its
  /// ends', so that a stiff part keeps its interpolated shape and a soft one takes the misfit, as in the
  /// shell.
  /// `triangles`: 3 source point ids per triangle of the source's polygons, in any orientation (empty:
  /// a point cloud); where given, the triangle term joins the edges (FineLevel.cpp).
  Status build(const Points& source, const Points& target, const std::vector<double>& stiffness = {},
    const std::vector<std::uint32_t>& triangles = {});
  bool ready() const { return Factor.ready(); }
  void clear();
  /// Refine y (every point's frame position, in source order) in place at t in (0, 1). `placed`: the turn
  /// the frame will be given after (the rigid placement's), so that the kinematic turns, the target's,
  /// are those of the placed frame.
  void refine(double t, Points& y, const Eigen::Matrix3d& placed = Eigen::Matrix3d::Identity()) const;

private:
  /// Rotation of the polar decomposition of the fit of y's neighbourhood of every point (at most `most`
  /// of its fit neighbours) to the source's.
  void rotations(const Points& y, std::vector<Eigen::Matrix3d>& R, int most = FineRotationNeighbours,
    bool precise = false) const;
  /// Move the neighbours that are no neighbours in the target (FineKeepRatio) behind the fit's.
  void keepNeighbours(const Points& target, std::vector<double>& d2, int KR);
  /// Join the edge graph's components by their shortest links out (FineLevel.cpp says why).
  void linkComponents(
    const std::vector<double>& d2, int KR, std::vector<std::vector<std::uint32_t>>& edgesOf) const;
  /// R_i(t) of every point from the shell's wide fits W (FineLevel says how); `unplace` takes the
  /// kinematic turns to the frame's.
  void turnsAt(double t, const Eigen::Matrix3d& unplace, std::vector<Eigen::Matrix3d>& W) const;
  /// The triangles' own turns, stretches and cotangent weights (`local`: the points' L_i).
  void buildTriangles(const Points& target, const std::vector<std::uint32_t>& triangles,
    const std::vector<double>& stiffness, const std::vector<Eigen::Matrix3d>& local, double graphTrace);
  /// Every kept triangle's three weighted edge targets at t (`R`: the points' turns R_i(t)), added into
  /// the right-hand side.
  void addTriangleTargets(
    double t, const std::vector<Eigen::Matrix3d>& R, std::vector<Eigen::Vector3d>& rhs) const;

  Points Source;
  std::vector<std::uint32_t> Neighbours;   // FineRotationNeighbours per point (itself excluded)
  std::vector<std::uint8_t> FitCount;      // per point: how many of them the fits use (FineFitRadius)
  std::vector<Eigen::Vector3d> FitCentre;  // per point: the centroid of the source's fit neighbourhood
  std::vector<std::uint32_t> EdgeI, EdgeJ; // i < j
  std::vector<double> Weight;
  std::vector<std::uint32_t> Twin;             // per point: the first point at exactly its position
  std::vector<Eigen::Matrix3d> StretchAxes;    // per point: eigenvectors of S^2
  std::vector<Eigen::Vector3d> StretchSquared; // and its eigenvalues
  std::vector<Eigen::Vector3d> LocalTurn;      // per point: log(W_i(1)^T L_i), a rotation vector
  std::vector<Eigen::Vector3d> Turn;           // per point: log L_i
  std::vector<Eigen::Vector3d> E0, QI, QJ;     // e0, L_i^T e1 - S_i e0 and L_j^T e1 - S_j e0 per edge
  std::vector<double> Length0, Length1;        // |e0|, |e1|
  // The triangle term (empty for a point cloud), 108 bytes a kept triangle (about 216 a point of a
  // closed mesh): its corners, its own turn log(mean(L_corners)^T R_T), the upper triangle of its
  // stretch S_T, and per edge k (opposite corner k, from corner k + 1 to corner k + 2) its weight.
  std::vector<std::uint32_t> TriangleCorner;
  std::vector<Eigen::Vector3d> TriangleTurn;
  std::vector<std::array<double, 6>> TriangleStretch;
  std::vector<double> TriangleWeight;
  double KinematicShare = FineKinematicShare;
  double Lambda = 0.0;
  SparseCholesky Factor;
};

} // namespace pointmorph
