/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvDisplaySurface.h"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkQuadricDecimation.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>

#include <stdexcept>

namespace tubevote
{
DisplaySurface
MakeDisplaySurface(vtkPolyData * surface, std::size_t maximumCells)
{
  if (surface == nullptr)
    throw std::invalid_argument("MakeDisplaySurface: no surface");
  if (maximumCells == 0)
    throw std::invalid_argument("MakeDisplaySurface: the triangle budget is 0");
  DisplaySurface out;
  vtkPoints *    points = surface->GetPoints();
  if (points == nullptr || points->GetNumberOfPoints() == 0)
    return out;

  if (surface->GetNumberOfPolys() == 0)
  {
    // A point cloud: every k-th point.
    const vtkIdType n = points->GetNumberOfPoints();
    out.inputCells = static_cast<std::size_t>(n);
    const vtkIdType step = (n + static_cast<vtkIdType>(maximumCells) - 1) / static_cast<vtkIdType>(maximumCells);
    for (vtkIdType i = 0; i < n; i += step)
    {
      double p[3];
      points->GetPoint(i, p);
      out.positions.insert(out.positions.end(), { static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]) });
    }
    return out;
  }

  vtkNew<vtkPolyData> polygons; // the polygons only (no lines or vertices)
  polygons->SetPoints(points);
  polygons->SetPolys(surface->GetPolys());
  vtkNew<vtkTriangleFilter> triangulate;
  triangulate->SetInputData(polygons);
  triangulate->PassVertsOff();
  triangulate->PassLinesOff();
  triangulate->Update();
  vtkSmartPointer<vtkPolyData> mesh = triangulate->GetOutput();
  out.inputCells = static_cast<std::size_t>(mesh->GetNumberOfPolys());
  // The reduction is a target, not a bound: aim a little below the
  // budget, and decimate again in the rare case it is still exceeded.
  for (int pass = 0; pass < 4 && static_cast<std::size_t>(mesh->GetNumberOfPolys()) > maximumCells; ++pass)
  {
    vtkNew<vtkQuadricDecimation> decimate;
    decimate->SetInputData(mesh);
    decimate->SetTargetReduction(1.0 - 0.98 * static_cast<double>(maximumCells) /
                                         static_cast<double>(mesh->GetNumberOfPolys()));
    decimate->VolumePreservationOn();
    decimate->Update();
    mesh = decimate->GetOutput();
  }

  vtkPoints * meshPoints = mesh->GetPoints();
  const vtkIdType numberOfPoints = meshPoints ? meshPoints->GetNumberOfPoints() : 0;
  out.positions.reserve(3 * static_cast<std::size_t>(numberOfPoints));
  for (vtkIdType i = 0; i < numberOfPoints; ++i)
  {
    double p[3];
    meshPoints->GetPoint(i, p);
    out.positions.insert(out.positions.end(), { static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]) });
  }
  vtkNew<vtkIdList> cell;
  vtkCellArray *    polys = mesh->GetPolys();
  out.triangles.reserve(3 * static_cast<std::size_t>(polys->GetNumberOfCells()));
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    polys->GetCellAtId(c, cell);
    if (cell->GetNumberOfIds() != 3)
      continue;
    for (vtkIdType k = 0; k < 3; ++k)
      out.triangles.push_back(static_cast<std::uint32_t>(cell->GetId(k)));
  }
  if (out.triangles.size() / 3 > maximumCells)
    out.triangles.resize(3 * maximumCells); // never reached in practice; the budget holds
  return out;
}
} // namespace tubevote
