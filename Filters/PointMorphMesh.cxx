#include "PointMorphMesh.h"

#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkIdList.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"

#include "Numerics/Parallel.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <utility>

//------------------------------------------------------------------------------
PointMorphTopology PointMorphTopologyOf(vtkPointSet* source)
{
  PointMorphTopology topo;
  const vtkIdType n = source->GetNumberOfPoints();
  if (auto* pd = vtkPolyData::SafeDownCast(source))
  {
    topo.Verts = pd->GetVerts();
    topo.Lines = pd->GetLines();
    topo.Polys = pd->GetPolys();
    topo.Strips = pd->GetStrips();
    topo.PassCellData = true;
  }
  else if (source->GetNumberOfCells() > 0)
  {
    topo.Verts = vtkSmartPointer<vtkCellArray>::New();
    topo.Lines = vtkSmartPointer<vtkCellArray>::New();
    topo.Polys = vtkSmartPointer<vtkCellArray>::New();
    topo.Strips = vtkSmartPointer<vtkCellArray>::New();
    auto ids = vtkSmartPointer<vtkIdList>::New();
    for (vtkIdType c = 0; c < source->GetNumberOfCells(); ++c)
    {
      source->GetCellPoints(c, ids);
      switch (source->GetCellType(c))
      {
        case VTK_VERTEX:
        case VTK_POLY_VERTEX:
          topo.Verts->InsertNextCell(ids);
          break;
        case VTK_LINE:
        case VTK_POLY_LINE:
          topo.Lines->InsertNextCell(ids);
          break;
        case VTK_TRIANGLE:
        case VTK_QUAD:
        case VTK_POLYGON:
          topo.Polys->InsertNextCell(ids);
          break;
        case VTK_PIXEL:
        {
          // pixel order 0 1 3 2 is not a polygon loop
          const vtkIdType q[4] = { ids->GetId(0), ids->GetId(1), ids->GetId(3), ids->GetId(2) };
          topo.Polys->InsertNextCell(4, q);
          break;
        }
        case VTK_TRIANGLE_STRIP:
          topo.Strips->InsertNextCell(ids);
          break;
        default: // 3-D and higher-order cells are not carried
          break;
      }
    }
  }
  const bool noCells = (!topo.Verts || topo.Verts->GetNumberOfCells() == 0) &&
    (!topo.Lines || topo.Lines->GetNumberOfCells() == 0) &&
    (!topo.Polys || topo.Polys->GetNumberOfCells() == 0) &&
    (!topo.Strips || topo.Strips->GetNumberOfCells() == 0);
  if (noCells && n > 0)
  {
    // a point cloud: one vertex per point so that it renders
    topo = PointMorphTopology();
    topo.Verts = vtkSmartPointer<vtkCellArray>::New();
    topo.Verts->AllocateExact(n, n);
    for (vtkIdType i = 0; i < n; ++i)
    {
      topo.Verts->InsertNextCell(1, &i);
    }
  }
  return topo;
}

//------------------------------------------------------------------------------
std::vector<double> PointMorphPointsOf(vtkPointSet* input)
{
  const vtkIdType n = input->GetNumberOfPoints();
  std::vector<double> xyz(static_cast<std::size_t>(3 * n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    input->GetPoint(i, &xyz[static_cast<std::size_t>(3 * i)]);
  }
  return xyz;
}

namespace
{
/// (b - a) x (c - a), negated for a flipped strip triangle: twice the triangle's area times its normal.
void TriangleCross(
  const std::vector<double>& xyz, vtkIdType a, vtkIdType b, vtkIdType c, bool flip, double w[3])
{
  const double* pa = &xyz[3 * a];
  const double* pb = &xyz[3 * b];
  const double* pc = &xyz[3 * c];
  const double u[3] = { pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2] };
  const double v[3] = { pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2] };
  const double sign = flip ? -1.0 : 1.0;
  w[0] = sign * (u[1] * v[2] - u[2] * v[1]);
  w[1] = sign * (u[2] * v[0] - u[0] * v[2]);
  w[2] = sign * (u[0] * v[1] - u[1] * v[0]);
}
} // namespace

//------------------------------------------------------------------------------
std::vector<double> PointMorphNormalSums(
  const PointMorphTopology& topo, const std::vector<double>& xyz, bool& any)
{
  const std::size_t n = xyz.size() / 3;
  std::vector<double> normals(3 * n, 0.0);
  any = false;
  // (b - a) x (c - a) is twice the triangle's area times its unit normal: the sum weights by area.
  auto addTriangle = [&](vtkIdType a, vtkIdType b, vtkIdType c, bool flip, vtkIdType) {
    double w[3];
    TriangleCross(xyz, a, b, c, flip, w);
    for (const vtkIdType p : { a, b, c })
    {
      for (int k = 0; k < 3; ++k)
      {
        normals[3 * p + k] += w[k];
      }
    }
    any = true;
  };
  PointMorphForEachTriangle(topo, n, addTriangle);
  return normals;
}

