/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphSmoothingFilter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using FilterType = itk::CenterlineGraphSmoothingFilter;
using Id = GraphType::VertexIdType;

Id
AddPoint(GraphType * g, double x, double y, double radius = 1.0)
{
  GraphType::Vertex v;
  v.Position[0] = x;
  v.Position[1] = y;
  v.Radius = radius;
  return g->AddVertex(v);
}

// Zig-zag (i, i % 2) for i = 0..10, radii alternating 1 and 2; endpoints on y = 0.
GraphType::Pointer
MakeZigZag()
{
  auto g = GraphType::New();
  for (int i = 0; i <= 10; ++i)
  {
    AddPoint(g, i, i % 2, 1.0 + i % 2);
    if (i > 0)
    {
      g->AddEdge(i - 1, i);
    }
  }
  return g;
}

// Largest distance from the line y = 0 (the chord between the endpoints).
double
MaxDeviation(const GraphType * g)
{
  double m = 0.0;
  for (const auto & v : g->GetVertices())
  {
    m = std::max(m, std::abs(v.Position[1]));
  }
  return m;
}

GraphType::Pointer
RunFilter(const GraphType * input, FilterType * filter)
{
  filter->SetInput(input);
  filter->Update();
  return filter->GetOutput();
}
} // namespace

TEST(CenterlineGraphSmoothingFilter, ZigZagBecomesStraighterWithFixedEnds)
{
  auto input = MakeZigZag();
  auto filter = FilterType::New();
  auto out = RunFilter(input, filter);
  EXPECT_DOUBLE_EQ(MaxDeviation(input), 1.0);
  EXPECT_LT(MaxDeviation(out), 0.75);
  EXPECT_LT(out->GetTotalLength(), input->GetTotalLength());
  // Endpoints exactly fixed.
  EXPECT_EQ(out->GetVertex(0).Position, input->GetVertex(0).Position);
  EXPECT_EQ(out->GetVertex(10).Position, input->GetVertex(10).Position);
  EXPECT_EQ(out->GetVertex(0).Radius, input->GetVertex(0).Radius);
  // Topology unchanged.
  EXPECT_EQ(out->GetEdges(), input->GetEdges());

  // More iterations: straighter still.
  filter->SetNumberOfIterations(50);
  filter->Update();
  EXPECT_LT(MaxDeviation(filter->GetOutput()), 0.2);
  EXPECT_EQ(filter->GetOutput()->GetVertex(10).Position, input->GetVertex(10).Position);
}

TEST(CenterlineGraphSmoothingFilter, OneIterationIsTheExactLaplacianStep)
{
  auto input = MakeZigZag();
  auto filter = FilterType::New();
  filter->SetNumberOfIterations(1);
  filter->SetRelaxation(0.5);
  auto out = RunFilter(input, filter);
  // Odd vertex (y = 1, neighbours y = 0): 1 + 0.5 * (0 - 1) = 0.5.
  EXPECT_DOUBLE_EQ(out->GetVertex(3).Position[1], 0.5);
  // Even interior vertex (y = 0, neighbours y = 1): 0.5 * 1 = 0.5.
  EXPECT_DOUBLE_EQ(out->GetVertex(4).Position[1], 0.5);
  EXPECT_DOUBLE_EQ(out->GetVertex(4).Position[0], 4.0);
  // Radius: 1 + 0.5 * (2 - 1) = 1.5.
  EXPECT_DOUBLE_EQ(out->GetVertex(4).Radius, 1.5);

  filter->SmoothRadiusOff();
  filter->Update();
  EXPECT_DOUBLE_EQ(filter->GetOutput()->GetVertex(4).Radius, 1.0);
  EXPECT_DOUBLE_EQ(filter->GetOutput()->GetVertex(4).Position[1], 0.5);

  filter->SetNumberOfIterations(0);
  filter->Update();
  for (Id i = 0; i <= 10; ++i)
  {
    EXPECT_EQ(filter->GetOutput()->GetVertex(i).Position, input->GetVertex(i).Position);
  }
}

TEST(CenterlineGraphSmoothingFilter, JunctionStaysFixed)
{
  // Y with a junction at (0.3, 0.2) and bent arms.
  auto     g = GraphType::New();
  const Id j = AddPoint(g, 0.3, 0.2);
  const double arms[3][2] = { { 1, 0 }, { -0.5, 0.86 }, { -0.5, -0.86 } };
  for (const auto & a : arms)
  {
    Id prev = j;
    for (int k = 1; k <= 5; ++k)
    {
      const double wobble = (k % 2) ? 0.3 : -0.3;
      const Id     v = AddPoint(g, 0.3 + k * a[0] - wobble * a[1], 0.2 + k * a[1] + wobble * a[0]);
      g->AddEdge(prev, v);
      prev = v;
    }
  }
  auto filter = FilterType::New();
  filter->SetNumberOfIterations(10);
  auto out = RunFilter(g, filter);
  EXPECT_EQ(out->GetVertex(j).Position, g->GetVertex(j).Position);
  for (const Id e : g->GetEndpoints())
  {
    EXPECT_EQ(out->GetVertex(e).Position, g->GetVertex(e).Position);
  }
  EXPECT_LT(out->GetTotalLength(), g->GetTotalLength());
  EXPECT_EQ(out->GetJunctions(), GraphType::VertexIdList{ j });
}

TEST(CenterlineGraphSmoothingFilter, RingStaysRing)
{
  auto      g = GraphType::New();
  const int n = 24;
  for (int i = 0; i < n; ++i)
  {
    AddPoint(g, 10 * std::cos(2 * M_PI * i / n), 10 * std::sin(2 * M_PI * i / n));
  }
  for (int i = 0; i < n; ++i)
  {
    g->AddEdge(i, (i + 1) % n);
  }
  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(out->GetNumberOfCycles(), 1u);
  EXPECT_EQ(out->GetEdges(), g->GetEdges());
  ASSERT_EQ(out->GetBranches().size(), 1u);
  // No vertex is fixed, so it shrinks uniformly: each step scales the radius
  // by 1 - relaxation * (1 - cos(2 pi / n)).
  const double r0 = out->GetVertex(0).Position.GetVectorFromOrigin().GetNorm();
  EXPECT_NEAR(r0, 10.0 * std::pow(1.0 - 0.5 * (1.0 - std::cos(2 * M_PI / n)), 3), 1e-9);
  for (Id i = 0; i < static_cast<Id>(n); ++i)
  {
    EXPECT_NEAR(out->GetVertex(i).Position.GetVectorFromOrigin().GetNorm(), r0, 1e-9);
  }
}

TEST(CenterlineGraphSmoothingFilter, BadRelaxationThrows)
{
  auto filter = FilterType::New();
  filter->SetInput(MakeZigZag());
  filter->SetRelaxation(1.5);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetRelaxation(-0.1);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}
