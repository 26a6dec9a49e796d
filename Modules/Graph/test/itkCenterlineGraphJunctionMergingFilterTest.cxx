/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphJunctionMergingFilter.h"
#include "itkCenterlineGraphSpurPruningFilter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using FilterType = itk::CenterlineGraphJunctionMergingFilter;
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

// Adds an arm of 3 unit-ish steps from `at` along (dx, dy).
void
AddArm(GraphType * g, Id at, double dx, double dy)
{
  Id prev = at;
  for (int k = 1; k <= 3; ++k)
  {
    const Id v = AddPoint(g, g->GetVertex(at).Position[0] + k * dx, g->GetVertex(at).Position[1] + k * dy);
    g->AddEdge(prev, v);
    prev = v;
  }
}

// H shape: junction A at the origin with arms up-left and down-left, junction
// B at (gap, 0) with arms up-right and down-right, joined by a crossbar that has
// `inner` evenly spaced inner vertices.
GraphType::Pointer
MakeH(double gap, int inner = 0, double radiusB = 1.0)
{
  auto     g = GraphType::New();
  const Id a = AddPoint(g, 0, 0);
  const Id b = AddPoint(g, gap, 0, radiusB);
  AddArm(g, a, -1, 1);
  AddArm(g, a, -1, -1);
  AddArm(g, b, 1, 1);
  AddArm(g, b, 1, -1);
  Id prev = a;
  for (int k = 1; k <= inner; ++k)
  {
    const Id v = AddPoint(g, gap * k / (inner + 1), 0);
    g->AddEdge(prev, v);
    prev = v;
  }
  g->AddEdge(prev, b);
  return g;
}

GraphType::Pointer
RunFilter(const GraphType * input, FilterType * filter)
{
  filter->SetInput(input);
  filter->Update();
  return filter->GetOutput();
}
} // namespace

TEST(CenterlineGraphJunctionMergingFilter, CloseJunctionsOfHMergeIntoDegreeFour)
{
  auto input = MakeH(0.5); // 0.5 r apart
  ASSERT_EQ(input->GetJunctions().size(), 2u);
  auto filter = FilterType::New();
  auto out = RunFilter(input, filter);
  EXPECT_EQ(filter->GetNumberOfMergedJunctions(), 1u);
  EXPECT_EQ(out->GetNumberOfVertices(), 13u);
  EXPECT_EQ(out->GetNumberOfEdges(), 12u);
  const auto junctions = out->GetJunctions();
  ASSERT_EQ(junctions.size(), 1u);
  EXPECT_EQ(junctions[0], 0u); // the lower id keeps its slot
  EXPECT_EQ(out->GetDegree(junctions[0]), 4u);
  const auto & p = out->GetVertex(junctions[0]).Position;
  EXPECT_DOUBLE_EQ(p[0], 0.25);
  EXPECT_DOUBLE_EQ(p[1], 0.0);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_EQ(out->GetNumberOfCycles(), 0u);
  EXPECT_EQ(out->GetBranches().size(), 4u);
  EXPECT_EQ(out->GetEndpoints().size(), 4u);
}

TEST(CenterlineGraphJunctionMergingFilter, CrossbarInnerVerticesCollapseAndRadiusIsMax)
{
  auto input = MakeH(0.9, 2, 1.2); // crossbar length 0.9 < 1.0 * max(1, 1.2)
  ASSERT_EQ(input->GetNumberOfVertices(), 16u);
  auto filter = FilterType::New();
  auto out = RunFilter(input, filter);
  EXPECT_EQ(filter->GetNumberOfMergedJunctions(), 1u);
  EXPECT_EQ(out->GetNumberOfVertices(), 13u);
  ASSERT_EQ(out->GetJunctions().size(), 1u);
  const auto & v = out->GetVertex(out->GetJunctions()[0]);
  EXPECT_DOUBLE_EQ(v.Position[0], 0.45);
  EXPECT_DOUBLE_EQ(v.Radius, 1.2);
  EXPECT_EQ(out->GetDegree(out->GetJunctions()[0]), 4u);
  // Arm tips did not move.
  for (const Id e : out->GetEndpoints())
  {
    EXPECT_DOUBLE_EQ(std::abs(out->GetVertex(e).Position[1]), 3.0);
  }
}

TEST(CenterlineGraphJunctionMergingFilter, FarJunctionsStay)
{
  auto input = MakeH(3.0, 2); // crossbar 3 r
  auto filter = FilterType::New();
  auto out = RunFilter(input, filter);
  EXPECT_EQ(filter->GetNumberOfMergedJunctions(), 0u);
  EXPECT_EQ(out->GetNumberOfVertices(), input->GetNumberOfVertices());
  EXPECT_EQ(out->GetEdges(), input->GetEdges());
  EXPECT_EQ(out->GetJunctions().size(), 2u);

  filter->SetMergeDistanceFactor(3.5); // now 3.0 < 3.5
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfMergedJunctions(), 1u);
  EXPECT_EQ(filter->GetOutput()->GetJunctions().size(), 1u);
}

TEST(CenterlineGraphJunctionMergingFilter, ThreeCloseJunctionsMergeTransitively)
{
  // Junctions 0, 1, 2 on a short chain 0-1-2 (0.4 apart), each with two arms.
  auto g = GraphType::New();
  for (int i = 0; i < 3; ++i)
  {
    AddPoint(g, 0.4 * i, 0);
  }
  g->AddEdge(0, 1);
  g->AddEdge(1, 2);
  AddArm(g, 0, -1, 1);
  AddArm(g, 0, -1, -1);
  AddArm(g, 1, 0, 1);
  AddArm(g, 1, 0, -1);
  AddArm(g, 2, 1, 1);
  AddArm(g, 2, 1, -1);
  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfMergedJunctions(), 2u);
  ASSERT_EQ(out->GetJunctions().size(), 1u);
  const Id j = out->GetJunctions()[0];
  EXPECT_EQ(out->GetDegree(j), 6u);
  EXPECT_NEAR(out->GetVertex(j).Position[0], 0.4, 1e-12);
  EXPECT_EQ(out->GetNumberOfVertices(), 19u);
  EXPECT_EQ(out->GetNumberOfCycles(), 0u);
}

TEST(CenterlineGraphJunctionMergingFilter, RingStaysRing)
{
  auto g = GraphType::New();
  const int n = 12;
  for (int i = 0; i < n; ++i)
  {
    AddPoint(g, 0.3 * std::cos(2 * M_PI * i / n), 0.3 * std::sin(2 * M_PI * i / n));
  }
  for (int i = 0; i < n; ++i)
  {
    g->AddEdge(i, (i + 1) % n);
  }
  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfMergedJunctions(), 0u);
  EXPECT_EQ(out->GetNumberOfCycles(), 1u);
  EXPECT_EQ(out->GetNumberOfVertices(), static_cast<std::size_t>(n));
  EXPECT_EQ(out->GetBranches().size(), 1u);
}

TEST(CenterlineGraphJunctionMergingFilter, ChainsWithPruningAndRejectsBadFactor)
{
  auto prune = itk::CenterlineGraphSpurPruningFilter::New();
  prune->SetInput(MakeH(0.5));
  auto merge = FilterType::New();
  merge->SetInput(prune->GetOutput());
  merge->Update();
  EXPECT_EQ(prune->GetNumberOfPrunedBranches(), 0u); // arms of 4.2 r stay
  EXPECT_EQ(merge->GetOutput()->GetJunctions().size(), 1u);

  merge->SetMergeDistanceFactor(-0.5);
  EXPECT_THROW(merge->Update(), itk::ExceptionObject);
}
