#include "PointMorphArrays.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationDoubleVectorKey.h"
#include "vtkInformationInformationVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"

#include "Numerics/Parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace pointmorph
{
namespace filters
{
namespace
{
/// The Core buffers VTK arrays hold without a copy, keyed by their data pointer. A VTK free function
/// receives only that pointer, so the vector it belongs to is found here. Never destroyed: arrays may be
/// released after static destruction began (at exit).
struct HandedBuffers
{
  std::mutex Mutex;
  std::unordered_map<void*, std::vector<double>> Buffers;
};

HandedBuffers& Handed()
{
  static HandedBuffers* handed = new HandedBuffers;
  return *handed;
}

void ReleaseHandedBuffer(void* data)
{
  HandedBuffers& handed = Handed();
  std::vector<double> released; // freed outside the lock
  {
    std::lock_guard<std::mutex> lock(handed.Mutex);
    auto it = handed.Buffers.find(data);
    if (it != handed.Buffers.end())
    {
      released = std::move(it->second);
      handed.Buffers.erase(it);
    }
  }
}
} // namespace

std::vector<double> ValuesOf(vtkDataArray* array)
{
  std::vector<double> values(static_cast<std::size_t>(array->GetNumberOfTuples()));
  for (std::size_t j = 0; j < values.size(); ++j)
  {
    values[j] = array->GetComponent(static_cast<vtkIdType>(j), 0);
  }
  return values;
}

std::string PointArrayNames(vtkPointSet* data)
{
  std::ostringstream names;
  vtkPointData* pd = data->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    const char* name = pd->GetArrayName(a);
    names << (a ? ", " : "") << (name ? name : "(unnamed)");
  }
  return names.str().empty() ? std::string("none") : names.str();
}

vtkSmartPointer<vtkDoubleArray> MoveToArray(const char* name, int components, std::vector<double>&& values)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  if (values.empty())
  {
    return array;
  }
  double* data = values.data();
  const auto size = static_cast<vtkIdType>(values.size());
  {
    HandedBuffers& handed = Handed();
    std::lock_guard<std::mutex> lock(handed.Mutex);
    handed.Buffers.emplace(data, std::move(values)); // a moved vector keeps its buffer
  }
  array->SetArray(data, size, 0, vtkAbstractArray::VTK_DATA_ARRAY_USER_DEFINED);
  array->SetArrayFreeFunction(&ReleaseHandedBuffer);
  return array;
}

double LogFloor(const double range[2])
{
  return range[1] > 0.0 ? 1e-6 * range[1] : std::numeric_limits<double>::min();
}

double FlooredLog10(double e, double floor)
{
  constexpr double Log10OfE = 0.43429448190325182765;
  return std::log(std::max(e, floor)) * Log10OfE;
}

vtkSmartPointer<vtkDoubleArray> LogArray(
  const char* name, const std::vector<double>& values, double floor, double extremes[2])
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  double* logs = array->GetPointer(0);
  // Over Core's threads, each range with its own extremes (minimum and maximum do not depend on the
  // order): the logarithms were a fifth of a new 12000-point frame.
  const int workers = std::max(1, std::min(pointmorph::threadCount(), int(values.size() / 4096)));
  std::vector<double> lows(std::size_t(workers), std::numeric_limits<double>::infinity());
  std::vector<double> highs(std::size_t(workers), -std::numeric_limits<double>::infinity());
  pointmorph::parallelWorkers(workers, [&](int w, int count) {
    const std::size_t b = values.size() * std::size_t(w) / std::size_t(count);
    const std::size_t e = values.size() * std::size_t(w + 1) / std::size_t(count);
    double lo = lows[std::size_t(w)], hi = highs[std::size_t(w)];
    for (std::size_t i = b; i < e; ++i)
    {
      const double v = values[i];
      logs[i] = FlooredLog10(v, floor);
      if (std::isfinite(v))
      {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    lows[std::size_t(w)] = lo;
    highs[std::size_t(w)] = hi;
  });
  extremes[0] = *std::min_element(lows.begin(), lows.end());
  extremes[1] = *std::max_element(highs.begin(), highs.end());
  return array;
}

void ReportPathRange(vtkDoubleArray* array, double lo, double hi, const double* extremes)
{
  if (array->GetNumberOfComponents() != 1 || !(lo <= hi))
  {
    return; // a single range is only meaningful for one component; a NaN range is not reported
  }
  double range[2] = { lo, hi };
  if (extremes)
  {
    if (extremes[0] <= extremes[1])
    {
      range[0] = std::min(range[0], extremes[0]);
      range[1] = std::max(range[1], extremes[1]);
    }
  }
  else
  {
    const vtkIdType n = array->GetNumberOfTuples();
    const double* values = array->GetPointer(0); // no virtual call per value
    for (vtkIdType i = 0; i < n; ++i)
    {
      const double v = values[i];
      if (std::isfinite(v))
      {
        range[0] = std::min(range[0], v);
        range[1] = std::max(range[1], v);
      }
    }
  }
  vtkInformation* info = array->GetInformation();
  for (vtkInformationInformationVectorKey* key :
    { vtkDataArray::PER_COMPONENT(), vtkDataArray::PER_FINITE_COMPONENT() })
  {
    vtkNew<vtkInformationVector> perComponent;
    perComponent->SetNumberOfInformationObjects(1);
    perComponent->GetInformationObject(0)->Set(vtkDataArray::COMPONENT_RANGE(), range, 2);
    info->Set(key, perComponent);
  }
}

void AddFieldRange(vtkFieldData* fd, const char* name, double lo, double hi)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(2);
  array->SetNumberOfTuples(1);
  array->SetTypedComponent(0, 0, lo);
  array->SetTypedComponent(0, 1, hi);
  fd->AddArray(array);
}

void AddFieldValue(vtkFieldData* fd, const char* name, double value)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(1);
  array->SetValue(0, value);
  fd->AddArray(array);
}
} // namespace filters
} // namespace pointmorph
