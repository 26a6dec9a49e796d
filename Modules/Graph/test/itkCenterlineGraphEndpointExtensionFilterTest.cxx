/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphEndpointExtensionFilter.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using MaskType = tubevote::testing::MaskImageType;
using FilterType = itk::CenterlineGraphEndpointExtensionFilter<MaskType>;
using Id = GraphType::VertexIdType;
using tubevote::testing::Point3;
using tubevote::testing::TubeTree;

Point3
P(double x, double y, double z)
{
  Point3 p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}

// A chain from a to b, one vertex every `step` mm, radius r.
void
AddChain(GraphType * g, const Point3 & a, const Point3 & b, double step, double r)
{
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
}

GraphType::Pointer
Extend(const GraphType * input, const MaskType * mask, FilterType * filter)
{
  filter->SetInput(input);
  filter->SetMaskImage(mask);
  filter->Update();
  return filter->GetOutput();
}

// The graph's endpoint nearest to p, and its distance.
double
NearestEndpointDistance(const GraphType * g, const Point3 & p)
{
  double best = std::numeric_limits<double>::infinity();
  for (const Id e : g->GetEndpoints())
  {
    best = std::min(best, g->GetVertex(e).Position.EuclideanDistanceTo(p));
  }
  return best;
}
} // namespace

TEST(CenterlineGraphEndpointExtensionFilter, RoundEndsAreReachedWithinAVoxel)
{
  // A cylinder along x from -10 to 10 mm, radius 1.5 mm, round (ball) ends,
  // 0.5 mm voxels; the graph stops 3 mm short of both ends.
  const TubeTree tree = TubeTree::MakeCylinder(20.0, 1.5, TubeTree::MakeVector(1, 0, 0));
  const auto     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.5));
  auto           g = GraphType::New();
  AddChain(g, P(-7, 0, 0), P(7, 0, 0), 1.5, 1.5);
  auto       filter = FilterType::New();
  const auto out = Extend(g, mask, filter);
  EXPECT_EQ(filter->GetNumberOfExtendedEndpoints(), 2u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  ASSERT_EQ(out->GetEndpoints().size(), 2u);
  EXPECT_LE(NearestEndpointDistance(out, P(10, 0, 0)), 0.5 + 1e-9);
  EXPECT_LE(NearestEndpointDistance(out, P(-10, 0, 0)), 0.5 + 1e-9);
  for (Id v = g->GetNumberOfVertices(); v < out->GetNumberOfVertices(); ++v)
  {
    const Point3 & p = out->GetVertex(v).Position;
    EXPECT_NEAR(std::hypot(p[1], p[2]), 0.0, 1e-9);
    EXPECT_GT(out->GetVertex(v).Radius, 0.0);
    EXPECT_LE(out->GetVertex(v).Radius, 1.5);
  }
}

TEST(CenterlineGraphEndpointExtensionFilter, TaperingTipIsFollowedToItsPoint)
{
  // A cone from radius 2 mm at x = -10 to 0.25 mm at x = 10 (a knot's tip),
  // 0.5 mm voxels; the graph stops 4 mm short of the thin end.
  const TubeTree tree = TubeTree::MakeCone(20.0, 2.0, 0.25, TubeTree::MakeVector(1, 0, 0));
  const auto     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.5));
  auto           g = GraphType::New();
  AddChain(g, P(-8, 0, 0), P(6, 0, 0), 1.5, 0.8);
  auto       filter = FilterType::New();
  const auto out = Extend(g, mask, filter);
  EXPECT_LE(NearestEndpointDistance(out, P(10, 0, 0)), 1.0);
}

TEST(CenterlineGraphEndpointExtensionFilter, TubeCutByTheImageEdgeEndsAtTheEdge)
{
  const TubeTree                     tree = TubeTree::MakeCylinder(20.0, 1.5, TubeTree::MakeVector(1, 0, 0));
  tubevote::testing::VoxelizeOptions options;
  options.Spacing.Fill(0.5);
  options.ExplicitGeometry = true;
  options.Origin = P(-12, -4, -4);
  options.Size[0] = 37; // x up to 6 mm: the tube is cut there
  options.Size[1] = options.Size[2] = 17;
  const auto mask = tubevote::testing::Voxelize(tree, options);
  auto       g = GraphType::New();
  AddChain(g, P(-7, 0, 0), P(3, 0, 0), 1.5, 1.5);
  auto       filter = FilterType::New();
  const auto out = Extend(g, mask, filter);
  EXPECT_LE(NearestEndpointDistance(out, P(6, 0, 0)), 0.5 + 1e-9);
  EXPECT_LE(NearestEndpointDistance(out, P(-10, 0, 0)), 0.5 + 1e-9);
}

