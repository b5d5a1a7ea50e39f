#include "Geometry/Validation.h"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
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

namespace
{
constexpr double Infinity = std::numeric_limits<double>::infinity();

/// %.6g without the exponent's sign and leading zeros ("1e100", "1e-6"), as the XML writes numbers.
std::string numberText(double v)
{
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  std::string text = buffer;
  const std::size_t e = text.find('e');
  if (e != std::string::npos)
  {
    std::string mantissa = text.substr(0, e), exponent = text.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent.erase(0, exponent.find_first_not_of("+-0"));
    text = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return text;
}
} // namespace

// Why each rule is what it is:
// - NumberOfFrames (filter only) [2, 1001]: the two ends at least; beyond 1001 reported steps the list
//   only grows (any t in [0, 1] can be requested anyway).
// - Method, Basis: the enumerations' values.
// - NumberOfNodes [0, inf): 0 = automatic; more nodes than points means all points. The rule against
//   NeighborhoodSize (>= K + 1) depends on K and stays in checkGeometryOptions.
// - NeighborhoodSize [3, 256]: 3 is the smallest basis (linear); the basis-dependent minimum (6 for the
//   quadratic basis) is checked in checkGeometryOptions. Above 256 the K^2 stiffness blocks per surfel
//   cost more memory than any gain in smoothness.
// - YoungsModulus [1e-100, 1e100]: it only scales the energies; beyond these the energy densities
//   overflow (fuzz: E = 1e300 gave inf on an ok status).
// - PoissonRatio (-1, 0.5): the range of an isotropic material with positive bulk and shear moduli;
//   at -1 the stiffness E h / (1 - nu^2) is infinite. Negative values (auxetic materials) are allowed.
// - Thickness [0, 1e30]: 0 = automatic; 1e30 is the largest coordinate readPoints accepts.
// - IncrementalSteps [1, 1000], IterationsPerStep [1, 50], final and frame iterations [0, 50]: beyond
//   these the run time grows with no measured gain (5 steps of 2 iterations land at round-off).
// - FrameCacheBudget [0, 1e6] MiB: 0 = no frame cache; a terabyte is beyond any machine this runs on.
// - Tolerance (0, 0.1] of the diagonal (SolverOptions::tolerance, used by the automatic model,
//   NumberOfNodes = 0): a distance of 0 cannot be met by any discretisation; above a tenth of the
//   shape's size an in-between frame would carry no shape information. Core's SolverOptions::tolerance
//   = 0 keeps the fixed continuation (the rule applies to any other value).
const std::vector<ParameterRule>& parameterRules()
{
  static const std::vector<ParameterRule> rules = {
    { "NumberOfFrames", 2, 1001, false, false, true, "101 is the default; any t in [0, 1] can be shown" },
    { "Method", 0, 1, false, false, true, "use 0 (Physical) or 1 (Linear)" },
    { "Basis", 0, 1, false, false, true, "use 0 (Quadratic) or 1 (Linear, paper)" },
    { "NumberOfNodes", 0, Infinity, false, false, true, "use 0 (automatic) or a positive count" },
    { "NeighborhoodSize", 3, 256, false, false, true, "use 20-30 (24 is the default)" },
    { "YoungsModulus", 1e-100, 1e100, false, false, false, "it only scales the energy; 1 is fine" },
    { "PoissonRatio", -1, 0.5, true, true, false, "0.3 is typical, 0 gives the paper's norm" },
    { "Thickness", 0, 1e30, false, false, false, "0 = automatic: 1% of the bounding-box diagonal" },
    { "IncrementalSteps", 1, 1000, false, false, true, "5 is the default" },
    { "IterationsPerStep", 1, 50, false, false, true, "2 is the default" },
    { "FrameCacheBudget", 0, 1e6, false, false, false,
      "in MiB; 256 is the default, 0 never keeps the frame cache" },
    { "Tolerance", 0, 0.1, true, false, false,
      "the wanted distance of every frame to the converged path over the diagonal: 1e-3 is the default, "
      "1e-4 .. 1e-2 is typical" },
    { "final iterations", 0, 50, false, false, true, "0 is the default" },
    { "frame iterations", 0, 50, false, false, true, "0 is the default: it interpolates the cached path" },
    { "condition limit", 1, Infinity, true, false, false, "1e6 is the default" },
  };
  return rules;
}

const ParameterRule* findParameterRule(const char* name)
{
  for (const ParameterRule& rule : parameterRules())
  {
    if (name && std::strcmp(rule.name, name) == 0)
    {
      return &rule;
    }
  }
  return nullptr;
}

std::string rangeText(const ParameterRule& rule)
{
  return std::string(rule.minimumExcluded ? "(" : "[") + numberText(rule.minimum) + ", " +
    (rule.maximum == Infinity ? std::string("inf)")
                              : numberText(rule.maximum) + (rule.maximumExcluded ? ")" : "]"));
}

Status checkParameter(const char* name, double value)
{
  const ParameterRule* rule = findParameterRule(name);
  if (!rule)
  {
    return Status::invalid(
      std::string("unknown parameter '") + (name ? name : "(null)") + "' (internal error)");
  }
  // Written so that NaN fails: every comparison with NaN is false.
  const bool aboveMinimum = rule->minimumExcluded ? value > rule->minimum : value >= rule->minimum;
  const bool belowMaximum = rule->maximumExcluded ? value < rule->maximum : value <= rule->maximum;
  const bool integral = !rule->integer || value == std::floor(value);
  if (aboveMinimum && belowMaximum && integral)
  {
    return Status::success();
  }
  return Status::invalid(std::string(rule->name) + " is " + numberText(value) + "; it must be " +
    (rule->integer ? "an integer " : "") + "in " + rangeText(*rule) + ": " + rule->advice);
}

Status checkParameters(const std::vector<std::pair<const char*, double>>& values)
{
  std::string message;
  for (const auto& [name, value] : values)
  {
    if (Status s = checkParameter(name, value); !s)
    {
      message += (message.empty() ? "" : "; ") + s.message;
    }
  }
  return message.empty() ? Status::success() : Status::invalid(message);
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
  // The basis-dependent minimum first: its message says why (the table's minimum is the smallest basis).
  const int minimum = basisSize(options.basis);
  if (options.neighborhoodSize < minimum)
  {
    return Status::invalid("NeighborhoodSize " + std::to_string(options.neighborhoodSize) +
      " is smaller than the " + std::to_string(minimum) +
      " points the MLS basis needs: use 20-30 (24 is the default)");
  }
  if (Status s = checkParameter("NeighborhoodSize", options.neighborhoodSize); !s)
  {
    return s;
  }
  // The area estimate asks for the K + 1 nearest points (the point itself and K neighbours).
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
  if (Status s = checkParameter("condition limit", options.conditionLimit); !s)
  {
    return s;
  }
  if (options.placement == NodePlacement::Need)
  {
    // Core only (nodes by need, experimental): the floor weighs a cluster's size, so it must be
    // positive (0 would leave rigid parts with a single node); the stop is a share of the points.
    if (!(options.needFloor > 0.0) || !std::isfinite(options.needFloor))
    {
      return Status::invalid("the need floor must be a positive number (1 is the default)");
    }
    if (!(options.needStop >= 0.0 && options.needStop <= 1.0))
    {
      return Status::invalid("the need stop must be in [0, 1] (a share of the points; 5e-3 is the default)");
    }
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
  if (options.triangles.size() % 3 != 0)
  {
    return Status::invalid("the triangle list has " + std::to_string(options.triangles.size()) +
      " point ids: give 3 per triangle, or none for a point cloud");
  }
  for (const std::uint32_t v : options.triangles)
  {
    if (v >= numberOfPoints)
    {
      return Status::invalid("a triangle names point " + std::to_string(v) + " of a source of " +
        std::to_string(numberOfPoints) + " points: triangle corners must be source point ids");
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
    for (const auto& [name, value] : { std::pair<const char*, double>{ "YoungsModulus", m.youngsModulus },
           { "PoissonRatio", m.poissonRatio }, { "Thickness", m.thickness } })
    {
      if (Status s = checkParameter(name, value); !s)
      {
        return s;
      }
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
  for (const auto& [name, value] :
    { std::pair<const char*, double>{ "IncrementalSteps", options.incrementalSteps },
      { "IterationsPerStep", options.iterationsPerStep }, { "final iterations", options.finalIterations },
      { "frame iterations", options.frameIterations }, { "FrameCacheBudget", options.frameCacheBudget } })
  {
    if (Status s = checkParameter(name, value); !s)
    {
      return s;
    }
  }
  // 0 = the fixed continuation (Core only); any other value, NaN included, must meet the rule.
  if (options.tolerance != 0.0)
  {
    if (Status s = checkParameter("Tolerance", options.tolerance); !s)
    {
      return s;
    }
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
