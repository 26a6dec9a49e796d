/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphRayRefinementFilter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using PointSetType = itk::OrientedPointSet3;
using FilterType = itk::CenterlineGraphRayRefinementFilter<PointSetType>;
using Id = GraphType::VertexIdType;

constexpr double Pi = 3.14159265358979323846;
constexpr double WallRadius = 3.0;

// Wall samples of the cylinder of radius 3 mm around the z axis, z in
// [0, 20] mm every 0.25 mm, at angles 0 + k x step for k < count, inward
// normals; each ray's maximum is on the axis (Distance = 3).
struct Rays
{
  PointSetType::Pointer          points{ PointSetType::New() };
  FilterType::RayMaximumObjectType::Pointer maxima{ FilterType::RayMaximumObjectType::New() };
};

Rays
MakeCylinderRays(double firstAngle, double angleStep, unsigned int count)
{
  Rays                  rays;
  FilterType::RayMaximumContainer maxima;
  PointSetType::PointIdentifier   id = 0;
  for (int iz = 0; iz <= 80; ++iz)
  {
    for (unsigned int k = 0; k < count; ++k, ++id)
    {
      const double           a = firstAngle + k * angleStep;
      PointSetType::PointType p;
      p[0] = WallRadius * std::cos(a);
      p[1] = WallRadius * std::sin(a);
      p[2] = 0.25 * iz;
      PointSetType::PixelType n;
      n[0] = static_cast<float>(-std::cos(a));
      n[1] = static_cast<float>(-std::sin(a));
      n[2] = 0.0f;
      rays.points->SetPoint(id, p);
      rays.points->SetPointData(id, n);
      maxima.push_back(itk::RayMaximum{ 0, static_cast<float>(WallRadius), 10 });
    }
  }
  rays.maxima->Set(maxima);
  return rays;
}

// A chain of vertices at z = 2, 4, ..., 18 mm, off the axis by (dx, dy)
// plus a small per-vertex wobble, radius 3.
GraphType::Pointer
MakeChain(double dx, double dy, double wobble = 0.0)
{
  auto g = GraphType::New();
  for (int i = 0; i < 9; ++i)
  {
    GraphType::Vertex v;
    v.Position[0] = dx + wobble * ((i % 3) - 1);
    v.Position[1] = dy - wobble * ((i % 2) - 0.5);
    v.Position[2] = 2.0 + 2.0 * i;
    v.Radius = WallRadius;
    v.Confidence = 0.1 * i;
    g->AddVertex(v);
    if (i > 0)
    {
      g->AddEdge(i - 1, i);
    }
  }
  return g;
}

double
DistanceToAxis(const GraphType::Vertex & v)
{
  return std::hypot(v.Position[0], v.Position[1]);
}

GraphType::Pointer
Refine(const GraphType * graph, const Rays & rays, FilterType * filter)
{
  filter->SetInput(graph);
  filter->SetPointSet(rays.points);
  filter->SetRayMaxima(rays.maxima);
  filter->Update();
  auto out = GraphType::New();
  out->DeepCopy(filter->GetOutput());
  return out;
}
} // namespace

TEST(CenterlineGraphRayRefinementFilter, MovesVerticesOffTheGridOntoTheAxis)
{
  // Rays from all around: every vertex, endpoints included, lands on the
  // axis, from up to 0.7 mm (0.7 grid steps) off it.
  const Rays rays = MakeCylinderRays(0.0, 2.0 * Pi / 24, 24);
  const auto graph = MakeChain(0.4, -0.3, 0.15);
  auto       filter = FilterType::New();
  filter->SetGridStep(1.0);
  filter->SetRayCentreNoise(0.0);
  filter->SetSmoothingIterations(0);
  const auto out = Refine(graph, rays, filter);
  ASSERT_EQ(out->GetNumberOfVertices(), graph->GetNumberOfVertices());
  EXPECT_EQ(out->GetEdges(), graph->GetEdges());
  EXPECT_EQ(filter->GetNumberOfMovedVertices(), 9u);
  for (Id v = 0; v < out->GetNumberOfVertices(); ++v)
  {
    // The wobble tilts the tangents a little, and in a tilted plane the
    // point nearest to the rays is not quite on the axis (the rays at other
    // heights pull it along z): within 15 % of the offset.
    EXPECT_GT(DistanceToAxis(graph->GetVertex(v)), 0.25);
    EXPECT_LT(DistanceToAxis(out->GetVertex(v)), 0.15 * DistanceToAxis(graph->GetVertex(v))) << "vertex " << v;
    EXPECT_NEAR(out->GetVertex(v).Position[2], graph->GetVertex(v).Position[2], 0.1);
    EXPECT_EQ(out->GetVertex(v).Radius, graph->GetVertex(v).Radius);
    EXPECT_EQ(out->GetVertex(v).Confidence, graph->GetVertex(v).Confidence);
  }

  // A straight chain off the axis by a constant offset lands exactly on it,
  // z unchanged, with the default smoothing of the displacements too.
  auto       smoothing = FilterType::New();
  smoothing->SetGridStep(1.0);
  smoothing->SetRayCentreNoise(0.0);
  const auto straight = MakeChain(0.4, -0.3);
  const auto out2 = Refine(straight, rays, smoothing);
  for (Id v = 0; v < out2->GetNumberOfVertices(); ++v)
  {
    EXPECT_LT(DistanceToAxis(out2->GetVertex(v)), 1e-6) << "vertex " << v;
    EXPECT_DOUBLE_EQ(out2->GetVertex(v).Position[2], straight->GetVertex(v).Position[2]);
  }
}

