// vtkPointMorphFilter, its inputs: the checks of the Input and Target, the Target put in the Input's
// point order (by index or by a correspondence array), and the per-point material arrays.
#include "vtkPointMorphFilter.h"
#include "vtkPointMorphFilterInternals.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdList.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointMorphSelfIntersections.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include "PointMorphArrays.h"
#include "PointMorphMesh.h"
#include "PointMorphPieces.h"
#include "PointMorphProgress.h"

#include "Geometry/Correspondence.h"
#include "MorphPlan.h"
#include "Geometry/Validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

using namespace pointmorph::filters;

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::CheckInputs(vtkPointSet* source, vtkPointSet* target)
{
  if (source && !target && this->GetNumberOfInputConnections(1) == 0)
  {
    vtkPointMorphSay(true,
      "Point Morph needs a Target, the shape to morph the Input into: in the GUI pick it as "
      "Target in the filter's input dialog (Filters > Point Morph with the Input "
      "selected), in Python PointMorph(Input=source, Target=target). The output is empty.");
    return false;
  }
  if (!source || !target)
  {
    vtkPointMorphSay(true,
      "Both inputs must be point sets (vtkPolyData, vtkUnstructuredGrid, ...): "
        << (!source ? "Input" : "Target")
        << " is missing or not a point set. For a multiblock data set apply Merge Blocks and "
           "Extract Surface first. The output is empty.");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
std::string vtkPointMorphFilter::IdArrayName() const
{
  std::string name = this->CorrespondenceArrayName ? this->CorrespondenceArrayName : "";
  return name == ByIndexName ? std::string() : name;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::TargetInSourceOrder(
  vtkPointSet* source, vtkPointSet* target, std::vector<double>& xyz)
{
  const char* stage = "Matching the Target to the Input";
  const std::string idName = this->IdArrayName();
  const auto un = static_cast<std::size_t>(source->GetNumberOfPoints());
  // Global point ids (partitioned readers, D3, RedistributeDataSet) name the points whatever order the
  // pieces were merged in, so with them the correspondence is by global id (issue 12): the Target's
  // correspondence array names the Input's global ids, and without an array, two inputs that both
  // carry GlobalIds pair the points with equal global ids.
  vtkDataArray* sourceGlobal = source->GetPointData()->GetGlobalIds();
  vtkDataArray* targetGlobal = target->GetPointData()->GetGlobalIds();
  vtkDataArray* ids = nullptr;
  std::string name = idName;
  if (idName.empty() && sourceGlobal && targetGlobal)
  {
    ids = targetGlobal;
    name = targetGlobal->GetName() ? targetGlobal->GetName() : "GlobalIds";
  }
  else if (idName.empty())
  {
    pointmorph::Status counts = pointmorph::correspondenceByIndex(un, target->GetNumberOfPoints());
    if (!counts.ok())
    {
      // Core states the counts and the two ways out; the usual ways into it are ParaView's own.
      counts.message += " Usual causes of a count mismatch between two samplings of one surface: "
                        "Generate Surface Normals with Splitting on duplicates the points along sharp "
                        "edges (turn Splitting off, or apply it after Point Morph); ParaView's OBJ reader "
                        "splits vertices per face corner when the OBJ carries per-face normals (f v//vn), "
                        "for example 3301 vertices read as 19794 points. Apply Clean (Merge Points on) to "
                        "such an input before Point Morph; Clean numbers the points in the order its cells "
                        "use them, so two inputs with the same cells, cleaned alike, still correspond by "
                        "index. Two surfaces sampled differently (other counts or orders): put a Point "
                        "Correspondence filter between, PointMorph(Input=src, "
                        "Target=PointCorrespondence(Input=src, Target=tgt)).";
      return this->Succeeded(counts, stage);
    }
    xyz = PointMorphPointsOf(target);
    return true;
  }
  else
  {
    ids = target->GetPointData()->GetArray(idName.c_str());
    if (!ids)
    {
      vtkPointMorphSay(true,
        "CorrespondenceArrayName is '"
          << idName << "' but the Target has no numeric point array of that name (point arrays: "
          << PointArrayNames(this->Internals->LocalTarget ? this->Internals->LocalTarget : target)
          << "). Pick an existing id array or clear the name to correspond by index. The output is empty.");
      return false;
    }
  }
  if (ids->GetNumberOfComponents() != 1)
  {
    vtkPointMorphSay(true,
      "Correspondence array '" << name << "' has " << ids->GetNumberOfComponents()
                               << " components; it must have one (the Input point index of "
                                  "each Target point). The output is empty.");
    return false;
  }
  std::vector<std::size_t> order;
  if (!this->Succeeded(pointmorph::correspondenceByIds(name, ValuesOf(ids), un, order,
                         sourceGlobal ? ValuesOf(sourceGlobal) : std::vector<double>()),
        stage))
  {
    return false;
  }
  xyz.resize(3 * un);
  for (std::size_t i = 0; i < un; ++i)
  {
    target->GetPoint(static_cast<vtkIdType>(order[i]), &xyz[3 * i]);
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkPointMorphFilter::PerPointValues(
  vtkPointSet* source, const char* property, const char* name, std::vector<double>& values)
{
  values.clear();
  const std::string arrayName = name ? name : "";
  if (arrayName.empty() || arrayName == NoArrayName)
  {
    return true;
  }
  vtkDataArray* array = source->GetPointData()->GetArray(arrayName.c_str());
  if (!array)
  {
    vtkPointMorphSay(true,
      property << " is '" << arrayName
               << "' but the Input has no numeric point array of that name (point arrays: "
               << PointArrayNames(this->Internals->LocalSource ? this->Internals->LocalSource : source)
               << "). Pick an existing array or choose (none) for a uniform material. The output is "
                  "empty.");
    return false;
  }
  if (array->GetNumberOfComponents() != 1)
  {
    vtkPointMorphSay(true,
      property << " '" << arrayName << "' has " << array->GetNumberOfComponents()
               << " components; it must have one (a value per Input point). The output is empty.");
    return false;
  }
  values = ValuesOf(array);
  return true;
}
