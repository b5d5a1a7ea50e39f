// PointMorph Core: which target point corresponds to which source point.
#pragma once

#include "Status.h"

#include <cstddef>
#include <string>
#include <vector>

namespace pointmorph
{

/// By index: target point i corresponds to source point i, so the counts must agree.
Status correspondenceByIndex(std::size_t sourceCount, std::size_t targetCount);

/**
 * By an id array of the target: ids[j] is the source index of target point j (as doubles, the way a
 * VTK array of any type hands them out; arrayName only names it in messages). On success
 * order[i] = j says that target point j corresponds to source point i. The ids must be a permutation
 * of 0 .. sourceCount - 1: the Status names a wrong count, the first id that is not a source index
 * (negative, fractional, not finite, too large) or the first repeated id and the two target points
 * carrying it. order is left empty on error.
 */
Status correspondenceByIds(const std::string& arrayName, const std::vector<double>& ids,
  std::size_t sourceCount, std::vector<std::size_t>& order);

} // namespace pointmorph
