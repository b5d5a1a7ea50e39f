#include "Geometry/Correspondence.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <sstream>

namespace pointmorph
{

Status correspondenceByIndex(std::size_t sourceCount, std::size_t targetCount)
{
  if (sourceCount == targetCount)
  {
    return Status::success();
  }
  std::ostringstream m;
  m << "Input has " << sourceCount << " points but Target has " << targetCount
    << ": without a correspondence array, point i of the Target must correspond to point i of the Input. "
       "Give both the same sampling, or set CorrespondenceArrayName to a Target point array holding the "
       "Input index of each Target point.";
  return Status::invalid(m.str());
}

namespace
{

bool isIndexLike(double v)
{
  // Written so that NaN fails too.
  return std::isfinite(v) && v == std::floor(v);
}

/// Source global id -> source index, sorted for lookup; the Status names a bad or repeated global id.
Status globalIdIndex(const std::vector<double>& globalIds, std::vector<std::pair<double, std::size_t>>& index)
{
  index.resize(globalIds.size());
  for (std::size_t i = 0; i < globalIds.size(); ++i)
  {
    if (!isIndexLike(globalIds[i]))
    {
      std::ostringstream m;
      m << "The Input's GlobalIds give point " << i << " the id " << globalIds[i]
        << ", which is not an integer; global point ids must be finite integers.";
      return Status::invalid(m.str());
    }
    index[i] = { globalIds[i], i };
  }
  std::sort(index.begin(), index.end());
  const auto twin = std::adjacent_find(
    index.begin(), index.end(), [](const auto& a, const auto& b) { return a.first == b.first; });
  if (twin != index.end())
  {
    std::ostringstream m;
    m << "The Input's GlobalIds repeat id " << static_cast<long long>(twin->first) << " (points "
      << twin->second << " and " << (twin + 1)->second
      << "): a point duplicated where two pieces meet. Apply Clean (Merge Points on) to the Input, so "
         "that every point of the surface is there once.";
    return Status::invalid(m.str());
  }
  return Status::success();
}

} // namespace

Status correspondenceByIds(const std::string& arrayName, const std::vector<double>& ids,
  std::size_t sourceCount, std::vector<std::size_t>& order, const std::vector<double>& sourceGlobalIds)
{
  order.clear();
  const std::size_t n = sourceCount;
  if (ids.size() != n)
  {
    std::ostringstream m;
    m << "Input has " << n << " points but Target has " << ids.size()
      << ": with a correspondence array every Input point needs exactly one Target point. Resample so the "
         "counts agree.";
    return Status::invalid(m.str());
  }
  const bool global = !sourceGlobalIds.empty();
  std::vector<std::pair<double, std::size_t>> byGlobalId;
  if (global)
  {
    if (sourceGlobalIds.size() != n)
    {
      return Status::invalid("The Input's GlobalIds array has a different length than the Input's points.");
    }
    const Status s = globalIdIndex(sourceGlobalIds, byGlobalId);
    if (!s.ok())
    {
      return s;
    }
  }
  constexpr std::size_t None = ~std::size_t(0);
  // The source index an id names, or None.
  const auto sourceIndex = [&](double v) -> std::size_t {
    if (!isIndexLike(v))
    {
      return None;
    }
    if (!global)
    {
      return v >= 0.0 && v < static_cast<double>(n) ? static_cast<std::size_t>(v) : None;
    }
    const auto at = std::lower_bound(byGlobalId.begin(), byGlobalId.end(), std::make_pair(v, std::size_t(0)));
    return at != byGlobalId.end() && at->first == v ? at->second : None;
  };
  std::vector<std::size_t> owner(n, None);
  for (std::size_t j = 0; j < ids.size(); ++j)
  {
    const double v = ids[j];
    const std::size_t i = sourceIndex(v);
    if (i == None)
    {
      std::ostringstream m;
      m << "Correspondence array '" << arrayName << "': Target point " << j << " has id " << v;
      if (global)
      {
        m << ", which is not a global id of the Input. The Input carries GlobalIds, so the ids name "
             "Input points by their global id, not by their index.";
      }
      else
      {
        m << ", which is not an Input point index in [0, " << static_cast<long long>(n) - 1
          << "]. Ids must be a permutation of 0 .. n-1.";
      }
      return Status::invalid(m.str());
    }
    if (owner[i] != None)
    {
      std::ostringstream m;
      m << "Correspondence array '" << arrayName << "': id " << static_cast<long long>(v)
        << " is repeated (Target points " << owner[i] << " and " << j
        << "); each Input point must correspond to exactly one Target point.";
      return Status::invalid(m.str());
    }
    owner[i] = j;
  }
  // n ids, none repeated, each naming a source point: every source point has its target point.
  order = std::move(owner);
  return Status::success();
}

} // namespace pointmorph
