/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphBranchRecoveryFilter.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkOrientedPointSet.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using MaskType = tubevote::testing::MaskImageType;
using PointSetType = itk::OrientedPointSet3;
using FilterType = itk::CenterlineGraphBranchRecoveryFilter<MaskType, PointSetType>;
using Id = GraphType::VertexIdType;
using tubevote::testing::Point3;
using tubevote::testing::TubeTree;

constexpr double H = 0.5; // voxel, mm

Point3
P(double x, double y, double z)
{
  Point3 p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}

// A chain from a to b, one vertex every `step` mm, radius r; returns the ids.
std::vector<Id>
AddChain(GraphType * g, const Point3 & a, const Point3 & b, double step, double r)
{
  std::vector<Id> ids;
  const auto      n = static_cast<int>(std::ceil(a.EuclideanDistanceTo(b) / step));
  for (int k = 0; k <= n; ++k)
  {
    GraphType::Vertex v;
    v.Position = a + (b - a) * (static_cast<double>(k) / n);
    v.Radius = r;
    ids.push_back(g->AddVertex(v));
    if (k > 0)
      g->AddEdge(ids[k - 1], ids[k]);
  }
  return ids;
}

// The boundary voxels of a mask (a face neighbour in the background), as
// the vote's surface points.
PointSetType::Pointer
BoundaryPoints(const MaskType * mask)
{
  auto              points = PointSetType::New();
  itk::IdentifierType id = 0;
  const auto        region = mask->GetLargestPossibleRegion();
  for (itk::ImageRegionConstIteratorWithIndex<MaskType> it(mask, region); !it.IsAtEnd(); ++it)
  {
    if (it.Get() == 0)
      continue;
    bool boundary = false;
    for (unsigned int k = 0; k < 3 && !boundary; ++k)
      for (int s : { -1, 1 })
      {
        auto n = it.GetIndex();
        n[k] += s;
        boundary = boundary || !region.IsInside(n) || mask->GetPixel(n) == 0;
      }
    if (!boundary)
      continue;
    MaskType::PointType p;
    mask->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    PointSetType::PointType q;
    for (unsigned int k = 0; k < 3; ++k)
      q[k] = static_cast<float>(p[k]);
    points->SetPoint(id, q);
    points->SetPointData(id, PointSetType::PixelType(1.0F));
    ++id;
  }
  return points;
}

// A trunk along z (radius 2 mm, 4 voxels, from z = -10 to 10) with a twig of
// radius 0.5 mm (1 voxel) leaving it at a right angle at z = 0, 5 mm long
// (its end 3 mm beyond the trunk's wall), and optionally a second twig at
// z = 6 along -y.
TubeTree
TrunkWithTwigs(bool second)
{
  TubeTree tree;
  tree.AddBranch({ P(0, 0, -10), P(0, 0, 0), P(0, 0, 10) }, { 2.0, 2.0, 2.0 });
  tree.AddBranch({ P(0, 0, 0), P(5, 0, 0) }, { 0.5, 0.5 });
  if (second)
    tree.AddBranch({ P(0, 0, 6), P(0, -5, 6) }, { 0.5, 0.5 });
  return tree;
}

GraphType::Pointer
Recover(const GraphType * graph, const MaskType * mask, const PointSetType * points, unsigned int workUnits = 0,
        FilterType::Pointer * used = nullptr)
{
  auto filter = FilterType::New();
  filter->SetInput(graph);
  filter->SetMaskImage(mask);
  filter->SetSurfacePoints(points);
  if (workUnits > 0)
    filter->SetNumberOfWorkUnits(workUnits);
  filter->Update();
  if (used != nullptr)
    *used = filter;
  return filter->GetOutput();
}
} // namespace

// The vote missed the twig: it is traced from its uncovered surface to the
// trunk, on its axis to within a voxel and a half, to its end, with its
// radius.
TEST(CenterlineGraphBranchRecoveryFilter, MissedTwigIsTracedToTheTrunk)
{
  const TubeTree tree = TrunkWithTwigs(false);
  const auto     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(H));
  const auto     points = BoundaryPoints(mask);
  auto           graph = GraphType::New();
  AddChain(graph, P(0, 0, -9.5), P(0, 0, 9.5), H, 2.0);
  FilterType::Pointer filter;
  const auto          out = Recover(graph, mask, points, 0, &filter);
  EXPECT_EQ(filter->GetNumberOfRecoveredBranches(), 1u);
  EXPECT_EQ(out->GetJunctions().size(), 1u);
  ASSERT_EQ(out->GetEndpoints().size(), 3u);
  double tip = std::numeric_limits<double>::infinity();
  for (const Id e : out->GetEndpoints())
    tip = std::min(tip, out->GetVertex(e).Position.EuclideanDistanceTo(P(5, 0, 0)));
  EXPECT_LE(tip, 2.0 * H); // its end, within 2 voxels
  for (Id v = graph->GetNumberOfVertices(); v < out->GetNumberOfVertices(); ++v)
  {
    const auto & x = out->GetVertex(v);
    EXPECT_LE(tree.DistanceToAxis(x.Position), 1.5 * H) << x.Position;
    EXPECT_GE(x.Radius, 0.5 * H);
    EXPECT_LE(x.Radius, 2.0 * H);
  }
  // The new branch joins the trunk within a trunk radius of the twig's base.
  const Id junction = out->GetJunctions().front();
  EXPECT_LE(out->GetVertex(junction).Position.EuclideanDistanceTo(P(0, 0, 0)), 2.0);
}

