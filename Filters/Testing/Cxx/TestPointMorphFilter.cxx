// vtkPointMorphFilter through its VTK interface (after VTK's TestPCANormalEstimationModes): the bar
// of DESIGN.md section 5 bent isometrically into a half cylinder.
// - t = 0 is the source and t = 1 the target (bounds within ~10x of what the filter reaches);
// - t = 0.5 is the known answer: an isometric bend with half the target's curvature, a circular arc
//   of angle pi / 2 and length 1 (chord 4 sin(pi / 4) / pi), because the interpolated rest forms of
//   an isometric bend are met exactly by that arc;
// - a new time does not rebuild: no progress in the plan and target stages (0 - 0.6), while a new
//   NeighborhoodSize does;
// - a frame's arrays (handed to VTK without a copy) outlive the next frame and the filter;
// - Method Linear is exactly (1 - t) source + t target;
// - bad input: an error naming the problem, an empty output, the inputs untouched; then it recovers.
#include "vtkPointMorphFilter.h"

#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTestErrorObserver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace
{
const double Pi = 3.14159265358979323846;
const int Nu = 40, Nv = 8; // 320 points on 1.0 x 0.2
int Failures = 0;

void Check(bool condition, const std::string& what)
{
  std::printf("%s %s\n", condition ? "ok  " : "FAIL", what.c_str());
  Failures += condition ? 0 : 1;
}

std::string Format(const char* format, double value)
{
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

/// Bar point (i, j) flat (bend = 0) or bent into a half cylinder of radius 1 / pi (bend = 1).
vtkSmartPointer<vtkPolyData> Bar(bool bent)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  for (int j = 0; j < Nv; ++j)
  {
    for (int i = 0; i < Nu; ++i)
    {
      const double u = double(i) / (Nu - 1), v = 0.2 * j / (Nv - 1);
      const double r = 1.0 / Pi, theta = u / r;
      bent ? points->InsertNextPoint(0.5 - r * std::cos(theta), v, r * std::sin(theta))
           : points->InsertNextPoint(u, v, 0.0);
    }
  }
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  for (int j = 0; j + 1 < Nv; ++j)
  {
    for (int i = 0; i + 1 < Nu; ++i)
    {
      const vtkIdType a = j * Nu + i, b = a + 1, c = a + Nu + 1, d = a + Nu;
      const vtkIdType t1[3] = { a, b, c }, t2[3] = { a, c, d };
      polys->InsertNextCell(3, t1);
      polys->InsertNextCell(3, t2);
    }
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetPolys(polys);
  return pd;
}

std::vector<double> PointsOf(vtkPointSet* data)
{
  std::vector<double> xyz(3 * static_cast<std::size_t>(data->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < data->GetNumberOfPoints(); ++i)
  {
    data->GetPoint(i, &xyz[3 * i]);
  }
  return xyz;
}

double MaxDistance(const std::vector<double>& a, const std::vector<double>& b)
{
  double worst = a.size() == b.size() ? 0.0 : INFINITY;
  for (std::size_t i = 0; i + 2 < a.size() && a.size() == b.size(); i += 3)
  {
    worst = std::max(worst, std::hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  }
  return worst;
}

double Field(vtkDataObject* data, const char* name)
{
  vtkDataArray* array = vtkDataArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name));
  return array ? array->GetTuple1(0) : std::nan("");
}

vtkSmartPointer<vtkPolyData> Frame(vtkPointMorphFilter* filter, double t)
{
  filter->UpdateTimeStep(t);
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(filter->GetOutput());
  return copy;
}
} // namespace

int TestPointMorphFilter()
{
  const auto source = Bar(false), target = Bar(true);
  const std::vector<double> s = PointsOf(source), g = PointsOf(target);
  const double diag = std::sqrt(1.0 + 0.2 * 0.2);
  vtkNew<vtkPointMorphFilter> morph;
  morph->SetInputData(source);
  morph->SetTargetData(target);

  // The ends.
  auto d0 = Frame(morph, 0.0);
  const double err0 = MaxDistance(PointsOf(d0), s);
  Check(d0->GetNumberOfPoints() == Nu * Nv && d0->GetNumberOfPolys() == 2 * (Nu - 1) * (Nv - 1),
    "t = 0: all points and triangles");
  // Not bit-exact: the frame is evaluated through the node approximant and the detail offsets, so t = 0
  // differs from the source by rounding (measured 2.9e-17 on coordinates of size 1).
  Check(err0 < 1e-15 * diag, Format("t = 0 is the source to rounding (max distance %.1e)", err0));
  auto d1 = Frame(morph, 1.0);
  const double err1 = MaxDistance(PointsOf(d1), g) / diag;
  Check(err1 < 5e-14, Format("t = 1 lands on the target (%.1e of the diagonal; measured 5.8e-15)", err1));
  Check(Field(d1, "MorphTime") == 1.0, "MorphTime = 1");

  // The known answer in between: the centre row is an arc of angle pi / 2 and length 1.
  auto dHalf = Frame(morph, 0.5);
  const std::vector<double> p = PointsOf(dHalf);
  const int row = Nv / 2;
  double length = 0.0;
  for (int i = 0; i + 1 < Nu; ++i)
  {
    const double* a = &p[3 * (row * Nu + i)];
    length += std::hypot(a[3] - a[0], a[4] - a[1], a[5] - a[2]);
  }
  const double* first = &p[3 * (row * Nu)];
  const double* last = &p[3 * (row * Nu + Nu - 1)];
  const double chord = std::hypot(last[0] - first[0], last[1] - first[1], last[2] - first[2]);
  const double arcChord = 4.0 * std::sin(Pi / 4) / Pi;
  // The polygon of 40 points on an arc of length 1 is shorter than the arc by ~ L theta^2 / (24 n^2).
  const double polygon = 2.0 * (Nu - 1) * (2.0 / Pi) * std::sin(Pi / 4 / (Nu - 1));
  std::printf("     t = 0.5: chord %.6f (arc %.6f), centre line %.6f (polygon on the arc %.6f)\n", chord,
    arcChord, length, polygon);
  // measured: chord -2.6e-4, length 7.1e-5 (the meshless discretisation of 40 x 8 points)
  Check(
    std::abs(chord - arcChord) < 2e-3, Format("t = 0.5 chord is the arc's (error %.1e)", chord - arcChord));
  Check(std::abs(length - polygon) < 5e-4, Format("t = 0.5 keeps the length (error %.1e)", length - polygon));

  // A new time: no solve, no rebuild (no progress in the build 0 - 0.5 or target 0.5 - 0.6 stages;
  // the executive itself reports 0 and 1 around every execution).
  std::vector<double> progress;
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&progress);
  onProgress->SetCallback([](vtkObject* caller, unsigned long, void* data, void*) {
    static_cast<std::vector<double>*>(data)->push_back(vtkAlgorithm::SafeDownCast(caller)->GetProgress());
  });
  const unsigned long tag = morph->AddObserver(vtkCommand::ProgressEvent, onProgress);
  auto d37 = Frame(morph, 0.37);
  morph->RemoveObserver(tag);
  auto inPlanOrTarget = [&progress]() {
    return double(
      std::count_if(progress.begin(), progress.end(), [](double v) { return v > 0.0 && v < 0.6; }));
  };
  Check(Field(d37, "Solves") == 0.0, "Solves in field data: 0 for a frame interpolated from the cache");
  Check(!progress.empty() && inPlanOrTarget() == 0,
    Format("a new time builds nothing (%g progress events in 0 - 0.6)", inPlanOrTarget()));
  // The control: a new neighbourhood size does rebuild, and the observer sees it.
  progress.clear();
  morph->SetNeighborhoodSize(20);
  const unsigned long tag2 = morph->AddObserver(vtkCommand::ProgressEvent, onProgress);
  auto rebuilt = Frame(morph, 0.37);
  morph->RemoveObserver(tag2);
  morph->SetNeighborhoodSize(24);
  Check(inPlanOrTarget() > 0 && rebuilt->GetNumberOfPoints() == Nu * Nv,
    Format("a new NeighborhoodSize rebuilds (%g progress events in 0 - 0.6)", inPlanOrTarget()));

  // Arrays handed over without a copy stay valid after the next frame and after the filter is gone.
  const std::vector<double> kept = PointsOf(d37);
  vtkDataArray* disp = d37->GetPointData()->GetArray("Displacement");
  double dispErr = disp ? 0.0 : INFINITY;
  for (vtkIdType i = 0; disp && i < disp->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      dispErr = std::max(dispErr, std::abs(disp->GetComponent(i, c) - (kept[3 * i + c] - s[3 * i + c])));
    }
  }
  Check(dispErr == 0.0, Format("Displacement = positions - source (%.1e)", dispErr));
  for (const char* name : { "StretchingEnergy", "BendingEnergy", "ResidualEnergy" })
  {
    vtkDataArray* e = d37->GetPointData()->GetArray(name);
    Check(e && e->GetNumberOfTuples() == Nu * Nv && e->GetNumberOfComponents() == 1,
      std::string(name) + " per point");
  }
  vtkSmartPointer<vtkPolyData> kept2;
  std::vector<double> before;
  {
    vtkNew<vtkPointMorphFilter> other;
    other->SetInputData(source);
    other->SetTargetData(target);
    kept2 = Frame(other, 0.81);
    before = PointsOf(kept2);
    Frame(other, 0.2);
  } // the filter is gone
  Check(before == PointsOf(kept2) && MaxDistance(before, s) > 0.1,
    "a frame's points outlive the next frame and the filter");
  Check(PointsOf(d37) == kept, "the kept frame is unchanged by later frames");

  // Method Linear: the blend, to the last bit.
  morph->SetMethodToLinear();
  auto lin = Frame(morph, 0.37);
  std::vector<double> blend(s.size());
  for (std::size_t i = 0; i < s.size(); ++i)
  {
    blend[i] = (1.0 - 0.37) * s[i] + 0.37 * g[i];
  }
  Check(PointsOf(lin) == blend, "Linear t = 0.37 is (1 - t) source + t target exactly");
  Check(!lin->GetPointData()->GetArray("BendingEnergy") && std::isnan(Field(lin, "Solves")),
    "Linear has no energies and no Solves");
  morph->SetMethodToPhysical();

  // Bad input: a parameter out of Core's range, a non-finite target point.
  vtkNew<vtkTest::ErrorObserver> errors;
  morph->AddObserver(vtkCommand::ErrorEvent, errors);
  morph->AddObserver(vtkCommand::WarningEvent, errors);
  const vtkMTimeType sourceTime = source->GetMTime(), targetTime = target->GetMTime();
  morph->SetPoissonRatio(0.5);
  auto bad = Frame(morph, 0.5);
  Check(errors->GetError() && errors->GetErrorMessage().find("PoissonRatio is 0.5") != std::string::npos &&
      errors->GetErrorMessage().find("The output is empty.") != std::string::npos,
    "PoissonRatio 0.5: " + errors->GetErrorMessage());
  Check(bad->GetNumberOfPoints() == 0, "PoissonRatio 0.5: empty output");
  morph->SetPoissonRatio(0.3);
  errors->Clear();
  auto badTarget = Bar(true);
  badTarget->GetPoints()->SetPoint(5, 0.0, NAN, 0.0);
  const std::vector<double> badCopy = PointsOf(badTarget);
  morph->SetTargetData(badTarget);
  bad = Frame(morph, 0.5);
  Check(errors->GetError() &&
      errors->GetErrorMessage().find("target point 5 has a non-finite") != std::string::npos,
    "NaN target: " + errors->GetErrorMessage());
  Check(bad->GetNumberOfPoints() == 0, "NaN target: empty output");
  const std::vector<double> badAfter = PointsOf(badTarget);
  Check(std::equal(badAfter.begin(), badAfter.end(), badCopy.begin(), badCopy.end(),
          [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }),
    "NaN target: the target is untouched");
  Check(PointsOf(source) == s && PointsOf(target) == g && source->GetMTime() == sourceTime &&
      target->GetMTime() == targetTime,
    "the inputs are untouched");

  // Recovery: the good target again gives the frame of before.
  errors->Clear();
  morph->SetTargetData(target);
  auto again = Frame(morph, 0.37);
  Check(!errors->GetError() && MaxDistance(PointsOf(again), kept) < 1e-12 * diag,
    "after the errors the same frame comes back");
  return Failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}

int main()
{
  const int result = TestPointMorphFilter();
  std::printf("%d failure(s)\n", Failures);
  return result;
}
