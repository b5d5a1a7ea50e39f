/**
 * @file   PointMorphMesh.h
 * @brief  What the filters read off an input point set: its points, its polygonal cells, its
 *         triangles and its point normals.
 *
 * Shared by vtkPointMorphFilter, vtkPointCorrespondenceFilter and PointMorphPieces, so that every
 * filter reads an input the same way (the same triangles, fanned and strip-split, and the same
 * normals). Internal to the Filters module (not wrapped).
 * @sa vtkPointMorphFilter vtkPointCorrespondenceFilter
 */
#ifndef PointMorphMesh_h
#define PointMorphMesh_h

#include "vtkCellArray.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

class vtkDataArray;
class vtkPointSet;

/// The polygons as flat lists, read off the cells once per topology and point count (every frame's
/// normals use them; traversing the cell arrays and finding each polygon's distinct corners took 0.46 ms
/// of a 12000-point frame, the lists' sums 0.05 ms).
struct PointMorphPolygonFans
{
  std::size_t Points = 0;               ///< the point count the lists were made for
  std::vector<vtkIdType> Triangles;     ///< a, b, c per triangle, in its polygon's orientation
  std::vector<vtkIdType> PolygonStart;  ///< polygon p's triangles: [PolygonStart[p], PolygonStart[p + 1])
  std::vector<vtkIdType> PointStart;    ///< point i's polygons: PointPolygons[PointStart[i] ..
  std::vector<vtkIdType> PointPolygons; ///< .. PointStart[i + 1]), ascending, each once
};

/// The polygonal cells the output carries, derived from the source once per source change.
struct PointMorphTopology
{
  vtkSmartPointer<vtkCellArray> Verts;
  vtkSmartPointer<vtkCellArray> Lines;
  vtkSmartPointer<vtkCellArray> Polys;
  vtkSmartPointer<vtkCellArray> Strips;
  bool PassCellData = false; ///< true when the cells are the source's own (vtkPolyData source)
  /// made on first use by PointMorphPolygonNormalSums (not copied state: a cache of the cells above)
  mutable std::shared_ptr<const PointMorphPolygonFans> Fans;
};

/// A polydata's own cells, the 0/1/2-D cells of any other point set, or one vertex per point when
/// there are no usable cells.
PointMorphTopology PointMorphTopologyOf(vtkPointSet* source);

/// The points, 3n doubles.
std::vector<double> PointMorphPointsOf(vtkPointSet* input);

/// Every triangle of the polygons (fanned) and strips, as body(a, b, c, flip, cell): point ids in
/// the cell's orientation (flip: a strip triangle whose a, b, c order turns against the strip's) and
/// the cell's id in a polydata with these cells (verts, lines, polys, strips in that order), skipping
/// any triangle that names a point outside [0, n).
template <class Body>
void PointMorphForEachTriangle(const PointMorphTopology& topo, std::size_t n, Body&& body)
{
  auto visit = [&](vtkIdType a, vtkIdType b, vtkIdType c, bool flip, vtkIdType cell) {
    if (a >= 0 && b >= 0 && c >= 0 && static_cast<std::size_t>(std::max({ a, b, c })) < n)
    {
      body(a, b, c, flip, cell);
    }
  };
  vtkIdType cell =
    (topo.Verts ? topo.Verts->GetNumberOfCells() : 0) + (topo.Lines ? topo.Lines->GetNumberOfCells() : 0);
  vtkIdType npts;
  const vtkIdType* pts;
  if (topo.Polys)
  {
    for (topo.Polys->InitTraversal(); topo.Polys->GetNextCell(npts, pts); ++cell)
    {
      for (vtkIdType k = 1; k + 1 < npts; ++k)
      {
        visit(pts[0], pts[k], pts[k + 1], false, cell);
      }
    }
  }
  if (topo.Strips)
  {
    for (topo.Strips->InitTraversal(); topo.Strips->GetNextCell(npts, pts); ++cell)
    {
      for (vtkIdType k = 0; k + 2 < npts; ++k)
      {
        // every other strip triangle turns back
        visit(pts[k], pts[k + 1], pts[k + 2], k % 2 == 1, cell);
      }
    }
  }
}

/// The sums over the triangles around each point of (b - a) x (c - a) (twice the area times the unit
/// normal), 3n doubles; any says whether there was a triangle. Sums, so that pieces of one surface add up.
std::vector<double> PointMorphNormalSums(
  const PointMorphTopology& topo, const std::vector<double>& xyz, bool& any);

/// The sums over the polygons around each point of their unit normals (3n), as vtkPolyDataNormals
/// without splitting sums them: each polygon's normal the sum of its fan's (b - a) x (c - a), every strip
/// triangle a polygon of its own; any says whether there was a polygon. Sums, so that pieces add up.
std::vector<double> PointMorphPolygonNormalSums(
  const PointMorphTopology& topo, const std::vector<double>& xyz, bool& any);

/// The input's own point normals (three components, one tuple a point), or nullptr.
vtkDataArray* PointMorphGivenNormals(vtkPointSet* input);

/// Per point: one third of the area of every incident triangle (polygons fanned); any says whether
/// there was a triangle. Sums, so that pieces of one surface add up.
std::vector<double> PointMorphAreaSums(
  const PointMorphTopology& topo, const std::vector<double>& xyz, bool& any);

/// The areas Core takes: the sums, or none (Core then estimates areas from the neighbourhoods) when
/// there is no triangle or some point touches none.
std::vector<double> PointMorphUsableAreas(bool any, std::vector<double> areas);

/// Every triangle of the polygons and strips (PointMorphForEachTriangle), 3 point ids each, in the
/// canonical order of PointMorphCanonicalTriangles: what Core's fine level takes (MorphOptions.h,
/// GeometryOptions::triangles).
std::vector<std::uint32_t> PointMorphTrianglesOf(const PointMorphTopology& topo, std::size_t n);

/// Triangles (3 ids each) sorted by their corners as a set and each set kept once (the first's
/// orientation), so that the list does not depend on the cells' order or on how a surface was cut into
/// pieces, and a triangle that two pieces both hold counts once.
void PointMorphCanonicalTriangles(std::vector<std::uint32_t>& triangles);

/// PointMorphUsableAreas of PointMorphAreaSums.
std::vector<double> PointMorphAreasOf(const PointMorphTopology& topo, const std::vector<double>& xyz);

/**
 * The input's point normals, 3n doubles (need not be unit): its own (estimated = false) if it has
 * them, else (estimated = true) the area-weighted sums of the normals of the triangles around each
 * point (zero where no triangle touches a point), else none (empty: a point cloud).
 */
std::vector<double> PointMorphNormalsOf(
  vtkPointSet* input, const PointMorphTopology& topo, const std::vector<double>& xyz, bool& estimated);

#endif
// VTK-HeaderTest-Exclude: PointMorphMesh.h
