/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// CenterlineGraphSurfaceCenteringFilter on sampled tube surfaces with a
// known axis: an off-axis chain moves onto the axis of a round tube and
// onto the medial segment of a stadium-shaped one (its inscribed circles);
// a half-seen tube, a junction, a move below the minimum and a lone chain
// stay; the result does not depend on the threads.

#include "itkCenterlineGraphSurfaceCenteringFilter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace
{
using PointSetType = itk::OrientedPointSet3;
using FilterType = itk::CenterlineGraphSurfaceCenteringFilter<PointSetType>;
using GraphType = itk::CenterlineGraph;
using Id = GraphType::VertexIdType;

constexpr double Pi = 3.14159265358979323846;

/** Surface points of a tube along z (z in [0, 20], every 0.25 mm): the
 * cross-section's boundary given by `boundary(angle)` -> (x, y), every 5
 * degrees of the angles in [a0, a1). */
PointSetType::Pointer
Surface(const std::function<std::array<double, 2>(double)> & boundary, double a0 = 0.0, double a1 = 2.0 * Pi)
{
  auto points = PointSetType::New();
  for (double z = 0.0; z <= 20.0; z += 0.25)
  {
    for (double a = a0; a < a1 - 1e-9; a += Pi / 36.0)
    {
      const auto              xy = boundary(a);
      PointSetType::PointType p;
      p[0] = xy[0];
      p[1] = xy[1];
      p[2] = z;
      PointSetType::PixelType n;
      n.Fill(0.0f);
      const auto id = points->GetNumberOfPoints();
      points->SetPoint(id, p);
      points->SetPointData(id, n);
    }
  }
  return points;
}

std::array<double, 2>
Circle(double a)
{
  return { { 2.0 * std::cos(a), 2.0 * std::sin(a) } };
}

/** A chain along z from 3 to 17 mm every 1 mm at (x, y), radius r. */
GraphType::Pointer
Chain(double x, double y, double r)
{
  auto graph = GraphType::New();
  for (double z = 3.0; z <= 17.0 + 1e-9; z += 1.0)
  {
    GraphType::Vertex v;
    v.Position[0] = x;
    v.Position[1] = y;
    v.Position[2] = z;
    v.Radius = r;
    const Id id = graph->AddVertex(v);
    if (id > 0)
    {
      graph->AddEdge(id - 1, id);
    }
  }
  return graph;
}

GraphType::Pointer
Center(const GraphType * graph, const PointSetType * points, FilterType * filter, unsigned int threads = 0)
{
  filter->SetInput(graph);
  filter->SetPointSet(points);
  filter->SetGridStep(0.25);
  if (threads > 0)
  {
    filter->SetNumberOfWorkUnits(threads);
  }
  filter->Update();
  GraphType::Pointer out = filter->GetOutput();
  out->DisconnectPipeline();
  return out;
}
} // namespace

TEST(CenterlineGraphSurfaceCenteringFilter, AnOffAxisChainMovesOntoTheAxis)
{
  const auto surface = Surface(Circle);
  const auto graph = Chain(0.6, -0.3, 2.0); // 0.34 r off
  auto       filter = FilterType::New();
  const auto out = Center(graph, surface, filter);
  EXPECT_EQ(filter->GetNumberOfMovedVertices(), graph->GetNumberOfVertices());
  for (const auto & v : out->GetVertices())
  {
    EXPECT_LT(std::hypot(v.Position[0], v.Position[1]), 0.05) << v.Position;
    EXPECT_DOUBLE_EQ(v.Radius, 2.0);
  }
  EXPECT_EQ(out->GetEdges(), graph->GetEdges());
}

