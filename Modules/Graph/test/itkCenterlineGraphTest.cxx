/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace
{
using GraphType = itk::CenterlineGraph;
using Id = GraphType::VertexIdType;

Id
AddPoint(GraphType * g, double x, double y, double z = 0.0, double radius = 1.0)
{
  GraphType::Vertex v;
  v.Position[0] = x;
  v.Position[1] = y;
  v.Position[2] = z;
  v.Radius = radius;
  return g->AddVertex(v);
}

// Y: junction 0 at the origin, three arms of 3 edges each along x, y and -y.
GraphType::Pointer
MakeY()
{
  auto g = GraphType::New();
  const Id j = AddPoint(g, 0, 0);
  const double dirs[3][2] = { { 1, 0 }, { 0, 1 }, { 0, -1 } };
  for (const auto & d : dirs)
  {
    Id prev = j;
    for (int k = 1; k <= 3; ++k)
    {
      const Id v = AddPoint(g, k * d[0], k * d[1]);
      g->AddEdge(prev, v);
      prev = v;
    }
  }
  return g;
}

GraphType::Pointer
MakeRing(unsigned int n, double radius = 5.0)
{
  auto g = GraphType::New();
  for (unsigned int i = 0; i < n; ++i)
  {
    const double a = 2.0 * M_PI * i / n;
    AddPoint(g, radius * std::cos(a), radius * std::sin(a));
  }
  for (unsigned int i = 0; i < n; ++i)
  {
    g->AddEdge(i, (i + 1) % n);
  }
  return g;
}

// Every edge appears in exactly one branch, as consecutive vertices.
void
ExpectEdgesPartitionedByBranches(const GraphType * g)
{
  std::map<GraphType::EdgeType, int> uses;
  for (const auto & branch : g->GetBranches())
  {
    ASSERT_GE(branch.size(), 2u);
    for (std::size_t i = 1; i < branch.size(); ++i)
    {
      const Id a = std::min(branch[i - 1], branch[i]);
      const Id b = std::max(branch[i - 1], branch[i]);
      ASSERT_TRUE(g->HasEdge(a, b));
      ++uses[{ a, b }];
    }
  }
  EXPECT_EQ(uses.size(), g->GetNumberOfEdges());
  for (const auto & e : g->GetEdges())
  {
    EXPECT_EQ(uses[e], 1) << "edge " << e.first << "-" << e.second;
  }
}
} // namespace

TEST(CenterlineGraph, YGraphTopology)
{
  auto g = MakeY();
  EXPECT_EQ(g->GetNumberOfVertices(), 10u);
  EXPECT_EQ(g->GetNumberOfEdges(), 9u);
  EXPECT_EQ(g->GetJunctions(), GraphType::VertexIdList{ 0 });
  EXPECT_EQ(g->GetEndpoints(), (GraphType::VertexIdList{ 3, 6, 9 }));
  EXPECT_EQ(g->GetDegree(0), 3u);
  EXPECT_EQ(g->GetDegree(2), 2u);
  EXPECT_EQ(g->GetNumberOfComponents(), 1u);
  EXPECT_EQ(g->GetNumberOfCycles(), 0u);
  EXPECT_DOUBLE_EQ(g->GetTotalLength(), 9.0);

  const auto branches = g->GetBranches();
  ASSERT_EQ(branches.size(), 3u);
  // Walked from node 0 in neighbour order 1, 4, 7.
  EXPECT_EQ(branches[0], (GraphType::VertexIdList{ 0, 1, 2, 3 }));
  EXPECT_EQ(branches[1], (GraphType::VertexIdList{ 0, 4, 5, 6 }));
  EXPECT_EQ(branches[2], (GraphType::VertexIdList{ 0, 7, 8, 9 }));
  EXPECT_DOUBLE_EQ(g->GetPathLength(branches[0]), 3.0);
  ExpectEdgesPartitionedByBranches(g);
}

