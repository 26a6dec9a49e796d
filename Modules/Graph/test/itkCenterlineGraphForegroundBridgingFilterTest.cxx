/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphForegroundBridgingFilter.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using MaskType = tubevote::testing::MaskImageType;
using FilterType = itk::CenterlineGraphForegroundBridgingFilter<MaskType>;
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

// A chain of vertices from a to b, one every `step` mm, radius r; returns the first id.
Id
AddChain(GraphType * g, const Point3 & a, const Point3 & b, double step, double r)
{
  const Id   first = g->GetNumberOfVertices();
  const auto n = static_cast<int>(std::ceil(a.EuclideanDistanceTo(b) / step));
  for (int k = 0; k <= n; ++k)
  {
    GraphType::Vertex v;
    v.Position = a + (b - a) * (static_cast<double>(k) / n);
    v.Radius = r;
    const Id id = g->AddVertex(v);
    if (k > 0)
    {
      g->AddEdge(id - 1, id);
    }
  }
  return first;
}

GraphType::Pointer
Bridge(const GraphType * input, const MaskType * mask, FilterType * filter)
{
  filter->SetInput(input);
  filter->SetMaskImage(mask);
  filter->Update();
  return filter->GetOutput();
}

// True when p is a foreground voxel of the mask (nearest voxel).
bool
InMask(const MaskType * mask, const Point3 & p)
{
  MaskType::IndexType i;
  return mask->TransformPhysicalPointToIndex(p, i) && mask->GetPixel(i) != 0;
}

// A thick trunk along z (radius 3 mm, 0.5 mm voxels) and a thin branch
// (radius 0.5 mm) leaving it at a right angle along +x from z = 0.
TubeTree
TrunkAndThinBranch()
{
  TubeTree tree;
  tree.AddBranch({ P(0, 0, -12), P(0, 0, 0) }, { 3.0, 3.0 });
  tree.AddBranch({ P(0, 0, 0), P(0, 0, 12) }, { 3.0, 3.0 });
  tree.AddBranch({ P(0, 0, 0), P(14, 0, 0) }, { 0.5, 0.5 });
  return tree;
}
} // namespace

TEST(CenterlineGraphForegroundBridgingFilter, ThinBranchCutOffNextToThickTrunkJoinsItInsideTheMask)
{
  const TubeTree tree = TrunkAndThinBranch();
  const auto     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.5));
  auto           g = GraphType::New();
  AddChain(g, P(0, 0, -11), P(0, 0, 11), 1.5, 3.0);
  // The branch's piece starts 3 mm (6 voxels) outside the trunk's wall: a
  // gap of 12 branch radii, beyond the Euclidean bridging's 4.
  AddChain(g, P(6, 0, 0), P(13, 0, 0), 1.5, 0.5);
  ASSERT_EQ(g->GetNumberOfComponents(), 2u);

  auto       filter = FilterType::New();
  const auto out = Bridge(g, mask, filter);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  EXPECT_EQ(out->GetNumberOfCycles(), 0u);
  EXPECT_EQ(out->GetJunctions().size(), 1u);
  // Every bridge vertex lies in the foreground, on the branch's axis (y = z
  // = 0) to within one voxel, between the trunk's axis and the fragment.
  ASSERT_GT(filter->GetNumberOfBridgeVertices(), 0u);
  for (Id v = g->GetNumberOfVertices(); v < out->GetNumberOfVertices(); ++v)
  {
    const Point3 & p = out->GetVertex(v).Position;
    EXPECT_TRUE(InMask(mask, p)) << p;
    EXPECT_LE(std::hypot(p[1], p[2]), 0.5 + 1e-9) << p;
    EXPECT_GT(p[0], 2.0) << p; // inside the trunk the bridge goes straight to its axis
    EXPECT_LT(p[0], 6.0) << p;
  }
  // The junction is a trunk vertex near z = 0.
  const Point3 & junction = out->GetVertex(out->GetJunctions().front()).Position;
  EXPECT_NEAR(junction[0], 0.0, 1e-9);
  EXPECT_LE(std::abs(junction[2]), 1.5);
}