TEST(CenterlineGraphEndpointExtensionFilter, EndsDoNotRunIntoAnotherBranch)
{
  // A T: a trunk along y, and a side branch along x whose graph end stops
  // 2 mm before the trunk's wall (a gap, not a tip): the extension must not
  // enter the trunk's lumen.
  TubeTree tree;
  tree.AddBranch({ P(0, -10, 0), P(0, 10, 0) }, { 2.0, 2.0 });
  tree.AddBranch({ P(0, 0, 0), P(12, 0, 0) }, { 1.0, 1.0 });
  const auto mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.5));
  auto       g = GraphType::New();
  AddChain(g, P(0, -9, 0), P(0, 9, 0), 1.5, 2.0);
  AddChain(g, P(4, 0, 0), P(11, 0, 0), 1.5, 1.0);
  auto       filter = FilterType::New();
  const auto out = Extend(g, mask, filter);
  // The trunk's two ends reach y = -/+ 10; nothing is added near the side
  // branch's inner end, which stays where it was.
  EXPECT_LE(NearestEndpointDistance(out, P(0, 10, 0)), 0.5 + 1e-9);
  EXPECT_LE(NearestEndpointDistance(out, P(0, -10, 0)), 0.5 + 1e-9);
  EXPECT_LE(NearestEndpointDistance(out, P(12, 0, 0)), 0.5 + 1e-9);
  EXPECT_NEAR(NearestEndpointDistance(out, P(4, 0, 0)), 0.0, 1e-12);
  for (Id v = g->GetNumberOfVertices(); v < out->GetNumberOfVertices(); ++v)
  {
    const Point3 & p = out->GetVertex(v).Position;
    EXPECT_TRUE(std::abs(p[1]) > 8.0 || p[0] > 10.0) << p;
  }
}

TEST(CenterlineGraphEndpointExtensionFilter, ResultDoesNotDependOnTheThreads)
{
  TubeTree::BinaryTreeParameters p;
  const TubeTree                 tree = TubeTree::MakeBinaryTree(p);
  const auto                     mask = tubevote::testing::Voxelize(tree, itk::Vector<double, 3>(0.4));
  // The truth shortened: every branch's free end moved 2 mm back.
  auto g = GraphType::New();
  for (const auto & b : tree.GetBranches())
  {
    Point3 a = b.Points.front(), c = b.Points.back();
    AddChain(g, a, c + (a - c) * (2.0 / a.EuclideanDistanceTo(c)), 1.0, b.Radii.back());
  }
  GraphType::Pointer results[2];
  const unsigned int units[2] = { 1, 3 };
  for (int i = 0; i < 2; ++i)
  {
    auto filter = FilterType::New();
    filter->SetNumberOfWorkUnits(units[i]);
    results[i] = Extend(g, mask, filter);
    results[i]->DisconnectPipeline();
    EXPECT_GE(filter->GetNumberOfExtendedEndpoints(), 4u);
  }
  ASSERT_EQ(results[0]->GetNumberOfVertices(), results[1]->GetNumberOfVertices());
  for (Id v = 0; v < results[0]->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(results[0]->GetVertex(v).Position, results[1]->GetVertex(v).Position);
  }
  EXPECT_EQ(results[0]->GetEdges(), results[1]->GetEdges());
}

TEST(CenterlineGraphEndpointExtensionFilter, BadInputThrows)
{
  auto g = GraphType::New();
  AddChain(g, P(0, 0, 0), P(3, 0, 0), 1.0, 1.0);
  auto filter = FilterType::New();
  filter->SetInput(g);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetMaskImage(tubevote::testing::Voxelize(TubeTree::MakeCylinder(), itk::Vector<double, 3>(0.5)));
  filter->SetMaximumExtensionFactor(0.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}
