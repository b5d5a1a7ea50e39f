// vtkPointMorphSelfIntersections and the filter's CountSelfIntersections, on meshes with known answers:
// - two crossing strips (a horizontal one and a vertical one through it): the pairs are those whose
//   pieces of the crossing line overlap, worked out on the line (1-D intervals), pair by pair and per
//   cell; the same with the vertical strip as one triangle strip cell; the same at scales 1e-6 and 1e6
//   (the exact test's coplanarity threshold is absolute, so the points must be scaled first);
// - adjacency: two triangles sharing a point, one piercing the other, are not counted; the same
//   geometry with the shared point duplicated under a second id is one pair;
// - closed surfaces (a sphere, a torus) have 0; a sphere with its cap pushed down through the bottom
//   and a soup of random triangles give the brute-force O(n^2) list of pairs exactly;
// - the filter, both methods: no arrays by default; with the property on, field data SelfIntersections
//   and cell array SelfIntersecting agree with Find on the frame, 0 at t = 0 and (Linear) the target's
//   count at t = 1; a point cloud gets no arrays and one warning for two frames.
#include "vtkPointMorphFilter.h"
#include "vtkPointMorphSelfIntersections.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkTestErrorObserver.h"
#include "vtkTriangle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace
{
using Pairs = std::vector<std::pair<vtkIdType, vtkIdType>>;
const double Pi = 3.14159265358979323846;
int Failures = 0;

void Check(bool condition, const std::string& what)
{
  std::printf("%s %s\n", condition ? "ok  " : "FAIL", what.c_str());
  Failures += condition ? 0 : 1;
}

std::string Counts(const char* what, std::size_t got, std::size_t expected)
{
  return std::string(what) + ": " + std::to_string(got) + " pairs (expected " + std::to_string(expected) +
    ")";
}

/// A mesh of the points xyz (x y z per point) with the given triangles as polygons, or, when strip is not
/// empty, those triangles as polygons and strip as one triangle strip after them.
vtkSmartPointer<vtkPolyData> Mesh(const std::vector<double>& xyz,
  const std::vector<std::array<vtkIdType, 3>>& triangles, const std::vector<vtkIdType>& strip = {})
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  for (std::size_t i = 0; i < xyz.size(); i += 3)
  {
    points->InsertNextPoint(&xyz[i]);
  }
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& t : triangles)
  {
    polys->InsertNextCell(3, t.data());
  }
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  if (!strip.empty())
  {
    auto strips = vtkSmartPointer<vtkCellArray>::New();
    strips->InsertNextCell(static_cast<vtkIdType>(strip.size()), strip.data());
    mesh->SetStrips(strips);
  }
  return mesh;
}

/// Every pair of triangles (polygons only) sharing no point id, tested with the same exact test: what
/// Find must give if its locator misses no candidate.
Pairs BruteForce(vtkPolyData* mesh)
{
  std::vector<std::array<vtkIdType, 3>> t;
  vtkIdType npts;
  const vtkIdType* pts;
  vtkCellArray* polys = mesh->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);)
  {
    t.push_back({ pts[0], pts[1], pts[2] });
  }
  Pairs pairs;
  for (std::size_t i = 0; i < t.size(); ++i)
  {
    for (std::size_t j = i + 1; j < t.size(); ++j)
    {
      bool shared = false;
      for (vtkIdType a : t[i])
      {
        shared = shared || a == t[j][0] || a == t[j][1] || a == t[j][2];
      }
      double p[6][3];
      for (int k = 0; k < 3; ++k)
      {
        mesh->GetPoint(t[i][k], p[k]);
        mesh->GetPoint(t[j][k], p[3 + k]);
      }
      if (!shared && vtkTriangle::TrianglesIntersect(p[0], p[1], p[2], p[3], p[4], p[5]))
      {
        pairs.emplace_back(static_cast<vtkIdType>(i), static_cast<vtkIdType>(j));
      }
    }
  }
  return pairs;
}

/// Two crossing strips. A: NA unit squares [i, i+1] x [0, 1] in z = 0, each split along its diagonal
/// from (i, 0) to (i+1, 1) into (a, b, c), cell 2i, and (a, c, d), cell 2i+1. B: NB squares of width H
/// in the plane y = 0.5, x from X0, z in [-0.5, 0.5], split the same way (cells 2 NA + 2j, + 1), or, with
/// asStrip, the same triangles as one strip cell (cell 2 NA). B's points follow A's: no shared ids.
/// expected: the pairs worked out on the crossing line y = 0.5, z = 0 (see CrossingPairs).
const int NA = 4, NB = 10;
const double H = 0.3, X0 = 0.13; // X0 + m H / 2 never equals k / 2: no touching ends on the line

