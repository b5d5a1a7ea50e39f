// PointMorph Core: input validation with messages that name the problem and the fix.
#pragma once

#include "MorphOptions.h"
#include "Status.h"

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace pointmorph
{

using Points = std::vector<Eigen::Vector3d>;

/**
 * The static range of one user-facing parameter: the one place its rule lives. checkGeometryOptions,
 * checkSolverOptions and the VTK filter check against this table; the IntRangeDomain/DoubleRangeDomain
 * of Plugin/PointMorph.xml carry the same bounds (Testing/Cxx/TestParameterDomains.cpp compares them).
 * Rules that depend on other values (NeighborhoodSize against the basis, the point count against the
 * neighbourhood, NumberOfNodes against NeighborhoodSize) stay in checkGeometryOptions.
 */
struct ParameterRule
{
  const char* name;     ///< the vtkPointMorphFilter / XML property name (a phrase for Core-only ones)
  double minimum;       ///< lower bound (-infinity: none)
  double maximum;       ///< upper bound (+infinity: none)
  bool minimumExcluded; ///< the interval is open at the minimum
  bool maximumExcluded; ///< the interval is open at the maximum
  bool integer;         ///< the value is an integer (IntRangeDomain / EnumerationDomain in the XML)
  const char* advice;   ///< what to use instead, appended to the error message
};

/// Every parameter rule (names unique).
const std::vector<ParameterRule>& parameterRules();

/// The rule of a parameter by name, or nullptr.
const ParameterRule* findParameterRule(const char* name);

/// The rule's interval as the messages and the XML documentation write it, e.g. "[1, 1000]", "(-1, 0.5)".
std::string rangeText(const ParameterRule& rule);

/// value against the rule of name (NaN fails every rule). The message names the parameter, its value,
/// the range and the advice. An unknown name is an error too (a typo must not pass silently).
Status checkParameter(const char* name, double value);

/// Several parameters at once: every one out of range is named, in one message (joined by "; ").
Status checkParameters(const std::vector<std::pair<const char*, double>>& values);

/// Check a 3n array of coordinates (finite, non-empty, length a multiple of 3) and convert it.
Status readPoints(const std::vector<double>& xyz, const char* what, Points& out);

/// The source must span a surface: not a single point, not all on a line, not all coincident.
Status checkSpansSurface(const Points& points, const char* what);

/// Neighbourhood size against the basis, node count against the neighbourhood, areas length.
Status checkGeometryOptions(const GeometryOptions& options, std::size_t numberOfPoints);

/// Material and continuation parameters in range; per-point arrays of the right length.
Status checkSolverOptions(const SolverOptions& options, std::size_t numberOfPoints);

/// Smallest neighbourhood the basis can be fitted with (number of basis functions).
int basisSize(Basis basis);

} // namespace pointmorph
