/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphSpurPruningFilter.h"
#include "itkCenterlineGraphSmoothingFilter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using FilterType = itk::CenterlineGraphSpurPruningFilter;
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

// Straight chain of 21 vertices along x, spacing 1, radius 1 (ids 0..20).
GraphType::Pointer
MakeChain()
{
  auto g = GraphType::New();
  for (int i = 0; i <= 20; ++i)
  {
    AddPoint(g, i, 0);
    if (i > 0)
    {
      g->AddEdge(i - 1, i);
    }
  }
  return g;
}

// Adds a side chain at vertex `at` going +y with `count` vertices spaced `step`,
// of the radius of `at`.
void
AddSideChain(GraphType * g, Id at, int count, double step)
{
  Id           prev = at;
  const double x = g->GetVertex(at).Position[0];
  const double y = g->GetVertex(at).Position[1];
  for (int k = 1; k <= count; ++k)
  {
    const Id v = AddPoint(g, x, y + k * step, g->GetVertex(at).Radius);
    g->AddEdge(prev, v);
    prev = v;
  }
}

GraphType::Pointer
RunFilter(const GraphType * input, FilterType * filter)
{
  filter->SetInput(input);
  filter->Update();
  return filter->GetOutput();
}
} // namespace

TEST(CenterlineGraphSpurPruningFilter, ShortSpurNearMiddleIsPruned)
{
  auto input = MakeChain();
  AddSideChain(input, 10, 2, 0.7); // length 1.4 < 2 * radius 1
  ASSERT_EQ(input->GetJunctions().size(), 1u);

  auto filter = FilterType::New();
  auto out = RunFilter(input, filter);
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 1u);
  EXPECT_EQ(out->GetNumberOfVertices(), 21u);
  EXPECT_EQ(out->GetNumberOfEdges(), 20u);
  EXPECT_TRUE(out->GetJunctions().empty());
  EXPECT_EQ(out->GetEndpoints(), (GraphType::VertexIdList{ 0, 20 }));
  ASSERT_EQ(out->GetBranches().size(), 1u);
  EXPECT_DOUBLE_EQ(out->GetTotalLength(), 20.0);
  for (Id i = 0; i <= 20; ++i)
  {
    EXPECT_DOUBLE_EQ(out->GetVertex(i).Position[0], static_cast<double>(i));
    EXPECT_DOUBLE_EQ(out->GetVertex(i).Position[1], 0.0);
  }
  // The input is untouched.
  EXPECT_EQ(input->GetNumberOfVertices(), 23u);
}

TEST(CenterlineGraphSpurPruningFilter, LongSideBranchStays)
{
  auto input = MakeChain();
  AddSideChain(input, 10, 8, 1.0); // length 8 >= 2
  auto filter = FilterType::New();
  auto out = RunFilter(input, filter);
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 0u);
  EXPECT_EQ(out->GetNumberOfVertices(), 29u);
  EXPECT_EQ(out->GetBranches().size(), 3u);
  EXPECT_EQ(out->GetJunctions(), GraphType::VertexIdList{ 10 });
}

TEST(CenterlineGraphSpurPruningFilter, FactorScalesThreshold)
{
  auto input = MakeChain();
  AddSideChain(input, 10, 2, 0.7); // length 1.4
  auto filter = FilterType::New();
  filter->SetSpurLengthFactor(1.0); // threshold 1.0 < 1.4
  auto out = RunFilter(input, filter);
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 0u);
  EXPECT_EQ(out->GetNumberOfVertices(), 23u);

  // Re-running after a parameter change re-executes the pipeline.
  filter->SetSpurLengthFactor(1.5);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 1u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfVertices(), 21u);
}

