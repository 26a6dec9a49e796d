/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvDisplaySurface_h
#define tvDisplaySurface_h

#include <cstddef>
#include <cstdint>
#include <vector>

class vtkPolyData;

namespace tubevote
{
/** \brief A surface small enough to show in a web page: at most a fixed
 * number of triangles (or points, for a point cloud).
 *
 * MakeDisplaySurface() triangulates the polygons of a surface and, above
 * the budget, decimates it by quadric clustering (vtkQuadricClustering,
 * bins sized from the surface's area so that the triangle count falls
 * under the budget; tubes much wider than a bin keep their shape); a
 * surface without polygons (a
 * point cloud) keeps every k-th point up to the budget. Coordinates are
 * physical (mm), as the input.
 * - positions: x y z per vertex; triangles: three vertex ids per triangle
 *   (empty for points);
 * - inputCells: the input's triangles (or points), for the page's note.
 * \sa MakeDisplaySurface
 * \ingroup TubeVoteReport */
struct DisplaySurface
{
  std::vector<float>         positions;
  std::vector<std::uint32_t> triangles;
  std::size_t                inputCells{ 0 };
  bool
  IsPoints() const
  {
    return triangles.empty();
  }
};

/** The display surface of \a surface with at most \a maximumCells
 * triangles (default 40,000: about 1.2 MB in the page). Throws
 * std::invalid_argument for a null surface or a zero budget. */
DisplaySurface
MakeDisplaySurface(vtkPolyData * surface, std::size_t maximumCells = 40000);
} // namespace tubevote

#endif
