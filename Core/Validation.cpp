#include "Validation.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <string>

namespace pointmorph
{

namespace
{
// The plan multiplies areas (L^2) by stiffnesses (beta ~ h^3 ~ L^3): at a size L of 1e-70 or 1e70 that
// underflows (bending silently lost: endpoint error 0.12) or overflows (a misleading "no positive
// diagonal"). 1e-60 .. 1e60 was measured to work; accept 1e-30 .. 1e30.
constexpr double MaxCoordinate = 1e30;
constexpr double MinExtent = 1e-30;
// Beyond this ratio of distance from the origin to size, fewer than four significant digits describe the
// shape (the bar test still reaches 5e-5 at 1e12, 1.2e-2 at 1e14).
constexpr double MaxOffsetOverSize = 1e12;

// Stiffnesses only scale the energy (the shapes do not depend on them), but the energy densities
// multiply them by squared strains and areas: E = 1e300 overflowed them to inf on an ok status (fuzz).
bool inStiffnessRange(double v)
{
  return v >= 1e-100 && v <= 1e100;
}

std::string shortNumber(double v)
{
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}
} // namespace

int basisSize(Basis basis)
{
  return basis == Basis::Quadratic ? 6 : 3;
}

Status readPoints(const std::vector<double>& xyz, const char* what, Points& out)
{
  out.clear();
  if (xyz.empty())
  {
    return Status::invalid(
      std::string("the ") + what + " has no points: connect a data set with at least a few dozen points");
  }
  if (xyz.size() % 3 != 0)
  {
    return Status::invalid(
      std::string("the ") + what + " coordinate array length is not a multiple of 3: pass x, y, z per point");
  }
  const std::size_t n = xyz.size() / 3;
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      const double v = xyz[3 * i + c];
      if (!std::isfinite(v))
      {
        out.clear();
        return Status::invalid(std::string("the ") + what + " point " + std::to_string(i) +
          " has a non-finite coordinate (NaN or Inf): remove or repair such points first");
      }
      if (std::abs(v) > MaxCoordinate)
      {
        out.clear();
        return Status::invalid(std::string("the ") + what + " point " + std::to_string(i) +
          " has a coordinate of " + shortNumber(v) +
          ", beyond 1e30 in magnitude: rescale the data (areas and stiffnesses grow with the "
          "fifth power of the size and overflow double precision)");
      }
      out[i][c] = v;
    }
  }
  return Status::success();
}

Status checkSpansSurface(const Points& points, const char* what)
{
  const std::size_t n = points.size();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points)
  {
    mean += p;
  }
  mean /= double(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points)
  {
    cov += (p - mean) * (p - mean).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d ev = eig.eigenvalues().cwiseMax(0.0);
  if (n < 3 || ev(2) <= 0.0)
  {
    return Status::invalid(std::string("the ") + what +
      " is a single point (all points coincide): a surface needs points spread over an area");
  }
  if (ev(1) < 1e-12 * ev(2))
  {
    return Status::invalid(std::string("all points of the ") + what +
      " lie on a line: a thin shell needs a two-dimensional surface; sample the surface, not a curve");
  }
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const auto& p : points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - lo).norm();
  const double offset = lo.cwiseAbs().cwiseMax(hi.cwiseAbs()).norm();
  if (extent < MinExtent)
  {
    return Status::invalid(std::string("the ") + what + " is " + shortNumber(extent) +
      " across, below 1e-30: rescale the data (areas times stiffnesses underflow double precision)");
  }
  if (offset > MaxOffsetOverSize * extent)
  {
    return Status::invalid(std::string("the ") + what +
      " lies more than 1e12 times its own size from the origin: too few significant digits describe its "
      "shape; translate it near the origin first");
  }
  return Status::success();
}

