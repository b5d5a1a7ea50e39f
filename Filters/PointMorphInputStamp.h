// What identifies a filter input's state cheaply (the object and its modification times), so that the
// filters rebuild only what an input's change invalidates; and the names the XML panels show for "no
// array". Private to PointMorph::Filters.
#pragma once

#include "vtkDataArray.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"

#include <algorithm>
#include <string>

namespace pointmorph
{
namespace filters
{
/// The entry the XML panel shows for "no correspondence array".
const char* const ByIndexName = "(by index)";
/// The entry the XML panel shows for "no per-point material array".
const char* const NoArrayName = "(none)";

/// What identifies an input's state cheaply: the object and its modification times.
struct InputStamp
{
  const void* Object = nullptr;
  vtkMTimeType DataTime = 0;
  vtkMTimeType PointsTime = 0;
  std::string Extra; ///< e.g. the correspondence array name

  bool operator==(const InputStamp& o) const
  {
    return this->Object == o.Object && this->DataTime == o.DataTime && this->PointsTime == o.PointsTime &&
      this->Extra == o.Extra;
  }
};

inline InputStamp StampOf(vtkPointSet* input, const std::string& extra)
{
  InputStamp s;
  s.Object = input;
  s.DataTime = input->GetMTime();
  s.PointsTime = input->GetPoints() ? input->GetPoints()->GetMTime() : 0;
  if (input->GetPoints() && input->GetPoints()->GetData())
  {
    s.PointsTime = std::max(s.PointsTime, input->GetPoints()->GetData()->GetMTime());
  }
  s.Extra = extra;
  return s;
}
} // namespace filters
} // namespace pointmorph
