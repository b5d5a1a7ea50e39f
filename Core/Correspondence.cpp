#include "Correspondence.h"

#include <cmath>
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

Status correspondenceByIds(const std::string& arrayName, const std::vector<double>& ids,
  std::size_t sourceCount, std::vector<std::size_t>& order)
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
  constexpr std::size_t None = ~std::size_t(0);
  std::vector<std::size_t> owner(n, None);
  for (std::size_t j = 0; j < ids.size(); ++j)
  {
    const double v = ids[j];
    // Written so that NaN fails too.
    if (!(std::isfinite(v) && v == std::floor(v) && v >= 0.0 && v < static_cast<double>(n)))
    {
      std::ostringstream m;
      m << "Correspondence array '" << arrayName << "': Target point " << j << " has id " << v
        << ", which is not an Input point index in [0, " << static_cast<long long>(n) - 1
        << "]. Ids must be a permutation of 0 .. n-1.";
      return Status::invalid(m.str());
    }
    const auto i = static_cast<std::size_t>(v);
    if (owner[i] != None)
    {
      std::ostringstream m;
      m << "Correspondence array '" << arrayName << "': id " << i << " is repeated (Target points "
        << owner[i] << " and " << j << "); each Input point must correspond to exactly one Target point.";
      return Status::invalid(m.str());
    }
    owner[i] = j;
  }
  // n ids, none repeated, all in [0, n): every source point has its target point.
  order = std::move(owner);
  return Status::success();
}

} // namespace pointmorph
