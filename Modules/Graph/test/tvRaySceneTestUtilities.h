/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// A graph and the rays that voted for its vertices, for the tests of the
// CenterlineGraphRayFilter subclasses: each ray's maximum lies on its
// vertex (origin = vertex - Distance x normal).
#ifndef tvRaySceneTestUtilities_h
#define tvRaySceneTestUtilities_h

#include "itkCenterlineGraphRayFilter.h"

#include <cmath>
#include <vector>

namespace tvtest
{
struct RayScene
{
  using GraphType = itk::CenterlineGraph;
  using PointSetType = itk::OrientedPointSet3;
  using RayFilterType = itk::CenterlineGraphRayFilter<PointSetType>;
  using Id = GraphType::VertexIdType;

  GraphType::Pointer                           graph{ GraphType::New() };
  PointSetType::Pointer                        points{ PointSetType::New() };
  RayFilterType::RayMaximumContainer           maxima;
  RayFilterType::RayMaximumObjectType::Pointer maximaObject{ RayFilterType::RayMaximumObjectType::New() };

  // A chain of vertices along z from z0 to z1 every 1.5 mm at (x, y), the
  // first joined to `from` when given; returns the ids.
  std::vector<Id>
  AddChain(double x, double y, double z0, double z1, double radius, Id from = Id(-1))
  {
    std::vector<Id> ids;
    for (double z = z0; z <= z1 + 1e-9; z += 1.5)
    {
      GraphType::Vertex v;
      v.Position[0] = x;
      v.Position[1] = y;
      v.Position[2] = z;
      v.Radius = radius;
      ids.push_back(graph->AddVertex(v));
      if (ids.size() > 1)
      {
        graph->AddEdge(ids[ids.size() - 2], ids.back());
      }
    }
    if (from != Id(-1))
    {
      graph->AddEdge(from, ids.front());
    }
    return ids;
  }

  // Rays towards vertex v from `count` directions in the plane
  // perpendicular to z, starting at angle a0 and `sweep` radians wide.
  void
  AddRays(Id v, unsigned int count, double a0, double sweep)
  {
    const auto & p = graph->GetVertex(v).Position;
    const double r = graph->GetVertex(v).Radius;
    for (unsigned int k = 0; k < count; ++k)
    {
      const double            a = a0 + sweep * k / count;
      PointSetType::PixelType n;
      n[0] = static_cast<float>(-std::cos(a));
      n[1] = static_cast<float>(-std::sin(a));
      n[2] = 0.0f;
      PointSetType::PointType o;
      o[0] = p[0] - r * n[0];
      o[1] = p[1] - r * n[1];
      o[2] = p[2];
      const auto id = points->GetNumberOfPoints();
      points->SetPoint(id, o);
      points->SetPointData(id, n);
      maxima.push_back(itk::RayMaximum{ 0, static_cast<float>(r), 10 });
    }
  }

  // Runs `filter` (a CenterlineGraphRayFilter with SetGridStep) on the
  // scene; threads > 0 sets its work units.
  template <typename TFilter>
  GraphType::Pointer
  Run(TFilter * filter, double gridStep, unsigned int threads = 0)
  {
    maximaObject->Set(maxima);
    filter->SetInput(graph);
    filter->SetPointSet(points);
    filter->SetRayMaxima(maximaObject);
    filter->SetGridStep(gridStep);
    if (threads > 0)
    {
      filter->SetNumberOfWorkUnits(threads);
    }
    filter->Update();
    GraphType::Pointer out = filter->GetOutput();
    out->DisconnectPipeline();
    return out;
  }
};
} // namespace tvtest

#endif