vtkSmartPointer<vtkPolyData> CrossingStrips(bool asStrip, double scale)
{
  std::vector<double> xyz;
  std::vector<std::array<vtkIdType, 3>> triangles;
  for (int i = 0; i <= NA; ++i) // A's points: (i, 0) as 2i, (i, 1) as 2i + 1
  {
    xyz.insert(xyz.end(), { scale * i, 0.0, 0.0, scale * i, scale * 1.0, 0.0 });
  }
  for (vtkIdType i = 0; i < NA; ++i)
  {
    const vtkIdType a = 2 * i, b = 2 * i + 2, c = 2 * i + 3, d = 2 * i + 1;
    triangles.push_back({ a, b, c });
    triangles.push_back({ a, c, d });
  }
  const vtkIdType first = 2 * (NA + 1);
  for (int j = 0; j <= NB; ++j) // B's points: (x_j, z = -0.5) as first + 2j, (x_j, z = 0.5) as + 1
  {
    const double x = scale * (X0 + j * H);
    xyz.insert(xyz.end(), { x, scale * 0.5, -scale * 0.5, x, scale * 0.5, scale * 0.5 });
  }
  std::vector<vtkIdType> strip;
  for (vtkIdType j = 0; j < NB; ++j)
  {
    const vtkIdType a = first + 2 * j, b = a + 2, c = a + 3, d = a + 1;
    if (asStrip) // top j, bottom j, top j+1, ...: triangles (d, a, c) and (a, c, b) as above
    {
      if (j == 0)
      {
        strip.insert(strip.end(), { d, a });
      }
      strip.insert(strip.end(), { c, b });
    }
    else
    {
      triangles.push_back({ a, b, c });
      triangles.push_back({ a, c, d });
    }
  }
  return Mesh(xyz, triangles, strip);
}