TEST(CenterlineGraphForegroundBridgingFilter, TubesApartInTheMaskStayApart)
{
  // Two parallel tubes with one background voxel (0.5 mm) between their
  // walls: the mask does not connect them, so neither does the filter,
  // although their axes are only 3 mm apart.
  TubeTree tree;
  tree.AddBranch({ P(0, 0, 0), P(20, 0, 0) }, { 1.0, 1.0 });
  tree.AddBranch({ P(0, 3, 0), P(20, 3, 0) }, { 1.0, 1.0 });
  const auto mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.5));
  auto       g = GraphType::New();
  AddChain(g, P(1, 0, 0), P(19, 0, 0), 1.5, 1.0);
  AddChain(g, P(1, 3, 0), P(8, 3, 0), 1.5, 1.0);
  AddChain(g, P(12, 3, 0), P(19, 3, 0), 1.5, 1.0);
  auto       filter = FilterType::New();
  const auto out = Bridge(g, mask, filter);
  // The second tube's two pieces are joined along it (4 mm of foreground);
  // the tubes are not joined to each other.
  EXPECT_EQ(out->GetNumberOfComponents(), 2u);
  EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  for (Id v = g->GetNumberOfVertices(); v < out->GetNumberOfVertices(); ++v)
  {
    EXPECT_NEAR(out->GetVertex(v).Position[1], 3.0, 0.5 + 1e-9);
  }
}

TEST(CenterlineGraphForegroundBridgingFilter, TouchingTreesGetOneBridge)
{
  // Two long tubes that touch over 6 mm: one component in the mask; the
  // filter joins the two graphs once, whatever the length of the contact.
  TubeTree tree;
  tree.AddBranch({ P(0, 0, 0), P(20, 0, 0) }, { 1.0, 1.0 });
  tree.AddBranch({ P(0, 3.5, 0), P(7, 3.5, 0), P(10, 1.9, 0), P(13, 3.5, 0), P(20, 3.5, 0) }, { 1.0, 1.0, 1.0, 1.0, 1.0 });
  const auto mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.5));
  auto       g = GraphType::New();
  AddChain(g, P(0, 0, 0), P(20, 0, 0), 1.5, 1.0);
  AddChain(g, P(0, 3.5, 0), P(7, 3.5, 0), 1.5, 1.0);
  const Id second = g->GetNumberOfVertices() - 1;
  const Id next = AddChain(g, P(10, 1.9, 0), P(13, 3.5, 0), 1.5, 1.0);
  g->AddEdge(second, next);
  const Id third = g->GetNumberOfVertices() - 1;
  const Id last = AddChain(g, P(14.5, 3.5, 0), P(20, 3.5, 0), 1.5, 1.0);
  g->AddEdge(third, last);
  ASSERT_EQ(g->GetNumberOfComponents(), 2u);
  auto       filter = FilterType::New();
  const auto out = Bridge(g, mask, filter);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  EXPECT_EQ(out->GetNumberOfCycles(), 0u);
}

TEST(CenterlineGraphForegroundBridgingFilter, GapLongerThanTheLimitIsLeft)
{
  const TubeTree tree = TubeTree::MakeCylinder(30.0, 1.0, TubeTree::MakeVector(1, 0, 0));
  const auto     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.5));
  auto           g = GraphType::New();
  AddChain(g, P(-14, 0, 0), P(-5, 0, 0), 1.0, 1.0);
  AddChain(g, P(1, 0, 0), P(14, 0, 0), 1.0, 1.0); // 6 mm apart along the tube
  auto filter = FilterType::New();
  filter->SetMaximumGapLength(4.0);
  auto out = Bridge(g, mask, filter);
  EXPECT_EQ(out->GetNumberOfComponents(), 2u);
  EXPECT_EQ(filter->GetNumberOfBridges(), 0u);
  EXPECT_EQ(out->GetNumberOfVertices(), g->GetNumberOfVertices());
  filter->SetMaximumGapLength(0.0); // default: 20 voxels = 10 mm
  EXPECT_DOUBLE_EQ(filter->GetEffectiveMaximumGapLength(), 10.0);
  out = Bridge(g, mask, filter);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  // The gap's vertices are about one voxel apart along the axis.
  const std::size_t added = out->GetNumberOfVertices() - g->GetNumberOfVertices();
  EXPECT_GE(added, 9u);
  EXPECT_LE(added, 13u);
}