// A graph that already covers its tubes gains nothing; neither does a graph
// whose free end stops short of its tube's end (the tip extension's job).
TEST(CenterlineGraphBranchRecoveryFilter, CoveredTubesAndShortEndsAreLeftAlone)
{
  const TubeTree tree = TrunkWithTwigs(false);
  const auto     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(H));
  const auto     points = BoundaryPoints(mask);
  auto           whole = GraphType::New();
  const auto     trunk = AddChain(whole, P(0, 0, -9.5), P(0, 0, 9.5), H, 2.0);
  const auto     twig = AddChain(whole, P(0.5, 0, 0), P(4.75, 0, 0), H, 0.5);
  whole->AddEdge(trunk[19], twig.front()); // z = 0
  FilterType::Pointer filter;
  auto                out = Recover(whole, mask, points, 0, &filter);
  EXPECT_EQ(filter->GetNumberOfRecoveredBranches(), 0u);
  EXPECT_EQ(out->GetNumberOfVertices(), whole->GetNumberOfVertices());

  auto shortEnd = GraphType::New(); // the trunk stops 4 mm short at the top
  AddChain(shortEnd, P(0, 0, -9.5), P(0, 0, 5.5), H, 2.0);
  const auto twig2 = AddChain(shortEnd, P(0.5, 0, 0), P(4.75, 0, 0), H, 0.5);
  shortEnd->AddEdge(19, twig2.front());
  out = Recover(shortEnd, mask, points, 0, &filter);
  EXPECT_EQ(filter->GetNumberOfRecoveredBranches(), 0u);
}

// Boundary bumps of one voxel on the trunk are no branches.
TEST(CenterlineGraphBranchRecoveryFilter, BumpsAreNoBranches)
{
  // The trunk alone, without the twig of TrunkWithTwigs: any recovered
  // branch would come from a bump.
  TubeTree bumpy;
  bumpy.AddBranch({ P(0, 0, -10), P(0, 0, 10) }, { 2.0, 2.0 });
  auto mask = tubevote::testing::Voxelize(bumpy, itk::Vector<double, 3>(H));
  // One-voxel bumps every 2 mm around the trunk.
  for (double z = -8.0; z <= 8.0; z += 2.0)
  {
    for (const double a : { 0.0, 1.6, 3.2, 4.8 })
    {
      MaskType::PointType p;
      p[0] = (2.0 + H) * std::cos(a);
      p[1] = (2.0 + H) * std::sin(a);
      p[2] = z;
      MaskType::IndexType idx;
      if (mask->TransformPhysicalPointToIndex(p, idx))
        mask->SetPixel(idx, 1);
    }
  }
  const auto points = BoundaryPoints(mask);
  auto       graph = GraphType::New();
  AddChain(graph, P(0, 0, -9.5), P(0, 0, 9.5), H, 2.0);
  FilterType::Pointer filter;
  Recover(graph, mask, points, 0, &filter);
  EXPECT_EQ(filter->GetNumberOfRecoveredBranches(), 0u);
}

// Two missed twigs; the same graph for any number of work units.
TEST(CenterlineGraphBranchRecoveryFilter, TwoTwigsThreadInvariant)
{
  const TubeTree tree = TrunkWithTwigs(true);
  const auto     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(H));
  const auto     points = BoundaryPoints(mask);
  auto           graph = GraphType::New();
  AddChain(graph, P(0, 0, -9.5), P(0, 0, 9.5), H, 2.0);
  const auto one = Recover(graph, mask, points, 1);
  const auto many = Recover(graph, mask, points, 5);
  EXPECT_EQ(one->GetJunctions().size(), 2u);
  EXPECT_EQ(one->GetEndpoints().size(), 4u);
  ASSERT_EQ(one->GetNumberOfVertices(), many->GetNumberOfVertices());
  for (Id v = 0; v < one->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(one->GetVertex(v).Position, many->GetVertex(v).Position);
    EXPECT_EQ(one->GetVertex(v).Radius, many->GetVertex(v).Radius);
  }
  EXPECT_EQ(one->GetEdges(), many->GetEdges());
}

TEST(CenterlineGraphBranchRecoveryFilter, RefusesMissingInputsAndBadParameters)
{
  const auto mask = tubevote::testing::Voxelize(TrunkWithTwigs(false), itk::Vector<double, 3>(H));
  auto       graph = GraphType::New();
  AddChain(graph, P(0, 0, -9.5), P(0, 0, 9.5), H, 2.0);
  auto filter = FilterType::New();
  filter->SetInput(graph);
  filter->SetMaskImage(mask);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject); // no surface points
  filter->SetSurfacePoints(BoundaryPoints(mask));
  filter->SetMinimumReach(0.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetMinimumReach(3.0);
  filter->SetCoverageFactor(std::nan(""));
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}