TEST(CenterlineGraphSpurPruningFilter, StarOfShortArmsKeepsOneBranch)
{
  // Junction 0 with three short arms of length 0.5, 0.8, 1.0: all spurs, but
  // the component must keep a branch, so only the shortest goes.
  auto g = GraphType::New();
  AddPoint(g, 0, 0);
  AddPoint(g, 0.5, 0);
  AddPoint(g, 0, 0.8);
  AddPoint(g, 0, -1.0);
  g->AddEdge(0, 1);
  g->AddEdge(0, 2);
  g->AddEdge(0, 3);
  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 1u);
  ASSERT_EQ(out->GetNumberOfVertices(), 3u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  ASSERT_EQ(out->GetBranches().size(), 1u);
  EXPECT_DOUBLE_EQ(out->GetTotalLength(), 1.8);
}

TEST(CenterlineGraphSpurPruningFilter, IsolatedShortTubeStays)
{
  auto g = GraphType::New();
  AddPoint(g, 0, 0);
  AddPoint(g, 0.3, 0);
  AddPoint(g, 0.6, 0);
  g->AddEdge(0, 1);
  g->AddEdge(1, 2);
  auto filter = FilterType::New();
  filter->SetSpurLengthFactor(100.0);
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 0u);
  EXPECT_EQ(out->GetNumberOfEdges(), 2u);
}

TEST(CenterlineGraphSpurPruningFilter, IteratesUntilStable)
{
  // Main chain; at vertex 10 (radius 1.5: threshold 3) a side chain of length
  // 1.5 ends in a second junction carrying two spurs of 0.5 and 0.6. Pass 1
  // removes the 0.5 spur; the second junction becomes a chain vertex, so the
  // side branch (length 2.1 < 3) is a spur in pass 2.
  auto g = MakeChain();
  GraphType::Vertex j = g->GetVertex(10);
  j.Radius = 1.5;
  g->SetVertex(10, j);
  const Id j2 = AddPoint(g, 10, 1.5, 0.5); // threshold 1.0 at j2
  g->AddEdge(10, j2);
  const Id a = AddPoint(g, 9.5, 1.5);
  const Id b = AddPoint(g, 10.6, 1.5);
  g->AddEdge(j2, a);
  g->AddEdge(j2, b);

  auto once = FilterType::New();
  once->SetMaximumNumberOfIterations(1);
  auto out1 = RunFilter(g, once);
  EXPECT_EQ(once->GetNumberOfPrunedBranches(), 1u);
  EXPECT_EQ(out1->GetNumberOfVertices(), 23u);
  EXPECT_EQ(out1->GetJunctions().size(), 1u);

  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 2u);
  EXPECT_EQ(filter->GetNumberOfIterations(), 2u);
  EXPECT_EQ(out->GetNumberOfVertices(), 21u);
  EXPECT_EQ(out->GetBranches().size(), 1u);
}

TEST(CenterlineGraphSpurPruningFilter, RingStaysRing)
{
  auto g = GraphType::New();
  const int n = 16;
  for (int i = 0; i < n; ++i)
  {
    AddPoint(g, 5 * std::cos(2 * M_PI * i / n), 5 * std::sin(2 * M_PI * i / n));
    if (i > 0)
    {
      g->AddEdge(i - 1, i);
    }
  }
  g->AddEdge(n - 1, 0);
  const Id tip = AddPoint(g, 5.5, 0); // a short spur off vertex 0
  g->AddEdge(0, tip);

  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 1u);
  EXPECT_EQ(out->GetNumberOfVertices(), static_cast<std::size_t>(n));
  EXPECT_EQ(out->GetNumberOfCycles(), 1u);
  EXPECT_TRUE(out->GetEndpoints().empty());
  ASSERT_EQ(out->GetBranches().size(), 1u);
  EXPECT_EQ(out->GetBranches()[0].front(), out->GetBranches()[0].back());

  // And a bare ring is left alone.
  auto again = FilterType::New();
  auto out2 = RunFilter(out, again);
  EXPECT_EQ(again->GetNumberOfPrunedBranches(), 0u);
  EXPECT_EQ(out2->GetNumberOfCycles(), 1u);
  EXPECT_EQ(out2->GetNumberOfEdges(), static_cast<std::size_t>(n));
}

