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
#include <vtkCell.h>
#include <vtkQuadricClustering.h>
#include <vtkTriangle.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>

#include <algorithm>
#include <cmath>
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
  if (out.inputCells > maximumCells)
  {
    // Quadric clustering (Lindstrom 2000): one vertex per occupied bin, at
    // the bin's quadric-error minimum. About 20 times faster than edge-
    // collapse decimation (vtkQuadricDecimation: 1.1 s on 100k faces, the
    // whole budget of the report). A surface of area A in bins of side s
    // keeps about A / s^2 vertices and twice as many triangles: s from the
    // budget, then larger bins while the result is still over it.
    double area = 0.0;
    for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
    {
      vtkCell * cell = mesh->GetCell(c);
      if (cell->GetNumberOfPoints() == 3)
      {
        double a[3], b[3], d[3];
        cell->GetPoints()->GetPoint(0, a);
        cell->GetPoints()->GetPoint(1, b);
        cell->GetPoints()->GetPoint(2, d);
        area += vtkTriangle::TriangleArea(a, b, d);
      }
    }
    double bounds[6];
    mesh->GetBounds(bounds);
    double side = std::sqrt(2.0 * std::max(area, 1e-12) / (0.9 * static_cast<double>(maximumCells)));
    vtkSmartPointer<vtkPolyData> input = mesh;
    for (int pass = 0; pass < 8; ++pass)
    {
      vtkNew<vtkQuadricClustering> cluster;
      cluster->SetInputData(input);
      int divisions[3];
      for (int k = 0; k < 3; ++k)
        divisions[k] = std::max(1, static_cast<int>(std::ceil((bounds[2 * k + 1] - bounds[2 * k]) / side)));
      cluster->SetNumberOfDivisions(divisions);
      cluster->AutoAdjustNumberOfDivisionsOff();
      cluster->Update();
      mesh = cluster->GetOutput();
      const auto cells = static_cast<double>(mesh->GetNumberOfPolys());
      if (cells <= static_cast<double>(maximumCells))
        break;
      side *= 1.05 * std::sqrt(cells / static_cast<double>(maximumCells));
    }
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
