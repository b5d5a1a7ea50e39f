#include "vtkPointCorrespondenceFilter.h"

#include "vtkAlgorithmOutput.h"
#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include "Registration.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkPointCorrespondenceFilter);

namespace
{
std::vector<double> PointsOf(vtkPointSet* data)
{
  const vtkIdType n = data->GetNumberOfPoints();
  std::vector<double> xyz(3 * static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    data->GetPoint(i, &xyz[3 * static_cast<std::size_t>(i)]);
  }
  return xyz;
}

/// The data set's point normals if it has them, else the area-weighted normals of its polygons and
/// strips (a vtkPolyData), else none (Core then estimates unoriented normals).
std::vector<double> NormalsOf(vtkPointSet* data, const std::vector<double>& xyz)
{
  const std::size_t n = xyz.size() / 3;
  vtkDataArray* given = data->GetPointData()->GetNormals();
  if (given && given->GetNumberOfComponents() == 3 &&
    static_cast<std::size_t>(given->GetNumberOfTuples()) == n)
  {
    std::vector<double> normals(3 * n);
    for (std::size_t i = 0; i < n; ++i)
    {
      given->GetTuple(static_cast<vtkIdType>(i), &normals[3 * i]);
    }
    return normals;
  }
  vtkPolyData* poly = vtkPolyData::SafeDownCast(data);
  if (!poly)
  {
    return {};
  }
  std::vector<double> normals(3 * n, 0.0);
  bool any = false;
  auto add = [&](vtkIdType a, vtkIdType b, vtkIdType c, bool flip) {
    if (a < 0 || b < 0 || c < 0 || static_cast<std::size_t>(std::max({ a, b, c })) >= n)
    {
      return;
    }
    const double* pa = &xyz[3 * a];
    const double* pb = &xyz[3 * b];
    const double* pc = &xyz[3 * c];
    const double u[3] = { pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2] };
    const double v[3] = { pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2] };
    const double s = flip ? -1.0 : 1.0;
    const double w[3] = { s * (u[1] * v[2] - u[2] * v[1]), s * (u[2] * v[0] - u[0] * v[2]),
      s * (u[0] * v[1] - u[1] * v[0]) };
    for (const vtkIdType p : { a, b, c })
    {
      for (int k = 0; k < 3; ++k)
      {
        normals[3 * p + k] += w[k];
      }
    }
    any = true;
  };
  vtkIdType npts;
  const vtkIdType* pts;
  vtkCellArray* polys = poly->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    for (vtkIdType k = 1; k + 1 < npts; ++k)
    {
      add(pts[0], pts[k], pts[k + 1], false);
    }
  }
  vtkCellArray* strips = poly->GetStrips();
  for (strips->InitTraversal(); strips->GetNextCell(npts, pts);)
  {
    for (vtkIdType k = 0; k + 2 < npts; ++k)
    {
      add(pts[k], pts[k + 1], pts[k + 2], k % 2 == 1);
    }
  }
  if (!any)
  {
    return {};
  }
  // A point no triangle touches gets no normal: then none at all (all or nothing is what Core takes).
  for (std::size_t i = 0; i < n; ++i)
  {
    if (normals[3 * i] == 0.0 && normals[3 * i + 1] == 0.0 && normals[3 * i + 2] == 0.0)
    {
      return {};
    }
  }
  return normals;
}

void AddField(vtkPolyData* output, const char* name, double value)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(value);
  output->GetFieldData()->AddArray(a);
}
} // namespace

//------------------------------------------------------------------------------
vtkPointCorrespondenceFilter::vtkPointCorrespondenceFilter()
{
  this->SetNumberOfInputPorts(2);
}

vtkPointCorrespondenceFilter::~vtkPointCorrespondenceFilter() = default;

//------------------------------------------------------------------------------
void vtkPointCorrespondenceFilter::SetTargetConnection(vtkAlgorithmOutput* output)
{
  this->SetInputConnection(1, output);
}

void vtkPointCorrespondenceFilter::SetTargetData(vtkDataObject* target)
{
  this->SetInputData(1, target);
}

void vtkPointCorrespondenceFilter::AddLandmarkPair(int sourceId, int targetId)
{
  this->Landmarks.push_back(sourceId);
  this->Landmarks.push_back(targetId);
  this->Modified();
}

