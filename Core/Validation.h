// PointMorph Core: input validation with messages that name the problem and the fix.
#pragma once

#include "MorphOptions.h"
#include "Status.h"

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pointmorph
{

using Points = std::vector<Eigen::Vector3d>;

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
