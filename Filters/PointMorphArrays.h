// Core's plain arrays as VTK arrays and back, and the field-data values of a frame: the conversions
// vtkPointMorphFilter makes on every frame. Private to PointMorph::Filters.
#pragma once

#include "vtkDoubleArray.h"
#include "vtkSmartPointer.h"

#include <string>
#include <vector>

class vtkDataArray;
class vtkFieldData;
class vtkPointSet;

namespace pointmorph
{
namespace filters
{
/// The first component of every tuple, as doubles (exact for ids up to 2^53).
std::vector<double> ValuesOf(vtkDataArray* array);

/// The names of a data set's point arrays, for messages: "a, b, c", or "none".
std::string PointArrayNames(vtkPointSet* data);

/// A double array that takes over values without copying them (a frame's arrays are each used once):
/// the vector is kept, keyed by its data pointer, until VTK frees the array.
vtkSmartPointer<vtkDoubleArray> MoveToArray(const char* name, int components, std::vector<double>&& values);

/// The log-scaled energies' floor: six decades below the top of the path's range (the 99th percentile),
/// so the log colours span the whole path's pattern and the zeros (t = 0, degenerate points) sit at the
/// bottom. A path without energy (rigid) has no top: its floor is the smallest normal double.
double LogFloor(const double range[2]);

/// log10(max(e, floor)), as the log arrays compute it: ln / ln 10, half the time of glibc's log10 (3.0
/// against 5.9 ns), within an ulp or two of it.
double FlooredLog10(double e, double floor);

/// FlooredLog10 of each value; extremes set to the values' finite minimum and maximum (+inf and -inf
/// when none is finite), for ReportPathRange.
vtkSmartPointer<vtkDoubleArray> LogArray(
  const char* name, const std::vector<double>& values, double floor, double extremes[2]);

/// Makes a one-component array report the path's range [lo, hi] as its range (vtkDataArray::GetRange
/// and GetFiniteRange, so ParaView's colour maps, Information panel and range domains), widened to the
/// array's own extremes where they lie outside. ParaView rescales a colour map to the range it is told
/// at Apply, which is t = 0, where every energy is 0: with the path's range the colours hold over the
/// whole morph without any step by the user. It seeds the cache VTK keeps for GetRange (the
/// per-component range keys of the array's information); a later Modified() of the array clears it.
/// extremes: the array's own finite minimum and maximum when the caller has them (else they are found).
void ReportPathRange(vtkDoubleArray* array, double lo, double hi, const double* extremes = nullptr);

/// A field array of one tuple of two components (a range).
void AddFieldRange(vtkFieldData* fd, const char* name, double lo, double hi);

/// A field array of one value.
void AddFieldValue(vtkFieldData* fd, const char* name, double value);
} // namespace filters
} // namespace pointmorph