TEST(CenterlineGraph, RingIsOneClosedBranch)
{
  auto g = MakeRing(12);
  EXPECT_EQ(g->GetNumberOfCycles(), 1u);
  EXPECT_TRUE(g->GetEndpoints().empty());
  EXPECT_TRUE(g->GetJunctions().empty());
  const auto branches = g->GetBranches();
  ASSERT_EQ(branches.size(), 1u);
  EXPECT_EQ(branches[0].size(), 13u);
  EXPECT_EQ(branches[0].front(), 0u);
  EXPECT_EQ(branches[0].back(), 0u);
  EXPECT_EQ(branches[0][1], 1u); // towards the lower neighbour
  ExpectEdgesPartitionedByBranches(g);
}

TEST(CenterlineGraph, LoopAtJunctionAndMixedGraph)
{
  // Junction 0 with a loop 0-1-2-0 and a tail 0-3-4, plus a separate ring.
  auto g = GraphType::New();
  for (int i = 0; i < 5; ++i)
  {
    AddPoint(g, i, i * i);
  }
  g->AddEdge(0, 1);
  g->AddEdge(1, 2);
  g->AddEdge(2, 0);
  g->AddEdge(0, 3);
  g->AddEdge(3, 4);
  for (int i = 0; i < 4; ++i)
  {
    AddPoint(g, 10 + i, 0);
  }
  g->AddEdge(5, 6);
  g->AddEdge(6, 7);
  g->AddEdge(7, 8);
  g->AddEdge(8, 5);
  EXPECT_EQ(g->GetNumberOfComponents(), 2u);
  EXPECT_EQ(g->GetNumberOfCycles(), 2u);
  const auto branches = g->GetBranches();
  ASSERT_EQ(branches.size(), 3u);
  EXPECT_EQ(branches[0], (GraphType::VertexIdList{ 0, 1, 2, 0 }));
  EXPECT_EQ(branches[1], (GraphType::VertexIdList{ 0, 3, 4 }));
  EXPECT_EQ(branches[2], (GraphType::VertexIdList{ 5, 6, 7, 8, 5 }));
  ExpectEdgesPartitionedByBranches(g);
}

TEST(CenterlineGraph, TwoComponentsAndIsolatedVertex)
{
  auto g = GraphType::New();
  for (int i = 0; i < 7; ++i)
  {
    AddPoint(g, i, 0);
  }
  g->AddEdge(0, 1);
  g->AddEdge(1, 2);
  g->AddEdge(4, 5);
  g->AddEdge(5, 6);
  std::size_t n = 0;
  const auto  comp = g->GetConnectedComponents(&n);
  EXPECT_EQ(n, 3u);
  EXPECT_EQ(comp, (std::vector<std::size_t>{ 0, 0, 0, 1, 2, 2, 2 }));
  EXPECT_EQ(g->GetNumberOfComponents(), 3u);
  EXPECT_EQ(g->GetNumberOfCycles(), 0u);
  EXPECT_EQ(g->GetEndpoints(), (GraphType::VertexIdList{ 0, 2, 4, 6 }));
  EXPECT_EQ(g->GetDegree(3), 0u);
  EXPECT_EQ(g->GetBranches().size(), 2u); // the isolated vertex has none
  ExpectEdgesPartitionedByBranches(g);
}

TEST(CenterlineGraph, DuplicateAndSelfLoopEdgesIgnored)
{
  auto g = GraphType::New();
  AddPoint(g, 0, 0);
  AddPoint(g, 3, 4);
  EXPECT_TRUE(g->AddEdge(1, 0));
  EXPECT_FALSE(g->AddEdge(0, 1));
  EXPECT_FALSE(g->AddEdge(1, 0));
  EXPECT_FALSE(g->AddEdge(1, 1));
  ASSERT_EQ(g->GetNumberOfEdges(), 1u);
  EXPECT_EQ(g->GetEdges()[0], GraphType::EdgeType(0, 1)); // stored (smaller, larger)
  EXPECT_TRUE(g->HasEdge(0, 1));
  EXPECT_TRUE(g->HasEdge(1, 0));
  EXPECT_DOUBLE_EQ(g->GetEdgeLength(g->GetEdges()[0]), 5.0);
  EXPECT_TRUE(g->RemoveEdge(1, 0));
  EXPECT_FALSE(g->RemoveEdge(0, 1));
  EXPECT_FALSE(g->HasEdge(0, 1));
  EXPECT_EQ(g->GetNumberOfEdges(), 0u);
  EXPECT_TRUE(g->AddEdge(0, 1)); // can be added again
}