/// The crossing pairs of CrossingStrips, by cells: on the line y = 0.5, z = 0, A's triangles cover the
/// intervals [k/2, (k+1)/2] (k even: square k/2's upper triangle, cell k + 1; k odd: its lower one,
/// cell k - 1) and B's the intervals [X0 + m H/2, X0 + (m+1) H/2] (m even: the triangle (a, c, d) of
/// square m/2, cell 2 NA + m + 1; m odd: (a, b, c), cell 2 NA + m - 1; or the strip, cell 2 NA). Two
/// triangles intersect exactly when their intervals overlap.
Pairs CrossingPairs(bool asStrip)
{
  Pairs pairs;
  for (int k = 0; k < 2 * NA; ++k)
  {
    for (int m = 0; m < 2 * NB; ++m)
    {
      const double lo = std::max(0.5 * k, X0 + 0.5 * H * m);
      const double hi = std::min(0.5 * (k + 1), X0 + 0.5 * H * (m + 1));
      if (lo < hi)
      {
        const vtkIdType a = k % 2 == 0 ? k + 1 : k - 1;
        const vtkIdType b = asStrip ? 2 * NA : 2 * NA + (m % 2 == 0 ? m + 1 : m - 1);
        pairs.emplace_back(a, b);
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

/// Per-cell partner counts of a pair list over cells cells.
std::vector<int> PartnersOf(const Pairs& pairs, vtkIdType cells)
{
  std::vector<int> partners(static_cast<std::size_t>(cells), 0);
  for (const auto& [a, b] : pairs)
  {
    ++partners[a];
    ++partners[b];
  }
  return partners;
}

/// A closed UV sphere of radius 1 (or, with tube > 0, a torus of radii 1 and tube), nu x nv vertices
/// with the poles as two points; capShift moves every point above z = 0.5 down by capShift (turned, see
/// below), so that the cap passes through the lower half.
vtkSmartPointer<vtkPolyData> ClosedSurface(int nu, int nv, double tube, double capShift)
{
  std::vector<double> xyz;
  std::vector<std::array<vtkIdType, 3>> triangles;
  auto quad = [&](vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType d) {
    triangles.push_back({ a, b, c });
    triangles.push_back({ a, c, d });
  };
  if (tube > 0.0)
  {
    for (int j = 0; j < nv; ++j)
    {
      for (int i = 0; i < nu; ++i)
      {
        const double u = 2 * Pi * i / nu, v = 2 * Pi * j / nv, r = 1.0 + tube * std::cos(v);
        xyz.insert(xyz.end(), { r * std::cos(u), r * std::sin(u), tube * std::sin(v) });
      }
    }
    for (int j = 0; j < nv; ++j)
    {
      for (int i = 0; i < nu; ++i)
      {
        const int i1 = (i + 1) % nu, j1 = (j + 1) % nv;
        quad(j * nu + i, j * nu + i1, j1 * nu + i1, j1 * nu + i);
      }
    }
  }
  else
  {
    // rings j = 1 .. nv - 1 of nu points; south pole last but one, north pole last
    for (int j = 1; j < nv; ++j)
    {
      for (int i = 0; i < nu; ++i)
      {
        const double u = 2 * Pi * i / nu, v = Pi * j / nv - Pi / 2;
        xyz.insert(xyz.end(), { std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v) });
      }
    }
    const vtkIdType south = (nv - 1) * nu, north = south + 1;
    xyz.insert(xyz.end(), { 0.0, 0.0, -1.0, 0.0, 0.0, 1.0 });
    for (int j = 0; j + 1 < nv - 1; ++j)
    {
      for (int i = 0; i < nu; ++i)
      {
        const int i1 = (i + 1) % nu;
        quad(j * nu + i, j * nu + i1, (j + 1) * nu + i1, (j + 1) * nu + i);
      }
    }
    for (int i = 0; i < nu; ++i)
    {
      const int i1 = (i + 1) % nu;
      triangles.push_back({ south, i1, i });
      triangles.push_back({ (nv - 2) * nu + i, (nv - 2) * nu + i1, north });
    }
  }
  // The cap is also turned by 0.3 rad about z, so that its points leave the lower rings' meridians:
  // without the turn, corners of the two layers line up exactly and the touching pairs are decided by
  // rounding (the brute force and Find, on scaled points, then disagree on about 20 of 200 pairs).
  for (std::size_t p = 0; p < xyz.size() && capShift != 0.0; p += 3)
  {
    if (xyz[p + 2] > 0.5)
    {
      const double x = xyz[p], y = xyz[p + 1], c = std::cos(0.3), s = std::sin(0.3);
      xyz[p] = c * x - s * y;
      xyz[p + 1] = s * x + c * y;
      xyz[p + 2] -= capShift;
    }
  }
  return Mesh(xyz, triangles);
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

/// The filter's output agrees with Find on the same frame: the count, and the cell array cell by cell.
bool OutputAgrees(vtkPolyData* frame, std::size_t& pairs)
{
  const vtkPointMorphSelfIntersections::Result found = vtkPointMorphSelfIntersections::Find(frame);
  pairs = found.Pairs.size();
  vtkDataArray* cells = frame->GetCellData()->GetArray("SelfIntersecting");
  if (!cells || cells->GetNumberOfTuples() != frame->GetNumberOfCells() ||
    Field(frame, "SelfIntersections") != static_cast<double>(pairs))
  {
    return false;
  }
  for (vtkIdType c = 0; c < frame->GetNumberOfCells(); ++c)
  {
    if (cells->GetTuple1(c) != found.Partners[c])
    {
      return false;
    }
  }
  return true;
}

void TestCrossingStrips()
{
  for (const bool asStrip : { false, true })
  {
    const Pairs expected = CrossingPairs(asStrip);
    const auto mesh = CrossingStrips(asStrip, 1.0);
    const auto found = vtkPointMorphSelfIntersections::Find(mesh);
    const char* what = asStrip ? "crossing strips, B as one strip cell" : "crossing strips";
    Check(found.Pairs == expected, Counts(what, found.Pairs.size(), expected.size()) + ", the same pairs");
    Check(found.Partners == PartnersOf(expected, mesh->GetNumberOfCells()),
      std::string(what) + ": SelfIntersecting marks exactly the crossing cells, with their partner counts");
    Check(found.Triangles == 2 * (NA + NB),
      std::string(what) + ": " + std::to_string(found.Triangles) + " triangles (expected " +
        std::to_string(2 * (NA + NB)) + ")");
    for (const double scale : { 1e-6, 1e6 })
    {
      const auto scaled = vtkPointMorphSelfIntersections::Find(CrossingStrips(asStrip, scale));
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, " at scale %.0e", scale);
      Check(scaled.Pairs == expected,
        Counts((what + std::string(buffer)).c_str(), scaled.Pairs.size(), expected.size()));
    }
  }
}

void TestAdjacency()
{
  // T1 = (0, 1, 2) in z = 0; T2 = (0, 3, 4) leaves the shared corner 0 and passes through T1's interior
  // (3 below, 4 above the plane over T1's inside): they intersect beyond their shared point.
  const std::vector<double> xyz = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.3, -0.5, 0.3, 0.2, 0.5, 0, 0, 0 };
  double p[5][3];
  for (int i = 0; i < 5; ++i)
  {
    std::copy(&xyz[3 * i], &xyz[3 * i] + 3, p[i]);
  }
  Check(vtkTriangle::TrianglesIntersect(p[0], p[1], p[2], p[0], p[3], p[4]) == 1,
    "adjacency: the two triangles sharing point 0 do pierce each other");
  const auto shared = vtkPointMorphSelfIntersections::Find(Mesh(xyz, { { 0, 1, 2 }, { 0, 3, 4 } }));
  Check(shared.Pairs.empty() && shared.Partners == std::vector<int>({ 0, 0 }),
    Counts("adjacency: sharing point id 0, excluded", shared.Pairs.size(), 0));
  // point 5 is point 0 again under another id: not adjacent by id, so counted
  const auto duplicated = vtkPointMorphSelfIntersections::Find(Mesh(xyz, { { 0, 1, 2 }, { 5, 3, 4 } }));
  Check(duplicated.Pairs == Pairs({ { 0, 1 } }) && duplicated.Partners == std::vector<int>({ 1, 1 }),
    Counts("adjacency is by point id: the corner duplicated under id 5", duplicated.Pairs.size(), 1));
}

void TestClosedAndBruteForce()
{
  const auto sphere = ClosedSurface(24, 16, 0.0, 0.0);
  const auto torus = ClosedSurface(32, 12, 0.3, 0.0);
  const auto sphereFound = vtkPointMorphSelfIntersections::Find(sphere);
  const auto torusFound = vtkPointMorphSelfIntersections::Find(torus);
  Check(sphereFound.Pairs.empty() && sphereFound.Triangles == 2 * 24 * 14 + 2 * 24,
    Counts(("closed sphere, " + std::to_string(sphereFound.Triangles) + " triangles").c_str(),
      sphereFound.Pairs.size(), 0));
  Check(torusFound.Pairs.empty() && torusFound.Triangles == 2 * 32 * 12,
    Counts(("closed torus, " + std::to_string(torusFound.Triangles) + " triangles").c_str(),
      torusFound.Pairs.size(), 0));
  Check(BruteForce(sphere).empty() && BruteForce(torus).empty(), "brute force agrees: 0 on both");

  // The sphere with its cap (z > 0.5) pushed down by 1.2: the cap ring folds through the lower half.
  const auto folded = ClosedSurface(24, 16, 0.0, 1.2);
  const Pairs brute = BruteForce(folded);
  const auto foldedFound = vtkPointMorphSelfIntersections::Find(folded);
  Check(!brute.empty() && foldedFound.Pairs == brute,
    Counts("sphere folded through itself, against brute force", foldedFound.Pairs.size(), brute.size()));
  Check(foldedFound.Partners == PartnersOf(brute, folded->GetNumberOfCells()),
    "sphere folded through itself: the cell array marks exactly the brute-force cells");

  // 1500 random triangles of size ~0.1 in the unit cube (no shared points): many crossings, and enough
  // triangles for the sweep to run on two threads.
  std::mt19937 random(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0), offset(-0.05, 0.05);
  std::vector<double> xyz;
  std::vector<std::array<vtkIdType, 3>> triangles;
  for (vtkIdType t = 0; t < 1500; ++t)
  {
    const double c[3] = { unit(random), unit(random), unit(random) };
    for (int k = 0; k < 3; ++k)
    {
      xyz.insert(xyz.end(), { c[0] + offset(random), c[1] + offset(random), c[2] + offset(random) });
    }
    triangles.push_back({ 3 * t, 3 * t + 1, 3 * t + 2 });
  }
  const auto soup = Mesh(xyz, triangles);
  const Pairs soupBrute = BruteForce(soup);
  const auto soupFound = vtkPointMorphSelfIntersections::Find(soup);
  Check(soupBrute.size() > 100 && soupFound.Pairs == soupBrute,
    Counts("1500 random triangles, against brute force", soupFound.Pairs.size(), soupBrute.size()));
}

void TestFilter()
{
  // source: the sphere; target: the same sphere with its cap pushed through (same points, same cells)
  const auto source = ClosedSurface(24, 16, 0.0, 0.0);
  const auto target = ClosedSurface(24, 16, 0.0, 1.2);
  const std::size_t targetPairs = vtkPointMorphSelfIntersections::Find(target).Pairs.size();
  vtkNew<vtkPointMorphFilter> morph;
  morph->SetInputData(source);
  morph->SetTargetData(target);
  for (const int method : { vtkPointMorphFilter::LINEAR, vtkPointMorphFilter::PHYSICAL })
  {
    const std::string name = method == vtkPointMorphFilter::LINEAR ? "Linear" : "Physical";
    morph->SetMethod(method);
    morph->CountSelfIntersectionsOff();
    const auto off = Frame(morph, 1.0);
    Check(off->GetNumberOfPoints() > 0 && !off->GetCellData()->GetArray("SelfIntersecting") &&
        std::isnan(Field(off, "SelfIntersections")),
      name + ": by default no SelfIntersections and no SelfIntersecting");
    morph->CountSelfIntersectionsOn();
    std::size_t pairs0 = 0, pairs1 = 0, pairsMid = 0;
    const bool at0 = OutputAgrees(Frame(morph, 0.0), pairs0);
    const bool at1 = OutputAgrees(Frame(morph, 1.0), pairs1);
    const bool atMid = OutputAgrees(Frame(morph, 0.97), pairsMid);
    Check(at0 && pairs0 == 0, name + Counts(": t = 0, the closed sphere", pairs0, 0));
    if (method == vtkPointMorphFilter::LINEAR)
    {
      // the blend at t = 1 is the target exactly; the physical morph need not reach this target (a cap
      // pushed through the sphere strains its band far beyond a shell's)
      Check(at1 && pairs1 == targetPairs, name + Counts(": t = 1, the folded target", pairs1, targetPairs));
    }
    else
    {
      Check(at1,
        name + ": t = 1, field data and cell array agree with Find on the frame (" + std::to_string(pairs1) +
          " pairs; the target has " + std::to_string(targetPairs) + ")");
    }
    Check(atMid,
      name + ": t = 0.97, field data and cell array agree with Find on the frame (" +
        std::to_string(pairsMid) + " pairs)");
  }

  // a point cloud: no triangles, no arrays, one warning for two frames
  auto cloud = vtkSmartPointer<vtkPolyData>::New();
  cloud->SetPoints(source->GetPoints());
  auto cloudTarget = vtkSmartPointer<vtkPolyData>::New();
  cloudTarget->SetPoints(target->GetPoints());
  vtkNew<vtkPointMorphFilter> cloudMorph;
  cloudMorph->SetInputData(cloud);
  cloudMorph->SetTargetData(cloudTarget);
  cloudMorph->SetMethodToLinear();
  cloudMorph->CountSelfIntersectionsOn();
  vtkNew<vtkTest::ErrorObserver> warnings;
  cloudMorph->AddObserver(vtkCommand::WarningEvent, warnings);
  const auto first = Frame(cloudMorph, 0.3);
  const bool warned = warnings->GetWarning() &&
    warnings->GetWarningMessage().find("no polygons or triangle strips") != std::string::npos;
  Check(warned, "point cloud: a warning (" + warnings->GetWarningMessage() + ")");
  warnings->Clear();
  const auto second = Frame(cloudMorph, 0.7);
  Check(!warnings->GetWarning(), "point cloud: no second warning on the next frame");
  Check(first->GetNumberOfPoints() == cloud->GetNumberOfPoints() &&
      !second->GetCellData()->GetArray("SelfIntersecting") && std::isnan(Field(second, "SelfIntersections")),
    "point cloud: the frame, without SelfIntersections or SelfIntersecting");
}
} // namespace

int main()
{
  TestCrossingStrips();
  TestAdjacency();
  TestClosedAndBruteForce();
  TestFilter();
  std::printf("%d failure(s)\n", Failures);
  return Failures == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
