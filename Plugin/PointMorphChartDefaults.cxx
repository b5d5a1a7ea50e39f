// The series a ParaView line chart draws by default for Point Morph's field data.
//
// "Plot Global Variables Over Time" on a morph plots every field array: MorphTime (0 to 1), the path's
// energy ranges (two components, drawn as invented _Magnitude series near 9 and 11), EndpointError and
// Solves. Beside them the energy totals, the curves a user plots for, lie flat on zero. ParaView decides
// a series' default visibility by name (vtkSMChartSeriesSelectionDomain's list of patterns, the same
// list that hides Time, Points_ and vtkOriginal*), so the plugin adds the names of the arrays that are
// not totals when it is loaded. They stay in the chart's series list, one tick away.
#include "vtkSMChartSeriesSelectionDomain.h"

namespace
{
struct PointMorphChartDefaults
{
  PointMorphChartDefaults()
  {
    const char* hidden[] = { "^(Log)?(Stretching|Bending)EnergyRange_", "^MorphTime$", "^EndpointError$",
      "^EstimatedError$", "^Solves$", "^SelfIntersections$" };
    for (const char* pattern : hidden)
    {
      vtkSMChartSeriesSelectionDomain::AddSeriesVisibilityDefault(pattern, false);
    }
  }
};
// Constructed when ParaView loads the plugin's library (the GUI, pvpython, pvbatch, pvserver).
const PointMorphChartDefaults chartDefaults;
} // namespace
