/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphForegroundCenteringFilter.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using MaskType = tubevote::testing::MaskImageType;
using FilterType = itk::CenterlineGraphForegroundCenteringFilter<MaskType>;
using Id = GraphType::VertexIdType;
using tubevote::testing::Point3;
using tubevote::testing::TubeTree;
using tubevote::testing::Vector3;

Point3
P(double x, double y, double z)
{
  Point3 p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}

// A chain along the tree's first branch, every `step` mm, each vertex moved
// by `offset` (alternating sign), radius r.
GraphType::Pointer
OffsetChain(const TubeTree & tree, double step, const Vector3 & offset, double r)
{
  auto         g = GraphType::New();
  const double length = tree.GetBranchLength(0);
  const auto   n = static_cast<int>(std::ceil(length / step));
  for (int k = 0; k <= n; ++k)
  {
    GraphType::Vertex v;
    v.Position = tree.EvaluateBranch(0, length * k / n).Position + offset * (k % 2 == 0 ? 1.0 : -1.0);
    v.Radius = r;
    const Id id = g->AddVertex(v);
    if (k > 0)
    {
      g->AddEdge(id - 1, id);
    }
  }
  return g;
}
} // namespace

TEST(CenterlineGraphForegroundCenteringFilter, ThinTubeVerticesMoveOntoTheAxis)
{
  // A tube of radius 1 mm (2 voxels) along an oblique direction, on an
  // anisotropic grid; the vertices sit 0.4 mm off its axis.
  Vector3 direction = TubeTree::MakeVector(1.0, 0.6, 0.3);
  direction.Normalize();
  const TubeTree                     tree = TubeTree::MakeCylinder(16.0, 1.0, direction);
  tubevote::testing::VoxelizeOptions options;
  options.Spacing[0] = 0.5;
  options.Spacing[1] = 0.45;
  options.Spacing[2] = 0.55;
  const auto mask = tubevote::testing::Voxelize(tree, options);
  Vector3    across = itk::CrossProduct(direction, TubeTree::MakeVector(0, 0, 1));
  across.Normalize();
  const auto g = OffsetChain(tree, 1.5, across * 0.4, 1.0);
  auto       filter = FilterType::New();
  filter->SetInput(g);
  filter->SetMaskImage(mask);
  filter->Update();
  const GraphType * out = filter->GetOutput();
  EXPECT_EQ(filter->GetNumberOfMovedVertices(), g->GetNumberOfVertices());
  double worst = 0.0, before = 0.0;
  for (Id v = 1; v + 1 < out->GetNumberOfVertices(); ++v) // the round ends' cross-sections are smaller
  {
    worst = std::max(worst, tree.DistanceToAxis(out->GetVertex(v).Position));
    before = std::max(before, tree.DistanceToAxis(g->GetVertex(v).Position));
  }
  EXPECT_NEAR(before, 0.4, 1e-9);
  EXPECT_LT(worst, 0.12);
  EXPECT_EQ(out->GetEdges(), g->GetEdges());
}

TEST(CenterlineGraphForegroundCenteringFilter, JunctionsThickTubesAndOpenSectionsStay)
{
  TubeTree tree;
  tree.AddBranch({ P(0, 0, -10), P(0, 0, 0) }, { 3.0, 3.0 }); // thick: 6 voxels
  tree.AddBranch({ P(0, 0, 0), P(10, 0, 8) }, { 0.75, 0.75 });
  tree.AddBranch({ P(0, 0, 0), P(-10, 0, 8) }, { 0.75, 0.75 });
  const auto mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.5));
  auto       g = GraphType::New();
  auto       add = [&](const Point3 & p, double r) {
    GraphType::Vertex v;
    v.Position = p;
    v.Radius = r;
    return g->AddVertex(v);
  };
  const Id trunk = add(P(0.3, 0, -6), 3.0);
  const Id junction = add(P(0.2, 0.2, 0.5), 3.0);
  const Id a = add(P(1.0, 0.3, 0.8), 0.75); // inside the trunk's lumen: its section is not a disc
  const Id b = add(P(-6.0, 0.3, 4.8), 0.75);
  g->AddEdge(trunk, junction);
  g->AddEdge(junction, a);
  g->AddEdge(junction, b);
  const Id c = add(P(-8.0, 0.0, 6.4), 0.75);
  g->AddEdge(b, c);
  auto filter = FilterType::New();
  filter->SetInput(g);
  filter->SetMaskImage(mask);
  filter->Update();
  const GraphType * out = filter->GetOutput();
  EXPECT_EQ(out->GetVertex(trunk).Position, g->GetVertex(trunk).Position);       // 6 voxels: left to the vote
  EXPECT_EQ(out->GetVertex(junction).Position, g->GetVertex(junction).Position); // degree 3
  EXPECT_EQ(out->GetVertex(a).Position, g->GetVertex(a).Position);               // open section
  EXPECT_LT(tree.DistanceToAxis(out->GetVertex(b).Position), 0.15);              // a disc: centred
  EXPECT_EQ(filter->GetNumberOfMovedVertices(), 2u);                             // b and c
}

TEST(CenterlineGraphForegroundCenteringFilter, ResultDoesNotDependOnTheThreads)
{
  const TubeTree tree = TubeTree::MakeTorusArc(10.0, 0.8, 200.0);
  const auto     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.4));
  const auto     g = OffsetChain(tree, 0.7, TubeTree::MakeVector(0, 0, 0.3), 0.8);
  GraphType::Pointer results[2];
  const unsigned int units[2] = { 1, 4 };
  for (int i = 0; i < 2; ++i)
  {
    auto filter = FilterType::New();
    filter->SetNumberOfWorkUnits(units[i]);
    filter->SetInput(g);
    filter->SetMaskImage(mask);
    filter->Update();
    results[i] = filter->GetOutput();
    results[i]->DisconnectPipeline();
  }
  for (Id v = 0; v < g->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(results[0]->GetVertex(v).Position, results[1]->GetVertex(v).Position);
  }
}

TEST(CenterlineGraphForegroundCenteringFilter, BadInputThrows)
{
  auto filter = FilterType::New();
  filter->SetInput(GraphType::New());
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetMaskImage(tubevote::testing::Voxelize(TubeTree::MakeCylinder(), itk::Vector<double, 3>(0.5)));
  filter->SetMaximumRadius(0.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}