void vtkPointCorrespondenceFilter::RemoveAllLandmarkPairs()
{
  if (!this->Landmarks.empty())
  {
    this->Landmarks.clear();
    this->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkPointCorrespondenceFilter::FillInputPortInformation(int port, vtkInformation* info)
{
  if (port == 0 || port == 1)
  {
    info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
    return 1;
  }
  return 0;
}

//------------------------------------------------------------------------------
int vtkPointCorrespondenceFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Errors are reported with vtkErrorMacro and leave the output empty; RequestData returns 1 so that
  // the executive adds no second, less helpful error.
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPointSet* source = vtkPointSet::GetData(inputVector[0], 0);
  vtkPointSet* target = vtkPointSet::GetData(inputVector[1], 0);
  if (!output)
  {
    vtkErrorMacro("The output is not a vtkPolyData.");
    return 1;
  }
  output->Initialize();
  if (!source || !target)
  {
    vtkErrorMacro("Both inputs must be point sets (vtkPolyData, vtkUnstructuredGrid, ...): "
      << (!source ? "Input" : "Target")
      << " is missing or not a point set. For a multiblock data set apply Merge Blocks and Extract "
         "Surface first. The output is empty.");
    return 1;
  }
  if (this->NumberOfNodes < 0)
  {
    vtkErrorMacro("NumberOfNodes is " << this->NumberOfNodes
                                      << ": give 0 (automatic) or a positive count. The output is empty.");
    return 1;
  }
  if (!(this->CoverageRadius > 0.0 && this->CoverageRadius <= 1.0))
  {
    vtkErrorMacro("CoverageRadius is "
      << this->CoverageRadius
      << ": give a fraction of the Target's diagonal in (0, 1]. The output is empty.");
    return 1;
  }
  const std::vector<double> sourceXyz = PointsOf(source), targetXyz = PointsOf(target);
  pointmorph::RegistrationOptions options;
  options.numberOfNodes = static_cast<std::size_t>(this->NumberOfNodes);
  options.coverageRadius = this->CoverageRadius;
  options.scaleFromArea = this->ScaleFromArea;
  for (std::size_t k = 0; k + 1 < this->Landmarks.size(); k += 2)
  {
    options.landmarks.emplace_back(this->Landmarks[k], this->Landmarks[k + 1]);
  }
  pointmorph::RegistrationResult result;
  const pointmorph::Status status = pointmorph::registerSurfaces(sourceXyz, NormalsOf(source, sourceXyz),
    targetXyz, NormalsOf(target, targetXyz), options, result, [this](double fraction, const char* stage) {
      this->SetProgressText(stage);
      this->UpdateProgress(fraction);
      return !this->GetAbortExecute();
    });
  this->SetProgressText(nullptr);
  if (status.code == pointmorph::Status::Code::Cancelled)
  {
    vtkWarningMacro("Point correspondence cancelled; the output is empty.");
    return 1;
  }
  if (!status)
  {
    const bool sentence = !status.message.empty() && status.message.back() == '.';
    vtkErrorMacro(
      "Point correspondence failed: " << status.message << (sentence ? "" : ".") << " The output is empty.");
    return 1;
  }

  const vtkIdType n = source->GetNumberOfPoints();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->SetPoint(i, &result.positions[3 * static_cast<std::size_t>(i)]);
  }
  output->SetPoints(points);
  if (vtkPolyData* poly = vtkPolyData::SafeDownCast(source))
  {
    // The Input's cells, shared (not copied): the output is the Input's mesh moved onto the Target.
    output->SetVerts(poly->GetVerts());
    output->SetLines(poly->GetLines());
    output->SetPolys(poly->GetPolys());
    output->SetStrips(poly->GetStrips());
  }
  if (output->GetNumberOfCells() == 0)
  {
    vtkNew<vtkCellArray> verts;
    verts->AllocateExact(n, n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      verts->InsertNextCell(1, &i);
    }
    output->SetVerts(verts);
  }
  vtkNew<vtkDoubleArray> distance;
  distance->SetName("TargetDistance");
  distance->SetNumberOfTuples(n);
  vtkNew<vtkIdTypeArray> nearest;
  nearest->SetName("NearestTargetId");
  nearest->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    distance->SetValue(i, result.targetDistance[static_cast<std::size_t>(i)]);
    nearest->SetValue(i, static_cast<vtkIdType>(result.nearestTargetId[static_cast<std::size_t>(i)]));
  }
  output->GetPointData()->AddArray(distance);
  output->GetPointData()->AddArray(nearest);
  AddField(output, "MeanResidual", result.meanResidual);
  AddField(output, "TargetCoverage", result.targetCoverage);
  AddField(output, "MeanTargetToOutput", result.meanTargetToOutput);
  if (result.targetCoverage < 0.95)
  {
    vtkWarningMacro("Only " << 100.0 * result.targetCoverage << "% of the Target's points lie within "
                            << this->CoverageRadius
                            << " of its diagonal from the output: a region of the Target was not reached, "
                               "the registration failed there. Give LandmarkPairs in that region.");
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkPointCorrespondenceFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfNodes: " << this->NumberOfNodes << "\n";
  os << indent << "CoverageRadius: " << this->CoverageRadius << "\n";
  os << indent << "ScaleFromArea: " << this->ScaleFromArea << "\n";
  os << indent << "LandmarkPairs: " << this->GetNumberOfLandmarkPairs() << "\n";
}
