// Core's progress callback as a VTK algorithm's progress and abort. Private to PointMorph::Filters.
#pragma once

#include "vtkAlgorithm.h"

#include "Status.h"

#include <algorithm>

namespace pointmorph
{
namespace filters
{
/// Core's progress mapped into [lo, hi] of the filter's (build 0-0.5, target 0.5-0.6, frame 0.6-1); an
/// abort request cancels Core at its next check. collective: a plan spread over processes, whose stages
/// meet in reductions; one process that stopped alone would leave the others waiting there, so an abort
/// is not taken mid-stage (progress is still reported).
inline pointmorph::ProgressCallback ProgressIn(vtkAlgorithm* self, double lo, double hi, bool collective)
{
  return [self, lo, hi, collective](double fraction, const char* stage) -> bool {
    self->SetProgressText(stage);
    self->UpdateProgress(lo + (hi - lo) * std::min(1.0, std::max(0.0, fraction)));
    return collective || !self->GetAbortExecute();
  };
}
} // namespace filters
} // namespace pointmorph