TEST(CenterlineGraphSpurPruningFilter, ChainsInPipeline)
{
  auto input = MakeChain();
  AddSideChain(input, 10, 2, 0.7);
  auto prune = FilterType::New();
  prune->SetInput(input);
  auto smooth = itk::CenterlineGraphSmoothingFilter::New();
  smooth->SetInput(prune->GetOutput());
  smooth->Update();
  EXPECT_EQ(smooth->GetOutput()->GetNumberOfVertices(), 21u);
  EXPECT_EQ(smooth->GetOutput()->GetBranches().size(), 1u);
  EXPECT_EQ(prune->GetNumberOfPrunedBranches(), 1u);
}

TEST(CenterlineGraphSpurPruningFilter, BadInputThrows)
{
  auto filter = FilterType::New();
  EXPECT_THROW(filter->Update(), itk::ExceptionObject); // no input
  filter->SetInput(MakeChain());
  filter->SetSpurLengthFactor(-1.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetSpurLengthFactor(2.0);
  filter->SetMaximumNumberOfIterations(0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

// The floor in mm prunes a short arm whatever the junction's radius: a 1.2
// mm arm at a junction of radius 0.3 stays with the factor alone (limit
// 0.6 mm) and goes with a 1.5 mm floor; a 2 mm arm stays.
TEST(CenterlineGraphSpurPruningFilter, MinimumLengthIsAFloor)
{
  auto g = GraphType::New();
  for (int i = 0; i <= 20; ++i)
  {
    AddPoint(g, i, 0, 0.3);
    if (i > 0)
      g->AddEdge(i - 1, i);
  }
  AddSideChain(g, 5, 3, 0.4);  // 1.2 mm
  AddSideChain(g, 14, 4, 0.5); // 2.0 mm
  auto filter = FilterType::New();
  EXPECT_EQ(RunFilter(g, filter)->GetJunctions().size(), 2u);
  filter->SetMinimumSpurLength(1.5);
  const auto out = RunFilter(g, filter);
  EXPECT_EQ(out->GetJunctions().size(), 1u);
  EXPECT_EQ(filter->GetNumberOfPrunedBranches(), 1u);
  EXPECT_EQ(out->GetNumberOfVertices(), g->GetNumberOfVertices() - 3);
  filter->SetMinimumSpurLength(-1.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

// A terminal branch that widens towards its free end reaches into a cavity
// (the inside of a tight bend): its reach is measured against its widest
// radius. On a trunk of radius 0.5, a 2 mm arm of radius 0.5 stays (limit
// 1 mm) while the same arm widening to 1.5 goes (limit 3 mm).
TEST(CenterlineGraphSpurPruningFilter, ArmWideningTowardsItsEndIsMeasuredByItsWidestRadius)
{
  for (const double tipRadius : { 0.5, 1.5 })
  {
    auto g = GraphType::New();
    for (int i = 0; i <= 20; ++i)
    {
      AddPoint(g, i, 0, 0.5);
      if (i > 0)
        g->AddEdge(i - 1, i);
    }
    Id prev = 10;
    for (int k = 1; k <= 4; ++k)
    {
      const Id v = AddPoint(g, 10, 0.5 * k, 0.5 + (tipRadius - 0.5) * k / 4.0);
      g->AddEdge(prev, v);
      prev = v;
    }
    auto       filter = FilterType::New();
    const auto out = RunFilter(g, filter);
    EXPECT_EQ(out->GetJunctions().size(), tipRadius > 0.5 ? 0u : 1u) << "tip radius " << tipRadius;
    EXPECT_EQ(out->GetNumberOfVertices(), tipRadius > 0.5 ? 21u : 25u) << "tip radius " << tipRadius;
  }
}
