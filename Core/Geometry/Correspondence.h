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
 * By an id array of the target: ids[j] names the source point that target point j corresponds to (as
 * doubles, the way a VTK array of any type hands them out; arrayName only names it in messages). On
 * success order[i] = j says that target point j corresponds to source point i. The counts must agree
 * and every source point needs exactly one target point: the Status names a wrong count, the first id
 * that names no source point (negative, fractional, not finite, out of range) or the first repeated id
 * and the two target points carrying it. order is left empty on error.
 *
 * Without sourceGlobalIds an id is a source point index (the ids are a permutation of 0 .. n-1). With
 * them (sourceGlobalIds[i] is the global id of source point i: the GlobalIds point attribute that
 * partitioned readers, D3 and RedistributeDataSet give), an id is a source GLOBAL id, so that the ids
 * keep their meaning whatever order the pieces of the source were read and merged in; the global ids
 * must then be integers, finite and distinct.
 */
Status correspondenceByIds(const std::string& arrayName, const std::vector<double>& ids,
  std::size_t sourceCount, std::vector<std::size_t>& order, const std::vector<double>& sourceGlobalIds = {});

} // namespace pointmorph