TEST(CenterlineGraphRayRefinementFilter, OneSidedRaysMoveAcrossThemButNotAlong)
{
  // A one-sided scan: rays from a 20-degree arc around +x, all nearly along
  // -x. The offset across them (y) is corrected exactly; the offset along
  // them (x) is left alone, as the rays cannot tell it.
  const Rays rays = MakeCylinderRays(-10.0 * Pi / 180.0, 1.0 * Pi / 180.0, 21);
  const auto graph = MakeChain(0.4, -0.5);
  auto       filter = FilterType::New();
  filter->SetGridStep(1.0);
  filter->SetRayCentreNoise(0.0);
  const auto out = Refine(graph, rays, filter);
  for (Id v = 0; v < out->GetNumberOfVertices(); ++v)
  {
    EXPECT_NEAR(out->GetVertex(v).Position[1], 0.0, 1e-6) << "vertex " << v;
    EXPECT_NEAR(out->GetVertex(v).Position[0], 0.4, 1e-6) << "vertex " << v;
  }
}

TEST(CenterlineGraphRayRefinementFilter, JunctionsFarRaysAndTheCapStay)
{
  const Rays rays = MakeCylinderRays(0.0, 2.0 * Pi / 24, 24);
  // A spur at vertex 4 makes it a junction; the spur's end (20, 0, 10) is
  // far from every ray maximum.
  auto graph = MakeChain(0.8, 0.0);
  GraphType::Vertex far;
  far.Position[0] = 20.0;
  far.Position[2] = 10.0;
  const Id farId = graph->AddVertex(far);
  graph->AddEdge(4, farId);

  auto filter = FilterType::New();
  filter->SetGridStep(1.0);
  filter->SetRayCentreNoise(0.0);
  filter->SetMaximumDisplacement(0.5);
  filter->SetSmoothingIterations(0);
  const auto out = Refine(graph, rays, filter);
  EXPECT_EQ(out->GetVertex(4).Position, graph->GetVertex(4).Position);
  EXPECT_EQ(out->GetVertex(farId).Position, graph->GetVertex(farId).Position);
  EXPECT_EQ(filter->GetNumberOfMovedVertices(), 8u);
  for (Id v = 0; v < 9; ++v)
  {
    if (v != 4)
    {
      // 0.8 mm off, capped at 0.5 mm of move.
      EXPECT_NEAR(DistanceToAxis(out->GetVertex(v)), 0.3, 1e-6) << "vertex " << v;
    }
  }
  EXPECT_NEAR(filter->GetMedianDisplacement(), 0.5, 1e-9);

  // Rays captured only within 0.1 mm of a vertex: their maxima (on the
  // axis) are 0.8 mm away, so nothing moves.
  filter->SetCaptureDistance(0.1);
  const auto untouched = Refine(graph, rays, filter);
  EXPECT_EQ(filter->GetNumberOfMovedVertices(), 0u);
  for (Id v = 0; v < graph->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(untouched->GetVertex(v).Position, graph->GetVertex(v).Position);
  }
}