TEST(CenterlineGraph, RemoveEdgeKeepsIndexConsistent)
{
  auto g = MakeRing(6);
  EXPECT_TRUE(g->RemoveEdge(0, 1)); // first slot: last edge moves in
  EXPECT_TRUE(g->HasEdge(0, 5));
  EXPECT_TRUE(g->RemoveEdge(5, 0));
  EXPECT_EQ(g->GetNumberOfEdges(), 4u);
  for (const auto & e : g->GetEdges())
  {
    EXPECT_TRUE(g->HasEdge(e.first, e.second));
  }
  EXPECT_FALSE(g->AddEdge(2, 3));
  EXPECT_EQ(g->GetNumberOfComponents(), 2u); // {0} and 1-2-3-4-5
}

TEST(CenterlineGraph, OutOfRangeThrows)
{
  auto g = GraphType::New();
  AddPoint(g, 0, 0);
  AddPoint(g, 1, 0);
  EXPECT_THROW(g->AddEdge(0, 2), itk::ExceptionObject);
  EXPECT_THROW(g->AddEdge(7, 7), itk::ExceptionObject);
  EXPECT_THROW(g->GetVertex(2), itk::ExceptionObject);
  EXPECT_THROW(g->SetVertex(5, GraphType::Vertex{}), itk::ExceptionObject);
  EXPECT_THROW(g->GetDegree(2), itk::ExceptionObject);
  EXPECT_THROW(g->GetEdgeLength({ 0, 9 }), itk::ExceptionObject);
  EXPECT_THROW(g->RemoveVertices(std::vector<bool>(3, false)), itk::ExceptionObject);
  EXPECT_EQ(g->GetNumberOfEdges(), 0u);
}

TEST(CenterlineGraph, RemoveVerticesRenumbers)
{
  auto g = MakeY(); // remove the junction and the tip of the first arm
  std::vector<bool> remove(g->GetNumberOfVertices(), false);
  remove[0] = true;
  remove[3] = true;
  g->RemoveVertices(remove);
  ASSERT_EQ(g->GetNumberOfVertices(), 8u);
  // Old 1,2,4,5,6,7,8,9 become 0..7 in order.
  EXPECT_DOUBLE_EQ(g->GetVertex(0).Position[0], 1.0);
  EXPECT_DOUBLE_EQ(g->GetVertex(1).Position[0], 2.0);
  EXPECT_DOUBLE_EQ(g->GetVertex(2).Position[1], 1.0);
  EXPECT_DOUBLE_EQ(g->GetVertex(7).Position[1], -3.0);
  EXPECT_EQ(g->GetNumberOfEdges(), 5u); // 1-2, 4-5, 5-6, 7-8, 8-9
  EXPECT_TRUE(g->HasEdge(0, 1));
  EXPECT_TRUE(g->HasEdge(2, 3));
  EXPECT_TRUE(g->HasEdge(3, 4));
  EXPECT_TRUE(g->HasEdge(5, 6));
  EXPECT_TRUE(g->HasEdge(6, 7));
  EXPECT_FALSE(g->HasEdge(1, 2));
  EXPECT_EQ(g->GetNumberOfComponents(), 3u);
  for (const auto & e : g->GetEdges())
  {
    EXPECT_LT(e.first, e.second);
  }
}