TEST(CenterlineGraphSurfaceCenteringFilter, AStadiumGoesToItsInscribedCircle)
{
  // Two half circles of radius 2 at x = 0 and x = 3, joined by straight
  // sides: the largest inscribed circle has radius 2 and its centre
  // anywhere on the segment x in [0, 3], y = 0 (the samples make it
  // unique, somewhere on it): from (1.5, 0.8) the vertices go there.
  const auto stadium = [](double a) -> std::array<double, 2> {
    const double c = std::cos(a), s = std::sin(a);
    // The boundary point in direction a from (1.5, 0) (a ray-cast on the stadium).
    const double straight = std::abs(s) > 1e-9 ? 2.0 / std::abs(s) : 1e9;
    double       t = straight;
    if (std::abs(1.5 + t * c - 1.5) > 1.5) // on a half circle
    {
      const double cx = c > 0 ? 3.0 : 0.0;
      const double b = (1.5 - cx) * c, q = (1.5 - cx) * (1.5 - cx) - 4.0;
      t = -b + std::sqrt(b * b - q);
    }
    return { { 1.5 + t * c, t * s } };
  };
  const auto surface = Surface(stadium);
  auto       filter = FilterType::New();
  const auto out = Center(Chain(1.5, 0.8, 2.0), surface, filter);
  ASSERT_EQ(filter->GetNumberOfMovedVertices(), out->GetNumberOfVertices());
  for (const auto & v : out->GetVertices())
  {
    // On the medial segment, where every circle of radius 2 fits.
    EXPECT_NEAR(v.Position[1], 0.0, 0.08) << v.Position;
    EXPECT_GE(v.Position[0], -0.05) << v.Position;
    EXPECT_LE(v.Position[0], 3.05) << v.Position;
  }
}

TEST(CenterlineGraphSurfaceCenteringFilter, AHalfSeenTubeAJunctionAndSmallMovesStay)
{
  // One-sided scan: the points of half the circle only.
  {
    const auto half = Surface(Circle, 0.0, Pi);
    auto       filter = FilterType::New();
    const auto graph = Chain(0.6, 0.0, 2.0);
    const auto out = Center(graph, half, filter);
    EXPECT_EQ(filter->GetNumberOfMovedVertices(), 0u);
    EXPECT_EQ(out->GetVertices()[3].Position, graph->GetVertices()[3].Position);
  }
  // 0.05 r off: below MinimumDisplacementFactor (0.1).
  {
    auto       filter = FilterType::New();
    const auto out = Center(Chain(0.1, 0.0, 2.0), Surface(Circle), filter);
    EXPECT_EQ(filter->GetNumberOfMovedVertices(), 0u);
  }
  // A junction (degree 3) stays; its neighbours move.
  {
    auto graph = Chain(0.6, 0.0, 2.0);
    GraphType::Vertex side;
    side.Position[0] = 5.0;
    side.Position[2] = 10.0;
    side.Radius = 1.0;
    graph->AddEdge(7, graph->AddVertex(side));
    auto       filter = FilterType::New();
    const auto out = Center(graph, Surface(Circle), filter);
    EXPECT_EQ(out->GetVertices()[7].Position, graph->GetVertices()[7].Position);
    EXPECT_LT(std::hypot(out->GetVertices()[3].Position[0], out->GetVertices()[3].Position[1]), 0.05);
  }
}

TEST(CenterlineGraphSurfaceCenteringFilter, ResultDoesNotDependOnTheThreads)
{
  const auto surface = Surface(Circle);
  const auto graph = Chain(0.7, 0.4, 2.0);
  auto       f1 = FilterType::New();
  auto       f2 = FilterType::New();
  const auto a = Center(graph, surface, f1, 1);
  const auto b = Center(graph, surface, f2, 2);
  for (Id v = 0; v < a->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(a->GetVertex(v).Position, b->GetVertex(v).Position);
  }
}

TEST(CenterlineGraphSurfaceCenteringFilter, BadParametersAreRefused)
{
  const auto surface = Surface(Circle);
  const auto graph = Chain(0.6, 0.0, 2.0);
  {
    auto filter = FilterType::New();
    filter->SetInput(graph);
    filter->SetPointSet(surface);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject); // no GridStep
  }
  {
    auto filter = FilterType::New();
    filter->SetMinimumDisplacementFactor(2.0); // above the maximum
    EXPECT_THROW(Center(graph, surface, filter), itk::ExceptionObject);
  }
  {
    auto filter = FilterType::New();
    filter->SetMinimumNumberOfPoints(2);
    EXPECT_THROW(Center(graph, surface, filter), itk::ExceptionObject);
  }
}