Status checkGeometryOptions(const GeometryOptions& options, std::size_t numberOfPoints)
{
  const int minimum = basisSize(options.basis);
  if (options.neighborhoodSize < minimum)
  {
    return Status::invalid("NeighborhoodSize " + std::to_string(options.neighborhoodSize) +
      " is smaller than the " + std::to_string(minimum) +
      " points the MLS basis needs: use 20-30 (24 is the default)");
  }
  if (options.neighborhoodSize > 256)
  {
    return Status::invalid("NeighborhoodSize " + std::to_string(options.neighborhoodSize) +
      " is above the supported 256: use 20-30 (24 is the default)");
  }
  if (numberOfPoints < std::size_t(options.neighborhoodSize) + 1)
  {
    return Status::invalid("the source has " + std::to_string(numberOfPoints) +
      " points, fewer than NeighborhoodSize + 1 = " + std::to_string(options.neighborhoodSize + 1) +
      ": lower NeighborhoodSize or sample the surface more densely");
  }
  if (options.numberOfNodes != 0 && options.numberOfNodes < std::size_t(options.neighborhoodSize) + 1)
  {
    return Status::invalid("NumberOfNodes " + std::to_string(options.numberOfNodes) +
      " is smaller than NeighborhoodSize + 1: use 0 (automatic) or at least " +
      std::to_string(options.neighborhoodSize + 1));
  }
  if (!(options.conditionLimit > 1.0))
  {
    return Status::invalid("the condition limit must be larger than 1 (1e6 is the default)");
  }
  if (!options.areas.empty())
  {
    if (options.areas.size() != numberOfPoints)
    {
      return Status::invalid("the area array has " + std::to_string(options.areas.size()) + " values for " +
        std::to_string(numberOfPoints) + " points: give one area per point or none");
    }
    for (double a : options.areas)
    {
      if (!std::isfinite(a) || a < 0.0)
      {
        return Status::invalid("an area weight is negative or not finite: areas must be >= 0");
      }
    }
  }
  return Status::success();
}

namespace
{
Status checkPerPoint(const std::vector<double>& values, std::size_t n, const char* name)
{
  if (values.empty())
  {
    return Status::success();
  }
  if (values.size() != n)
  {
    return Status::invalid(std::string("the per-point ") + name + " array has " +
      std::to_string(values.size()) + " values for " + std::to_string(n) +
      " points: give one value per point or none");
  }
  for (double v : values)
  {
    if (!std::isfinite(v) || v <= 0.0 || v > 1e30)
    {
      return Status::invalid(
        std::string("a per-point ") + name + " is <= 0, above 1e30 or not finite: values must be positive");
    }
  }
  return Status::success();
}
} // namespace

Status checkSolverOptions(const SolverOptions& options, std::size_t numberOfPoints)
{
  const Material& m = options.material;
  if (m.direct)
  {
    if (!inStiffnessRange(m.alpha) || !inStiffnessRange(m.beta))
    {
      return Status::invalid(
        "alpha and beta must be positive and finite, within 1e-100 .. 1e100 (membrane and "
        "bending stiffness)");
    }
  }
  else
  {
    if (!inStiffnessRange(m.youngsModulus))
    {
      return Status::invalid(
        "YoungsModulus must be > 0, within 1e-100 .. 1e100 (it only scales the energy; 1 is "
        "fine)");
    }
    if (!(m.poissonRatio > -1.0 && m.poissonRatio < 0.5))
    {
      return Status::invalid("PoissonRatio must lie in (-1, 0.5): 0.3 is typical, 0 gives the paper's norm");
    }
    if (!(m.thickness >= 0.0) || !(m.thickness <= 1e30))
    {
      return Status::invalid(
        "Thickness must be >= 0 and at most 1e30 (0 = automatic: 1% of the bounding-box diagonal)");
    }
  }
  if (Status s = checkPerPoint(m.youngsModulusScale, numberOfPoints, "Young's modulus scale"); !s)
  {
    return s;
  }
  if (Status s = checkPerPoint(m.thicknessPerPoint, numberOfPoints, "thickness"); !s)
  {
    return s;
  }
  if (options.incrementalSteps < 1 || options.incrementalSteps > 1000)
  {
    return Status::invalid("IncrementalSteps must be between 1 and 1000 (10 is the default)");
  }
  if (options.iterationsPerStep < 1 || options.iterationsPerStep > 50)
  {
    return Status::invalid("IterationsPerStep must be between 1 and 50 (2 is the default)");
  }
  if (options.finalIterations < 0 || options.finalIterations > 50)
  {
    return Status::invalid("final iterations must be between 0 and 50 (1 is the default)");
  }
  if (options.frameIterations < 0 || options.frameIterations > 50)
  {
    return Status::invalid(
      "frame iterations must be between 0 and 50 (0, the default, interpolates the cached path)");
  }
  if (!options.anchors.empty() && options.anchors.size() != numberOfPoints)
  {
    return Status::invalid("the anchor mask has " + std::to_string(options.anchors.size()) + " values for " +
      std::to_string(numberOfPoints) + " points: give one per point or none");
  }
  if (!options.anchors.empty())
  {
    std::size_t count = 0;
    for (unsigned char a : options.anchors)
    {
      count += a ? 1 : 0;
    }
    if (count < 3)
    {
      return Status::invalid(
        "the anchor region has fewer than 3 points: mark at least 3 non-collinear points or none");
    }
  }
  return Status::success();
}

} // namespace pointmorph
