/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphSheetPruningFilter.h"
#include "tvRaySceneTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using PointSetType = itk::OrientedPointSet3;
using FilterType = itk::CenterlineGraphSheetPruningFilter<PointSetType>;
using Id = GraphType::VertexIdType;

constexpr double Pi = 3.14159265358979323846;
constexpr double Step = 0.5; // grid step, mm

// The scene: a graph and the rays that voted for it; each test prunes it.
struct Scene : tvtest::RayScene
{
  GraphType::Pointer
  Prune(FilterType * filter, unsigned int threads = 0)
  {
    return this->Run(filter, Step, threads);
  }
};

// Two tubes touching along z (axes 4 mm apart, radii 2 and 2.4) and the
// path the geodesic graph runs along their waist: from the first tube's
// axis at z = 0 across to x = 0.1, up the waist, and back at z = 30.
// The waist vertices see rays from +-y only.
struct TouchingTubes : Scene
{
  std::vector<Id> artery, vein, waist;
  TouchingTubes()
  {
    artery = AddChain(-2.0, 0.0, 0.0, 30.0, 2.0);
    vein = AddChain(2.2, 0.0, 0.0, 30.0, 2.4);
    waist = AddChain(0.1, 0.0, 1.5, 28.5, 1.0, artery.front());
    graph->AddEdge(waist.back(), artery.back());
    graph->AddEdge(artery[10], vein[10]); // where the front crossed over
    for (const Id v : artery)
    {
      AddRays(v, 12, 0.0, 2.0 * Pi);
    }
    for (const Id v : vein)
    {
      AddRays(v, 12, 0.0, 2.0 * Pi);
    }
    for (const Id v : waist)
    {
      AddRays(v, 2, 0.5 * Pi, 2.0 * Pi);
    }
  }
};

std::size_t
CountNear(const GraphType * g, double x)
{
  std::size_t n = 0;
  for (const auto & v : g->GetVertices())
  {
    n += std::abs(v.Position[0] - x) < 1e-9;
  }
  return n;
}
} // namespace

TEST(CenterlineGraphSheetPruningFilter, TheWaistOfTouchingTubesGoesAndTheAxesStay)
{
  TouchingTubes scene;
  auto          filter = FilterType::New();
  const auto    out = scene.Prune(filter);
  EXPECT_EQ(filter->GetNumberOfRemovedVertices(), scene.waist.size());
  EXPECT_EQ(CountNear(out, 0.1), 0u);
  EXPECT_EQ(CountNear(out, -2.0), scene.artery.size());
  EXPECT_EQ(CountNear(out, 2.2), scene.vein.size());
  EXPECT_EQ(out->GetNumberOfCycles(), 0u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u); // the crossing edge joins them
}

TEST(CenterlineGraphSheetPruningFilter, AHalfSeenTubeIsNoSheet)
{
  // The waist's rays from half a circle: the spread of a half-cylinder is 1.
  TouchingTubes scene;
  scene.maxima.clear();
  scene.points = PointSetType::New();
  for (Id v = 0; v < scene.graph->GetNumberOfVertices(); ++v)
  {
    scene.AddRays(v, 8, 0.0, Pi);
  }
  auto       filter = FilterType::New();
  const auto out = scene.Prune(filter);
  EXPECT_EQ(filter->GetNumberOfRemovedVertices(), 0u);
  EXPECT_EQ(out->GetNumberOfVertices(), scene.graph->GetNumberOfVertices());
}

TEST(CenterlineGraphSheetPruningFilter, AThinBranchLeavingAThickParentStays)
{
  // A 1 mm branch leaves a 4 mm trunk at a right angle; its vertices see
  // only two opposite rays, and the first ones lie inside the trunk's tube,
  // but close along the graph.
  Scene scene;
  const auto trunk = scene.AddChain(0.0, 0.0, 0.0, 30.0, 4.0);
  std::vector<Id> branch;
  Id              previous = trunk[10];
  for (int i = 1; i <= 8; ++i)
  {
    GraphType::Vertex v;
    v.Position[0] = 1.5 * i;
    v.Position[2] = scene.graph->GetVertex(trunk[10]).Position[2];
    v.Radius = 1.0;
    branch.push_back(scene.graph->AddVertex(v));
    scene.graph->AddEdge(previous, branch.back());
    previous = branch.back();
  }
  for (const Id v : trunk)
  {
    scene.AddRays(v, 12, 0.0, 2.0 * Pi);
  }
  for (const Id v : branch)
  {
    scene.AddRays(v, 2, 0.5 * Pi, 2.0 * Pi);
  }
  auto       filter = FilterType::New();
  const auto out = scene.Prune(filter);
  EXPECT_EQ(filter->GetNumberOfRemovedVertices(), 0u);
  EXPECT_EQ(out->GetNumberOfVertices(), trunk.size() + branch.size());
}

TEST(CenterlineGraphSheetPruningFilter, ResultDoesNotDependOnTheThreads)
{
  TouchingTubes one;
  TouchingTubes two;
  auto          f1 = FilterType::New();
  auto          f2 = FilterType::New();
  const auto    a = one.Prune(f1, 1);
  const auto    b = two.Prune(f2, 2);
  ASSERT_EQ(a->GetNumberOfVertices(), b->GetNumberOfVertices());
  EXPECT_EQ(a->GetEdges(), b->GetEdges());
  for (Id v = 0; v < a->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(a->GetVertex(v).Position, b->GetVertex(v).Position);
  }
}

TEST(CenterlineGraphSheetPruningFilter, BadParametersAreRefused)
{
  TouchingTubes scene;
  auto          filter = FilterType::New();
  filter->SetMinimumVoteSpread(1.5);
  EXPECT_THROW(scene.Prune(filter), itk::ExceptionObject);
  filter = FilterType::New();
  filter->SetPathRatio(0.5);
  EXPECT_THROW(scene.Prune(filter), itk::ExceptionObject);
  filter = FilterType::New();
  scene.maxima.pop_back();
  EXPECT_THROW(scene.Prune(filter), itk::ExceptionObject);
}
