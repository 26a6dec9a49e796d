/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphJunctionPlacementFilter.h"
#include "tvGraphMetrics.h"
#include "tvTubeTree.h"

#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using FilterType = itk::CenterlineGraphJunctionPlacementFilter;
using Id = GraphType::VertexIdType;
using tubevote::testing::Point3;
using tubevote::testing::TubeTree;

// The Y-branch truth as a graph (junction at the origin), with its junction
// and the daughters' first vertices pushed `shift` mm downstream along +z,
// as the geodesic extraction places them.
GraphType::Pointer
ShiftedY(const TubeTree & tree, double shift, Id & junction)
{
  auto g = tubevote::testing::MakeGraphFromTree(tree, 1.0);
  junction = g->GetJunctions().front();
  for (Id v = 0; v < g->GetNumberOfVertices(); ++v)
  {
    GraphType::Vertex vertex = g->GetVertex(v);
    if (vertex.Position.GetVectorFromOrigin().GetNorm() < 1.5)
    {
      vertex.Position[2] += shift;
      g->SetVertex(v, vertex);
    }
  }
  return g;
}
} // namespace

TEST(CenterlineGraphJunctionPlacementFilter, JunctionMovesToWhereTheAxesMeet)
{
  const TubeTree tree = TubeTree::MakeYBranch(); // trunk radius 2, daughters 1.5, 60 degrees
  Id             junction = 0;
  const auto     g = ShiftedY(tree, 1.0, junction);
  auto           filter = FilterType::New();
  filter->SetMaximumDisplacementFactor(1.0);
  filter->SetInput(g);
  filter->Update();
  const GraphType * out = filter->GetOutput();
  EXPECT_EQ(filter->GetNumberOfMovedJunctions(), 1u);
  EXPECT_LT(out->GetVertex(junction).Position.GetVectorFromOrigin().GetNorm(), 0.05);
  EXPECT_NEAR(filter->GetMedianJunctionDisplacement(), 1.0, 0.05);
  // The shifted vertices near the junction are back on their axes.
  for (Id v = 0; v < out->GetNumberOfVertices(); ++v)
  {
    EXPECT_LT(tree.DistanceToAxis(out->GetVertex(v).Position), 0.05) << out->GetVertex(v).Position;
  }
  EXPECT_EQ(out->GetEdges(), g->GetEdges());
}

TEST(CenterlineGraphJunctionPlacementFilter, MoveIsBoundedByTheFactor)
{
  const TubeTree tree = TubeTree::MakeYBranch();
  Id             junction = 0;
  const auto     g = ShiftedY(tree, 1.5, junction);
  auto           filter = FilterType::New(); // default 0.5 radius
  filter->SetInput(g);
  filter->Update();
  const double radius = g->GetVertex(junction).Radius;
  const double moved = filter->GetOutput()->GetVertex(junction).Position.EuclideanDistanceTo(g->GetVertex(junction).Position);
  EXPECT_NEAR(moved, 0.5 * radius, 1e-9);
  filter->SetMaximumDisplacementFactor(0.0);
  filter->Update();
  EXPECT_EQ(filter->GetOutput()->GetVertex(junction).Position, g->GetVertex(junction).Position);
  filter->SetMaximumDisplacementFactor(-1.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

TEST(CenterlineGraphJunctionPlacementFilter, ShortBranchesGiveNoAxis)
{
  // A junction whose three branches are each a single edge to an endpoint:
  // no branch has two vertices beyond the junction's radius, so it stays.
  auto g = GraphType::New();
  auto add = [&](double x, double y, double z) {
    GraphType::Vertex v;
    v.Position[0] = x;
    v.Position[1] = y;
    v.Position[2] = z;
    v.Radius = 1.0;
    return g->AddVertex(v);
  };
  const Id j = add(0.3, 0.2, 0);
  g->AddEdge(j, add(5, 0, 0));
  g->AddEdge(j, add(-3, 4, 0));
  g->AddEdge(j, add(-3, -4, 0));
  auto filter = FilterType::New();
  filter->SetInput(g);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfMovedJunctions(), 0u);
  EXPECT_EQ(filter->GetOutput()->GetVertex(j).Position, g->GetVertex(j).Position);
}

TEST(CenterlineGraphJunctionPlacementFilter, NoVertexLeavesTheForegroundMask)
{
  // The same shifted Y, with a mask that holds the voxels at z >= 1.5 mm
  // only: the meeting point (the origin) is more than a voxel outside it, so
  // the junction stays.
  const TubeTree tree = TubeTree::MakeYBranch();
  Id             junction = 0;
  const auto     g = ShiftedY(tree, 1.0, junction);
  using MaskType = FilterType::MaskImageType;
  auto                 mask = MaskType::New();
  MaskType::RegionType region;
  MaskType::IndexType  start;
  start.Fill(-40);
  MaskType::SizeType size;
  size.Fill(80);
  region.SetIndex(start);
  region.SetSize(size);
  mask->SetRegions(region);
  mask->Allocate();
  mask->FillBuffer(0);
  for (itk::ImageRegionIteratorWithIndex<MaskType> it(mask, region); !it.IsAtEnd(); ++it)
  {
    it.Set(it.GetIndex()[2] >= 2 ? 1 : 0); // unit spacing, origin 0: z >= 1.5 mm
  }
  const auto before = g->GetVertex(junction).Position;
  auto       filter = FilterType::New();
  filter->SetMaximumDisplacementFactor(1.0);
  filter->SetForegroundMask(mask);
  filter->SetInput(g);
  filter->Update();
  const GraphType * out = filter->GetOutput();
  EXPECT_EQ(out->GetVertex(junction).Position, before);
  for (Id v = 0; v < out->GetNumberOfVertices(); ++v)
  {
    MaskType::IndexType index;
    mask->TransformPhysicalPointToIndex(out->GetVertex(v).Position, index);
    if (out->GetVertex(v).Position != g->GetVertex(v).Position)
    {
      EXPECT_GE(index[2], 1) << out->GetVertex(v).Position; // within a voxel of the mask
    }
  }
  // Without the mask the junction moves to the origin (previous test).
}