//------------------------------------------------------------------------------
vtkDataArray* PointMorphGivenNormals(vtkPointSet* input)
{
  vtkDataArray* given = input->GetPointData()->GetNormals();
  return given && given->GetNumberOfComponents() == 3 &&
      given->GetNumberOfTuples() == input->GetNumberOfPoints()
    ? given
    : nullptr;
}

//------------------------------------------------------------------------------
std::vector<double> PointMorphNormalsOf(
  vtkPointSet* source, const PointMorphTopology& topo, const std::vector<double>& xyz, bool& estimated)
{
  const std::size_t n = xyz.size() / 3;
  estimated = false;
  if (vtkDataArray* given = PointMorphGivenNormals(source))
  {
    std::vector<double> normals(3 * n);
    for (std::size_t i = 0; i < n; ++i)
    {
      given->GetTuple(static_cast<vtkIdType>(i), &normals[3 * i]);
    }
    return normals;
  }
  bool any = false;
  std::vector<double> normals = PointMorphNormalSums(topo, xyz, any);
  estimated = any;
  return any ? normals : std::vector<double>();
}

//------------------------------------------------------------------------------
std::vector<double> PointMorphAreaSums(
  const PointMorphTopology& topo, const std::vector<double>& xyz, bool& any)
{
  const std::size_t n = xyz.size() / 3;
  std::vector<double> areas(n, 0.0);
  any = false;
  PointMorphForEachTriangle(topo, n, [&](vtkIdType a, vtkIdType b, vtkIdType c, bool, vtkIdType) {
    double w[3];
    TriangleCross(xyz, a, b, c, false, w);
    const double third = 0.5 * std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) / 3.0;
    areas[a] += third;
    areas[b] += third;
    areas[c] += third;
    any = true;
  });
  return areas;
}

//------------------------------------------------------------------------------
std::vector<double> PointMorphAreasOf(const PointMorphTopology& topo, const std::vector<double>& xyz)
{
  bool any = false;
  std::vector<double> areas = PointMorphAreaSums(topo, xyz, any);
  return PointMorphUsableAreas(any, std::move(areas));
}

//------------------------------------------------------------------------------
std::vector<std::uint32_t> PointMorphTrianglesOf(const PointMorphTopology& topo, std::size_t n)
{
  std::vector<std::uint32_t> triangles;
  PointMorphForEachTriangle(topo, n, [&](vtkIdType a, vtkIdType b, vtkIdType c, bool flip, vtkIdType) {
    triangles.insert(triangles.end(),
      { static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(flip ? c : b),
        static_cast<std::uint32_t>(flip ? b : c) });
  });
  PointMorphCanonicalTriangles(triangles);
  return triangles;
}

//------------------------------------------------------------------------------
void PointMorphCanonicalTriangles(std::vector<std::uint32_t>& triangles)
{
  const std::size_t count = triangles.size() / 3;
  using Key = std::array<std::uint32_t, 3>;
  std::vector<std::pair<Key, std::size_t>> keys(count);
  for (std::size_t f = 0; f < count; ++f)
  {
    Key k = { triangles[3 * f], triangles[3 * f + 1], triangles[3 * f + 2] };
    std::sort(k.begin(), k.end());
    keys[f] = { k, f };
  }
  std::sort(keys.begin(), keys.end()); // ties by position: the first of equal sets comes first
  std::vector<std::uint32_t> out;
  out.reserve(triangles.size());
  for (std::size_t q = 0; q < count; ++q)
  {
    if (q > 0 && keys[q].first == keys[q - 1].first)
    {
      continue;
    }
    const std::size_t f = keys[q].second;
    out.insert(out.end(), triangles.begin() + 3 * f, triangles.begin() + 3 * f + 3);
  }
  triangles.swap(out);
}

//------------------------------------------------------------------------------
std::vector<double> PointMorphUsableAreas(bool any, std::vector<double> areas)
{
  if (!any || std::any_of(areas.begin(), areas.end(), [](double a) { return !(a > 0.0); }))
  {
    return {};
  }
  return areas;
}

