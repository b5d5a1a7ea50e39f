#include "vtkPointMorphSelfIntersections.h"

#include "vtkBoundingBox.h"
#include "vtkCellArray.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkTriangle.h"

#include "PointMorphMesh.h"

#include "Numerics/Parallel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>

namespace
{
/// One triangle of the mesh: its point ids and the cell it came from.
struct MeshTriangle
{
  std::array<vtkIdType, 3> Ids;
  vtkIdType Cell;
};

/// The triangles of the polygons (fanned) and strips, in cell order, skipping any naming a point
/// outside [0, n): the same walk as the morph's areas and normals (PointMorphMesh.h).
std::vector<MeshTriangle> TrianglesOf(vtkPolyData* mesh, vtkIdType n)
{
  std::vector<MeshTriangle> triangles;
  PointMorphForEachTriangle(PointMorphTopologyOf(mesh), static_cast<std::size_t>(n),
    [&](vtkIdType a, vtkIdType b, vtkIdType c, bool, vtkIdType cell) {
      triangles.push_back({ { a, b, c }, cell });
    });
  return triangles;
}

bool ShareAPoint(const MeshTriangle& s, const MeshTriangle& t)
{
  for (vtkIdType a : s.Ids)
  {
    if (a == t.Ids[0] || a == t.Ids[1] || a == t.Ids[2])
    {
      return true;
    }
  }
  return false;
}

/// True when the triangle has three distinct corners that are not collinear: its cross product is
/// above round-off against its longest edge (a relative sine of 1e-12).
bool HasArea(const double* a, const double* b, const double* c)
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { c[0] - b[0], c[1] - b[1], c[2] - b[2] };
  const double x[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0] };
  const double cross2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  const double edge2 = std::max({ u[0] * u[0] + u[1] * u[1] + u[2] * u[2],
    v[0] * v[0] + v[1] * v[1] + v[2] * v[2], w[0] * w[0] + w[1] * w[1] + w[2] * w[2] });
  return cross2 > 1e-24 * edge2 * edge2;
}
} // namespace

//------------------------------------------------------------------------------
vtkPointMorphSelfIntersections::Result vtkPointMorphSelfIntersections::Find(vtkPolyData* mesh)
{
  Result result;
  if (!mesh)
  {
    return result;
  }
  result.Partners.assign(static_cast<std::size_t>(mesh->GetNumberOfCells()), 0);
  vtkPoints* points = mesh->GetPoints();
  const vtkIdType n = points ? points->GetNumberOfPoints() : 0;
  const std::vector<MeshTriangle> triangles = TrianglesOf(mesh, n);
  result.Triangles = static_cast<vtkIdType>(triangles.size());
  if (triangles.size() < 2)
  {
    return result;
  }

  // The points in the unit box of the mesh (see the class comment: the exact test's threshold is
  // absolute); the boxes use the same scaled points.
  double bounds[6];
  points->GetBounds(bounds);
  const vtkBoundingBox box(bounds);
  const double scale = box.GetDiagonalLength() > 0.0 ? 1.0 / box.GetDiagonalLength() : 1.0;
  double centre[3];
  box.GetCenter(centre);
  std::vector<double> xyz(static_cast<std::size_t>(3 * n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    double p[3];
    points->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
    {
      xyz[3 * i + k] = (p[k] - centre[k]) * scale;
    }
  }
  auto corner = [&](const MeshTriangle& t, int k) { return &xyz[static_cast<std::size_t>(3 * t.Ids[k])]; };

  // Each triangle's box, and whether it has an area (zero-area ones are skipped).
  const std::size_t nt = triangles.size();
  std::vector<double> boxes(6 * nt);
  std::vector<char> hasArea(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    vtkBoundingBox triangleBox;
    for (int k = 0; k < 3; ++k)
    {
      triangleBox.AddPoint(corner(triangles[t], k));
    }
    triangleBox.GetBounds(&boxes[6 * t]);
    hasArea[t] = HasArea(corner(triangles[t], 0), corner(triangles[t], 1), corner(triangles[t], 2));
  }

  // Candidates: sweep and prune along the longest axis of the mesh's box. The triangles are sorted by
  // the low end of their boxes; each meets the triangles after it until their low end passes its high
  // end, and a pair goes on when the boxes also overlap in the other two axes; each pair comes once.
  // Measured against vtkStaticCellLocator::FindCellsWithinBounds, one query per triangle box (cat-05,
  // 14410 triangles, one thread, CPU seconds a count in one run): 3.4 s with its automatic bins (a
  // surface leaves most bins empty and crowds the rest, and the query's InsertUniqueId is quadratic in
  // its hits), 0.11 s with bins of the mean triangle's size, 0.023 s for this sweep (2.8 million box
  // checks, 11 thousand exact tests). The exact test stays VTK's.
  const double extent[3] = { bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4] };
  const int axis = static_cast<int>(std::max_element(extent, extent + 3) - extent);
  const int other[2] = { (axis + 1) % 3, (axis + 2) % 3 };
  std::vector<std::size_t> order;
  order.reserve(nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    if (hasArea[t])
    {
      order.push_back(t);
    }
  }
  std::sort(order.begin(), order.end(),
    [&](std::size_t a, std::size_t b) { return boxes[6 * a + 2 * axis] < boxes[6 * b + 2 * axis]; });
  // the boxes in sweep order, the sweep axis first: the inner loop then reads memory in sequence
  std::vector<double> sorted(6 * order.size());
  for (std::size_t p = 0; p < order.size(); ++p)
  {
    const double* b = &boxes[6 * order[p]];
    const double swept[6] = { b[2 * axis], b[2 * axis + 1], b[2 * other[0]], b[2 * other[0] + 1],
      b[2 * other[1]], b[2 * other[1] + 1] };
    std::copy(swept, swept + 6, &sorted[6 * p]);
  }
  std::mutex merge;
  std::vector<std::pair<std::size_t, std::size_t>> found; // triangle ids
  pointmorph::parallelFor(order.size(), 256, [&](std::size_t begin, std::size_t end) {
    std::vector<std::pair<std::size_t, std::size_t>> local;
    for (std::size_t p = begin; p < end; ++p)
    {
      const double* bs = &sorted[6 * p];
      for (std::size_t q = p + 1; q < order.size() && sorted[6 * q] <= bs[1]; ++q)
      {
        const double* bq = &sorted[6 * q];
        if (bq[2] > bs[3] || bq[3] < bs[2] || bq[4] > bs[5] || bq[5] < bs[4])
        {
          continue;
        }
        const MeshTriangle& s = triangles[order[p]];
        const MeshTriangle& r = triangles[order[q]];
        if (!ShareAPoint(s, r) &&
          vtkTriangle::TrianglesIntersect(
            corner(s, 0), corner(s, 1), corner(s, 2), corner(r, 0), corner(r, 1), corner(r, 2)))
        {
          local.emplace_back(order[p], order[q]);
        }
      }
    }
    std::lock_guard<std::mutex> lock(merge);
    found.insert(found.end(), local.begin(), local.end());
  });

  result.Pairs.reserve(found.size());
  for (const auto& [t, u] : found)
  {
    const vtkIdType a = triangles[t].Cell;
    const vtkIdType b = triangles[u].Cell;
    result.Pairs.emplace_back(std::min(a, b), std::max(a, b));
    ++result.Partners[a];
    ++result.Partners[b];
  }
  std::sort(result.Pairs.begin(), result.Pairs.end()); // the same list on any number of threads
  return result;
}