TEST(CenterlineGraphRayRefinementFilter, OutliersOfANeighbouringBranchHardlyPull)
{
  // The axis rays, plus a sixth as many rays of another tube whose lines
  // pass 1.9 mm from the axis; with the Cauchy reweighting the vertices end
  // up much nearer the axis than the plain least-squares point.
  Rays rays = MakeCylinderRays(0.0, 2.0 * Pi / 24, 24);
  auto maxima = rays.maxima->Get();
  auto id = rays.points->GetNumberOfPoints();
  for (int k = 0; k < 4 * 81; ++k, ++id)
  {
    PointSetType::PointType p;
    p[0] = 5.0;
    p[1] = 1.9;
    p[2] = 0.25 * (k / 4);
    PointSetType::PixelType n;
    n[0] = -1.0f;
    n[1] = 0.0f;
    n[2] = 0.0f;
    rays.points->SetPoint(id, p);
    rays.points->SetPointData(id, n);
    maxima.push_back(itk::RayMaximum{ 0, 5.0f, 10 });
  }
  rays.maxima->Set(maxima);
  const auto graph = MakeChain(0.3, 0.3);

  auto plain = FilterType::New();
  plain->SetGridStep(1.0);
  plain->SetRayCentreNoise(0.0);
  plain->SetNumberOfIterations(1);
  plain->SetSmoothingIterations(0);
  auto robust = FilterType::New();
  robust->SetGridStep(1.0);
  robust->SetRayCentreNoise(0.0);
  robust->SetSmoothingIterations(0);
  const auto a = Refine(graph, rays, plain);
  const auto b = Refine(graph, rays, robust);
  double     worstPlain = 0.0, worstRobust = 0.0;
  for (Id v = 0; v < graph->GetNumberOfVertices(); ++v)
  {
    worstPlain = std::max(worstPlain, DistanceToAxis(a->GetVertex(v)));
    worstRobust = std::max(worstRobust, DistanceToAxis(b->GetVertex(v)));
  }
  EXPECT_GT(worstPlain, 0.1);
  EXPECT_LT(worstRobust, 0.5 * worstPlain);
}

TEST(CenterlineGraphRayRefinementFilter, ThickTubesOnFineGridsMoveLess)
{
  // The default RayCentreNoise 0.2 blends the rays' centre with the
  // barycentre: a radius of 3 grid steps keeps 1 / (1 + 0.6^2) of the move;
  // a radius of 15 grid steps (grid 0.2 mm) 1 / (1 + 3^2).
  const Rays rays = MakeCylinderRays(0.0, 2.0 * Pi / 24, 24);
  const auto graph = MakeChain(0.4, -0.3);
  for (const double h : { 1.0, 0.2 })
  {
    auto filter = FilterType::New();
    filter->SetGridStep(h);
    filter->SetCaptureDistance(2.0);
    filter->SetMaximumDisplacement(1.0);
    EXPECT_EQ(filter->GetRayCentreNoise(), 0.2);
    const auto   out = Refine(graph, rays, filter);
    const double ratio = 0.2 * WallRadius / h;
    const double kept = 1.0 / (1.0 + ratio * ratio);
    for (Id v = 0; v < out->GetNumberOfVertices(); ++v)
    {
      EXPECT_NEAR(DistanceToAxis(out->GetVertex(v)), 0.5 * (1.0 - kept), 1e-6) << "h " << h << ", vertex " << v;
    }
  }
  // Without GridStep the blend has no scale.
  auto filter = FilterType::New();
  filter->SetCaptureDistance(2.0);
  filter->SetMaximumDisplacement(1.0);
  filter->SetInput(graph);
  filter->SetPointSet(rays.points);
  filter->SetRayMaxima(rays.maxima);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetRayCentreNoise(0.0);
  EXPECT_NO_THROW(filter->Update());
}

TEST(CenterlineGraphRayRefinementFilter, ResultDoesNotDependOnTheThreads)
{
  const Rays rays = MakeCylinderRays(0.1, 2.0 * Pi / 17, 17);
  const auto graph = MakeChain(0.35, 0.2, 0.2);
  auto       one = FilterType::New();
  one->SetGridStep(1.0);
  one->SetRayCentreNoise(0.0);
  one->SetNumberOfWorkUnits(1);
  auto many = FilterType::New();
  many->SetGridStep(1.0);
  many->SetRayCentreNoise(0.0);
  many->SetNumberOfWorkUnits(7);
  const auto a = Refine(graph, rays, one);
  const auto b = Refine(graph, rays, many);
  for (Id v = 0; v < graph->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(a->GetVertex(v).Position, b->GetVertex(v).Position) << "vertex " << v;
  }
}

TEST(CenterlineGraphRayRefinementFilter, Preconditions)
{
  const Rays rays = MakeCylinderRays(0.0, 2.0 * Pi / 8, 8);
  const auto graph = MakeChain(0.0, 0.0);
  {
    // No GridStep and no explicit distances.
    auto filter = FilterType::New();
    filter->SetInput(graph);
    filter->SetPointSet(rays.points);
    filter->SetRayMaxima(rays.maxima);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
    filter->SetCaptureDistance(2.0);
    filter->SetMaximumDisplacement(1.0);
    filter->SetRayCentreNoise(0.0);
    EXPECT_NO_THROW(filter->Update());
    filter->SetMinimumDirectionWeight(1.5);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    // One ray maximum short.
    auto maxima = FilterType::RayMaximumObjectType::New();
    auto list = rays.maxima->Get();
    list.pop_back();
    maxima->Set(list);
    auto filter = FilterType::New();
    filter->SetGridStep(1.0);
    filter->SetInput(graph);
    filter->SetPointSet(rays.points);
    filter->SetRayMaxima(maxima);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    // No point set.
    auto filter = FilterType::New();
    filter->SetGridStep(1.0);
    filter->SetInput(graph);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
}