TEST(CenterlineGraph, EveryEdgeInExactlyOneBranchOnDenseGraph)
{
  // A 4 x 4 grid graph: junctions, corners of degree 2, many cycles.
  auto g = GraphType::New();
  for (int y = 0; y < 4; ++y)
  {
    for (int x = 0; x < 4; ++x)
    {
      AddPoint(g, x, y);
    }
  }
  for (int y = 0; y < 4; ++y)
  {
    for (int x = 0; x < 4; ++x)
    {
      if (x + 1 < 4)
      {
        g->AddEdge(y * 4 + x, y * 4 + x + 1);
      }
      if (y + 1 < 4)
      {
        g->AddEdge(y * 4 + x, (y + 1) * 4 + x);
      }
    }
  }
  EXPECT_EQ(g->GetNumberOfEdges(), 24u);
  EXPECT_EQ(g->GetNumberOfCycles(), 9u);
  ExpectEdgesPartitionedByBranches(g);
  // Deterministic: the same graph built again gives the same branches.
  auto copy = GraphType::New();
  copy->DeepCopy(g);
  EXPECT_EQ(copy->GetBranches(), g->GetBranches());
}

TEST(CenterlineGraph, GraftAndDeepCopy)
{
  auto g = MakeY();
  GraphType::Vertex v = g->GetVertex(0);
  v.Radius = 2.5;
  v.Label = 7;
  g->SetVertex(0, v);

  auto copy = GraphType::New();
  copy->DeepCopy(g);
  EXPECT_EQ(copy->GetNumberOfVertices(), 10u);
  EXPECT_EQ(copy->GetEdges(), g->GetEdges());
  EXPECT_DOUBLE_EQ(copy->GetVertex(0).Radius, 2.5);
  EXPECT_EQ(copy->GetVertex(0).Label, 7);
  // Deep: editing the copy leaves the original alone.
  copy->RemoveEdge(0, 1);
  EXPECT_TRUE(g->HasEdge(0, 1));
  EXPECT_FALSE(copy->HasEdge(0, 1));

  auto grafted = GraphType::New();
  grafted->Graft(g);
  EXPECT_EQ(grafted->GetEdges(), g->GetEdges());
  EXPECT_TRUE(grafted->HasEdge(1, 2));
  EXPECT_EQ(grafted->GetBranches(), g->GetBranches());

  grafted->Initialize();
  EXPECT_EQ(grafted->GetNumberOfVertices(), 0u);
  EXPECT_EQ(grafted->GetNumberOfEdges(), 0u);
  EXPECT_FALSE(grafted->HasEdge(1, 2));
  EXPECT_THROW(grafted->DeepCopy(nullptr), itk::ExceptionObject);
}

TEST(CenterlineGraph, AppendShiftsTheIdsAndKeepsTheFields)
{
  auto a = GraphType::New();
  auto b = GraphType::New();
  for (int i = 0; i < 3; ++i)
  {
    GraphType::Vertex v;
    v.Position[0] = i;
    v.Label = 3;
    a->AddVertex(v);
    v.Position[1] = 10.0;
    v.Radius = 0.5 * (i + 1);
    v.Label = 7;
    b->AddVertex(v);
  }
  a->AddEdge(0, 1);
  a->AddEdge(1, 2);
  b->AddEdge(0, 2);
  a->Append(*b);
  ASSERT_EQ(a->GetNumberOfVertices(), 6u);
  EXPECT_EQ(a->GetNumberOfEdges(), 3u);
  EXPECT_TRUE(a->HasEdge(3, 5));
  EXPECT_FALSE(a->HasEdge(2, 3));
  EXPECT_EQ(a->GetNumberOfComponents(), 3u); // {0,1,2}, {3,5}, {4}
  EXPECT_EQ(a->GetVertex(5).Label, 7);
  EXPECT_DOUBLE_EQ(a->GetVertex(5).Radius, 1.5);
  EXPECT_EQ(a->GetVertex(0).Label, 3);
}
