// Synthetic shapes with known answers, the benchmark's morph cases, a minimal OBJ reader for
// ../shared/data, and error measures. Used by the Core tests and the benchmark (one copy of each shape,
// so that a test and a benchmark row of the same name morph the same points).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace shapes
{

using Points = std::vector<double>; // xyz interleaved
using Edges = std::vector<std::pair<int, int>>;

struct Mesh
{
  Points points;
  std::vector<std::array<int, 3>> triangles;
  Edges edges;
};

/// nx x ny grid on [-L/2, L/2] x [-W/2, W/2] in the z = 0 plane; grid edges included.
Mesh barGrid(int nx, int ny, double length, double width);

/// Bend the flat bar isometrically into an arc of curvature k about the y axis (centre line length kept).
/// k = pi / length gives a half cylinder.
Points bendBar(const Points& flat, double curvature);

/// Uniform stretch of x by factor s.
Points stretchX(const Points& flat, double s);

/// Twist a bar about its long (x) axis by `angle` radians end to end.
Points twistBar(const Points& flat, double length, double angle);

/// Fibonacci sampling of a sphere of radius r with about one point per spacing^2 area.
Points sphere(double radius, double spacing);

/// Cylinder of radius r, height h, about the z axis, with ~spacing sampling (open ends).
Points cylinder(double radius, double height, double spacing);

/// Torus (major R, minor r), nu x nv samples, triangulated; squeeze scales z (paper's Figure 7).
Mesh torus(double R, double r, int nu, int nv, double squeezeZ = 1.0);

/// Sphere as a spherified cube (equal-angle), triangulated and outward oriented: m x m cells per face,
/// 6 m^2 + 2 points (m = 41 gives 10088, the paper's 10000).
Mesh cubeSphere(int m);

/// The cube sphere's target: elongated 1.6x along z with six bumps around the z axis.
Points bumpyEllipsoid(const Points& sphere);

/// A source and its target (same point count and order), with the exact answer where there is one.
struct MorphCase
{
  Mesh source; ///< with edges (and triangles where the shape is closed)
  Points target;
  double barCurvature = 0.0;    ///< the bar's: the exact frame at t is bendBar(source, t * curvature)
  double barBendStart = -1e300; ///< partialBendCase's: the exact frame is bendBarEnd(source, start, t k)
};

/// The benchmark's bar: an nx x ny grid on 1.0 x 0.1 bent into a half cylinder (curvature pi).
MorphCase barCase(int nx = 200, int ny = 20);

/// The flat bar (x along the length) with only its part beyond x = start bent, by curvature k; the
/// rest stays where it is (issue 10's partial bend: the exact frame at t is bendBarEnd(flat, start, t k)).
Points bendBarEnd(const Points& flat, double start, double curvature);

/// The benchmark's partial bend: barGrid(nx, ny, 1.0, 0.1) whose last quarter (x > 0.25) bends by 180
/// degrees (curvature 4 pi); barCurvature is that curvature, barBendStart 0.25.
MorphCase partialBendCase(int nx = 200, int ny = 20);

/// The benchmark's torus (R = 1, r = 0.4) of about n samples (exactly n where a grid allows, 12000 =
/// 150 x 80) squeezed to half its height in z (the paper's Figure 7).
MorphCase torusCase(long long n = 12000);

/// The benchmark's sphere: cubeSphere(m) to bumpyEllipsoid.
MorphCase sphereCase(int m = 41);

/// Minimal Wavefront OBJ reader: v lines and the first index of each f token (triangles).
bool readObj(const std::string& path, Mesh& mesh);

/// Unique undirected edges of a triangle list.
Edges edgesOf(const std::vector<std::array<int, 3>>& triangles);

/// Bounding-box diagonal.
double diagonal(const Points& p);

/// The proper rotation of the best rigid alignment of a onto b (Kabsch).
Eigen::Matrix3d bestRotation(const Points& a, const Points& b);

/// RMS distance between a and b after the best rigid alignment of a onto b (Kabsch).
double rmsAfterAlignment(const Points& a, const Points& b);
/// The largest point distance after the same (least-squares) alignment.
double maxAfterAlignment(const Points& a, const Points& b);

/// RMS over edges of (|e|_a - |e|_ref) / |e|_ref.
double edgeLengthRms(const Points& a, const Points& ref, const Edges& edges);

/// Mean over edges of | |e|_a - |e|_want | / |e|_want, with |e|_want interpolated (1-t) l0 + t l1.
double edgeLengthDeviation(const Points& a, const Points& p0, const Points& p1, double t, const Edges& edges);

/// Mean over the interior edges of mesh's triangles of |theta_a - theta_want| (radians), theta the
/// dihedral angle and theta_want = (1 - t) theta_0 + t theta_1 (theta_1 taken within pi of theta_0): the
/// issue's bend measure (Benchmarks/fidelity.py). With p0 = p1 = b it is the mean difference to b's angles.
double dihedralDeviation(const Points& a, const Points& p0, const Points& p1, double t, const Mesh& mesh);

/// The triangles as Core takes them (GeometryOptions::triangles): 3 point ids each.
std::vector<std::uint32_t> triangleIds(const Mesh& mesh);

/// Signed volume enclosed by a closed, consistently oriented triangle list.
double signedVolume(const Points& p, const std::vector<std::array<int, 3>>& triangles);

/// RMS distance between a and b point by point, without alignment.
double inPlaceRms(const Points& a, const Points& b);

/// Add Gaussian noise of standard deviation sigma (fixed seed).
Points addNoise(const Points& p, double sigma, unsigned seed);

/// The folder of the third-party meshes: $POINTMORPH_DATA_DIR when set, else the configured one
/// (../shared/data by default).
std::string dataDirectory();

/// dataDirectory() + "/" + relative.
std::string dataPath(const std::string& relative);

/// An independent sampling of a mesh's surface (issue 11's ground truth): `count` points drawn on its
/// triangles with probability proportional to area (fixed seed), in random order, each with the unit
/// normal of its triangle. Shares no vertex with the mesh and no order.
struct Resampling
{
  Points points;
  Points normals;
};
Resampling resampleSurface(const Mesh& mesh, std::size_t count, unsigned seed);

/// A random proper rotation (fixed seed) applied to the points, then the translation `shift` added.
Points rotateAndMove(
  const Points& p, unsigned seed, const Eigen::Vector3d& shift, Eigen::Matrix3d* rotation = nullptr);

/// Vertex normals of a triangle mesh (area-weighted sums of the triangle normals, unit).
Points vertexNormals(const Mesh& mesh);

/// Six landmark pairs (source id, sample id) as a user would click them: six extremities of the source
/// (farthest-point sampling: tips of paws, tail, head), each with the sample nearest its true place.
std::vector<std::pair<long long, long long>> extremeLandmarks(
  const Points& source, const Points& truth, const Points& samples);

/// Six landmark pairs at named features of a four-legged animal standing on its paws, up +y and head
/// toward +z (cat-reference): the lowest point of each quadrant around the centroid in x and z (the four
/// paws), the point of least z (the tip of the tail) and of greatest z (the nose); each with the sample
/// nearest its true place. (extremeLandmarks' farthest-point sampling takes two paws, the middle of the
/// back and the middle of the tail on the cat.)
std::vector<std::pair<long long, long long>> pawLandmarks(
  const Points& source, const Points& truth, const Points& samples);

/// Landmark pairs for the given source ids, each with the sample nearest its true place.
std::vector<std::pair<long long, long long>> landmarkPairs(
  const std::vector<std::size_t>& ids, const Points& truth, const Points& samples);

/// Mean distance |a_i - b_i| over the diagonal of b (the correspondence error against the true places).
double meanPointError(const Points& a, const Points& b);

} // namespace shapes