namespace
{
// The polygons of topo over points [0, n): each polygon (every strip triangle one of its own) with its
// fan's triangles and its distinct corners, and for each point the polygons it is a corner of.
std::shared_ptr<const PointMorphPolygonFans> MakePolygonFans(const PointMorphTopology& topo, std::size_t n)
{
  auto fans = std::make_shared<PointMorphPolygonFans>();
  fans->Points = n;
  const vtkIdType stripsFrom = (topo.Verts ? topo.Verts->GetNumberOfCells() : 0) +
    (topo.Lines ? topo.Lines->GetNumberOfCells() : 0) + (topo.Polys ? topo.Polys->GetNumberOfCells() : 0);
  std::vector<vtkIdType> cornerStart, corners; // per polygon, its distinct corners
  vtkIdType open = -1;
  PointMorphForEachTriangle(topo, n, [&](vtkIdType a, vtkIdType b, vtkIdType c, bool flip, vtkIdType cell) {
    if (cell != open || cell >= stripsFrom)
    {
      fans->PolygonStart.push_back(static_cast<vtkIdType>(fans->Triangles.size() / 3));
      cornerStart.push_back(static_cast<vtkIdType>(corners.size()));
      open = cell;
    }
    // a flipped strip triangle as (a, c, b): its cross product is exactly the negated one
    fans->Triangles.insert(fans->Triangles.end(), { a, flip ? c : b, flip ? b : c });
    for (const vtkIdType p : { a, b, c })
    {
      if (std::find(corners.begin() + cornerStart.back(), corners.end(), p) == corners.end())
      {
        corners.push_back(p);
      }
    }
  });
  fans->PolygonStart.push_back(static_cast<vtkIdType>(fans->Triangles.size() / 3));
  cornerStart.push_back(static_cast<vtkIdType>(corners.size()));
  fans->PointStart.assign(n + 1, 0);
  for (const vtkIdType p : corners)
  {
    ++fans->PointStart[static_cast<std::size_t>(p) + 1];
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    fans->PointStart[i + 1] += fans->PointStart[i];
  }
  fans->PointPolygons.resize(corners.size());
  std::vector<vtkIdType> next(fans->PointStart.begin(), fans->PointStart.end() - 1);
  for (std::size_t polygon = 0; polygon + 1 < cornerStart.size(); ++polygon)
  {
    for (vtkIdType k = cornerStart[polygon]; k < cornerStart[polygon + 1]; ++k)
    {
      fans->PointPolygons[static_cast<std::size_t>(next[static_cast<std::size_t>(corners[k])]++)] =
        static_cast<vtkIdType>(polygon);
    }
  }
  return fans;
}
} // namespace

//------------------------------------------------------------------------------
std::vector<double> PointMorphPolygonNormalSums(
  const PointMorphTopology& topo, const std::vector<double>& xyz, bool& any)
{
  const std::size_t n = xyz.size() / 3;
  if (!topo.Fans || topo.Fans->Points != n)
  {
    topo.Fans = MakePolygonFans(topo, n);
  }
  const PointMorphPolygonFans& fans = *topo.Fans;
  const std::size_t polygons = fans.PolygonStart.size() - 1;
  // Each polygon's unit normal (zero for a degenerate one, which adds nothing), then each point's sum
  // over its polygons in the polygons' order: the same sums, to the bit, as adding each polygon's to
  // its corners in turn. Both written in full: no zero fill.
  std::unique_ptr<double[]> unit(new double[3 * polygons]);
  std::atomic<bool> counted{ false };
  pointmorph::parallelFor(polygons, 8192, [&](std::size_t begin, std::size_t end) {
    bool mine = false;
    for (std::size_t p = begin; p < end; ++p)
    {
      double polygon[3] = { 0.0, 0.0, 0.0 };
      for (vtkIdType k = fans.PolygonStart[p]; k < fans.PolygonStart[p + 1]; ++k)
      {
        const vtkIdType* abc = &fans.Triangles[3 * static_cast<std::size_t>(k)];
        double w[3];
        TriangleCross(xyz, abc[0], abc[1], abc[2], false, w);
        polygon[0] += w[0];
        polygon[1] += w[1];
        polygon[2] += w[2];
      }
      const double length =
        std::sqrt(polygon[0] * polygon[0] + polygon[1] * polygon[1] + polygon[2] * polygon[2]);
      const bool usable = length > 0.0 && std::isfinite(length);
      for (std::size_t k = 0; k < 3; ++k)
      {
        unit[3 * p + k] = usable ? polygon[k] / length : 0.0;
      }
      mine = mine || usable;
    }
    if (mine)
    {
      counted = true;
    }
  });
  any = counted;
  std::vector<double> sums(3 * n);
  pointmorph::parallelFor(n, 8192, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i)
    {
      double sum[3] = { 0.0, 0.0, 0.0 };
      for (vtkIdType k = fans.PointStart[i]; k < fans.PointStart[i + 1]; ++k)
      {
        const double* u =
          &unit[3 * static_cast<std::size_t>(fans.PointPolygons[static_cast<std::size_t>(k)])];
        sum[0] += u[0];
        sum[1] += u[1];
        sum[2] += u[2];
      }
      for (std::size_t c = 0; c < 3; ++c)
      {
        sums[3 * i + c] = sum[c];
      }
    }
  });
  return sums;
}