TEST(CenterlineGraphForegroundBridgingFilter, ResultDoesNotDependOnTheThreads)
{
  // Many fragments along a bent tube, in an anisotropic rotated grid.
  const TubeTree               tree = TubeTree::MakeTorusArc(12.0, 1.0, 270.0);
  tubevote::testing::VoxelizeOptions options;
  options.Spacing[0] = 0.4;
  options.Spacing[1] = 0.5;
  options.Spacing[2] = 0.6;
  const double c = std::cos(0.3), s = std::sin(0.3);
  options.Direction(0, 0) = c;
  options.Direction(0, 1) = -s;
  options.Direction(1, 0) = s;
  options.Direction(1, 1) = c;
  const auto mask = tubevote::testing::Voxelize(tree, options);
  auto       g = GraphType::New();
  for (int k = 0; k < 12; ++k)
  {
    const double    a0 = (k * 22.0 + 2.0) * M_PI / 180.0, a1 = (k * 22.0 + 16.0) * M_PI / 180.0;
    AddChain(g, P(12 * std::cos(a0), 12 * std::sin(a0), 0), P(12 * std::cos(a1), 12 * std::sin(a1), 0), 1.0, 1.0);
  }
  ASSERT_EQ(g->GetNumberOfComponents(), 12u);
  GraphType::Pointer results[2];
  const unsigned int units[2] = { 1, 4 };
  for (int i = 0; i < 2; ++i)
  {
    auto filter = FilterType::New();
    filter->SetNumberOfWorkUnits(units[i]);
    results[i] = Bridge(g, mask, filter);
    results[i]->DisconnectPipeline();
    EXPECT_EQ(filter->GetNumberOfBridges(), 11u);
  }
  EXPECT_EQ(results[0]->GetNumberOfComponents(), 1u);
  EXPECT_EQ(results[0]->GetNumberOfCycles(), 0u);
  ASSERT_EQ(results[0]->GetNumberOfVertices(), results[1]->GetNumberOfVertices());
  for (Id v = 0; v < results[0]->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(results[0]->GetVertex(v).Position, results[1]->GetVertex(v).Position);
  }
  EXPECT_EQ(results[0]->GetEdges(), results[1]->GetEdges());
}

TEST(CenterlineGraphForegroundBridgingFilter, BadInputThrows)
{
  auto g = GraphType::New();
  AddChain(g, P(0, 0, 0), P(3, 0, 0), 1.0, 1.0);
  auto filter = FilterType::New();
  filter->SetInput(g);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject); // no mask
  const auto mask = tubevote::testing::Voxelize(TubeTree::MakeCylinder(), itk::Vector<double, 3>(0.5));
  filter->SetMaskImage(mask);
  filter->SetMaximumGapLength(-1.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetMaximumGapLength(std::nan(""));
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

TEST(CenterlineGraphForegroundBridgingFilter, LargeSearchBoxGivesTheSameBridge)
{
  // A 300 x 300 x 200 mask (18 Mi voxels): with a 100 mm gap limit the
  // search box is the whole mask, beyond the dense limit (16 Mi voxels), so
  // the search keeps its voxels in a hash map; the bridge is the same as
  // with a 25 mm limit and a dense box.
  const TubeTree                     tree = TubeTree::MakeCylinder(140.0, 1.0, TubeTree::MakeVector(1, 0, 0));
  tubevote::testing::VoxelizeOptions options;
  options.Spacing.Fill(0.5);
  options.ExplicitGeometry = true;
  options.Origin = P(-75, -75, -50);
  options.Size[0] = options.Size[1] = 300;
  options.Size[2] = 200;
  const auto mask = tubevote::testing::Voxelize(tree, options);
  auto       g = GraphType::New();
  AddChain(g, P(-60, 0, 0), P(-10, 0, 0), 1.5, 1.0);
  AddChain(g, P(10, 0, 0), P(30, 0, 0), 1.5, 1.0);
  GraphType::Pointer results[2];
  const double       gaps[2] = { 25.0, 100.0 };
  for (int i = 0; i < 2; ++i)
  {
    auto filter = FilterType::New();
    filter->SetMaximumGapLength(gaps[i]);
    results[i] = Bridge(g, mask, filter);
    results[i]->DisconnectPipeline();
    EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  }
  EXPECT_EQ(results[0]->GetNumberOfComponents(), 1u);
  ASSERT_EQ(results[0]->GetNumberOfVertices(), results[1]->GetNumberOfVertices());
  for (Id v = 0; v < results[0]->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(results[0]->GetVertex(v).Position, results[1]->GetVertex(v).Position);
  }
  EXPECT_EQ(results[0]->GetEdges(), results[1]->GetEdges());
}
