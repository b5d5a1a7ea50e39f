// Synthetic shapes with known answers, a minimal OBJ reader for ../shared/data, and error measures.
// Used by the Core tests and the benchmarks.
#pragma once

#include <Eigen/Core>

#include <array>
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

/// Minimal Wavefront OBJ reader: v lines and the first index of each f token (triangles).
bool readObj(const std::string& path, Mesh& mesh);

/// Unique undirected edges of a triangle list.
Edges edgesOf(const std::vector<std::array<int, 3>>& triangles);

/// Bounding-box diagonal.
double diagonal(const Points& p);

/// RMS distance between a and b after the best rigid alignment of a onto b (Kabsch).
double rmsAfterAlignment(const Points& a, const Points& b);

/// RMS over edges of (|e|_a - |e|_ref) / |e|_ref.
double edgeLengthRms(const Points& a, const Points& ref, const Edges& edges);

/// Mean over edges of | |e|_a - |e|_want | / |e|_want, with |e|_want interpolated (1-t) l0 + t l1.
double edgeLengthDeviation(const Points& a, const Points& p0, const Points& p1, double t, const Edges& edges);

/// Add Gaussian noise of standard deviation sigma (fixed seed).
Points addNoise(const Points& p, double sigma, unsigned seed);

std::string dataPath(const std::string& relative);

} // namespace shapes
