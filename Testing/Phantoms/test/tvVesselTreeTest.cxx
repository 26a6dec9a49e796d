/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of the vessel-tree phantoms (Murray trees, artery beside vein, right
// angle branch), the mask tools (boundary noise, components, marching
// cubes) and the tree metrics, against analytic truth. Suite-sized trees
// (root 2.5 mm, <= 60 branches) keep each test well under a second in
// Release.

#include "tvGraphMetrics.h"
#include "tvMaskTools.h"
#include "tvMurrayTree.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include "itkImageRegionConstIterator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>

using namespace tubevote::testing;

namespace
{
MurrayTreeParameters
SmallTree(std::uint32_t seed = 3)
{
  MurrayTreeParameters p;
  p.Seed = seed;
  p.RootRadius = 2.5;
  p.MaximumBranches = 51;
  return p;
}

itk::Vector<double, 3>
Spacing(double x, double y, double z)
{
  itk::Vector<double, 3> s;
  s[0] = x;
  s[1] = y;
  s[2] = z;
  return s;
}


Vector3
Unit(const Vector3 & v)
{
  return v / v.GetNorm();
}

/** The nodes a branch touches (indices in tree.GetNodes()). */
std::vector<std::set<std::size_t>>
BranchNodes(const TubeTree & tree)
{
  std::vector<std::set<std::size_t>> nodesOf(tree.GetNumberOfBranches());
  const auto                         nodes = tree.GetNodes();
  for (std::size_t n = 0; n < nodes.size(); ++n)
    for (const auto & end : nodes[n].Ends)
      nodesOf[end.first].insert(n);
  return nodesOf;
}

/** A tree without branch `removed` (expected topology recomputed). */
TubeTree
WithoutBranch(const TubeTree & tree, std::size_t removed)
{
  TubeTree out;
  for (std::size_t b = 0; b < tree.GetNumberOfBranches(); ++b)
    if (b != removed)
      out.AddBranch(tree.GetBranches()[b].Points, tree.GetBranches()[b].Radii);
  out.SetExpectedTopology(out.ComputeTopology());
  return out;
}
} // namespace

// -------------------------------------------------------------- MurrayTree

TEST(MurrayTree, SplitsFollowMurraysLawAndOptimalAngles)
{
  MurrayTreeStatistics stats;
  const TubeTree       tree = MakeMurrayTree(SmallTree(), &stats);
  const auto           nodes = tree.GetNodes();
  std::size_t          splits = 0;
  for (const AxisNode & node : nodes)
  {
    if (node.GetDegree() == 1)
      continue;
    ASSERT_EQ(node.GetDegree(), 3u);
    ++splits;
    std::size_t              parent = TubeTree::NoBranch;
    std::vector<std::size_t> children;
    for (const auto & end : node.Ends)
    {
      if (end.second)
        parent = end.first;
      else
        children.push_back(end.first);
    }
    ASSERT_NE(parent, TubeTree::NoBranch);
    ASSERT_EQ(children.size(), 2u);
    const TubeBranch & p = tree.GetBranches()[parent];
    const double       r0 = p.Radii.back();
    const double       r1 = tree.GetBranches()[children[0]].Radii.front();
    const double       r2 = tree.GetBranches()[children[1]].Radii.front();
    EXPECT_NEAR(r1 * r1 * r1 + r2 * r2 * r2, r0 * r0 * r0, 1e-9 * r0 * r0 * r0);
    const Vector3 d0 = Unit(p.Points.back() - p.Points[p.Points.size() - 2]);
    for (std::size_t k = 0; k < 2; ++k)
    {
      const TubeBranch & c = tree.GetBranches()[children[k]];
      const double       ri = c.Radii.front(), rj = tree.GetBranches()[children[1 - k]].Radii.front();
      const double       expected = (std::pow(r0, 4) + std::pow(ri, 4) - std::pow(rj, 4)) / (2.0 * r0 * r0 * ri * ri);
      EXPECT_NEAR(d0 * Unit(c.Points[1] - c.Points[0]), expected, 1e-9);
    }
    // The daughters and the parent direction are coplanar.
    const Vector3 d1 = Unit(tree.GetBranches()[children[0]].Points[1] - node.Position);
    const Vector3 d2 = Unit(tree.GetBranches()[children[1]].Points[1] - node.Position);
    const Vector3 n = itk::CrossProduct(d1, d2);
    EXPECT_NEAR(n * d0, 0.0, 1e-9);
  }
  EXPECT_EQ(splits, stats.Splits);
  EXPECT_GE(tree.GetNumberOfBranches(), 31u) << "a suite tree should have tens of branches";
  EXPECT_LE(tree.GetNumberOfBranches(), 51u);
  EXPECT_EQ(tree.GetNumberOfBranches(), 1 + 2 * stats.Splits);
  EXPECT_GE(tree.GetMinimumRadius(), 0.5 * (1.0 - 0.05) - 1e-12);
  EXPECT_NEAR(tree.GetMaximumRadius(), 2.5, 1e-12);
}

TEST(MurrayTree, ExpectedTopologyIsTheComputedOne)
{
  for (std::uint32_t seed : { 1u, 2u, 3u })
  {
    MurrayTreeStatistics stats;
    const TubeTree       tree = MakeMurrayTree(SmallTree(seed), &stats);
    const TopologyCounts c = tree.ComputeTopology();
    const TopologyCounts & e = tree.GetExpectedTopology();
    EXPECT_EQ(c.Junctions, e.Junctions) << "seed " << seed;
    EXPECT_EQ(c.Endpoints, e.Endpoints) << "seed " << seed;
    EXPECT_EQ(c.Components, 1u);
    EXPECT_EQ(e.Components, 1u);
    EXPECT_EQ(c.Cycles, 0u);
    EXPECT_EQ(e.Junctions, stats.Splits);
    EXPECT_EQ(e.Endpoints, stats.Tips + 1);
  }
}

TEST(MurrayTree, BranchesThatShareNoNodeKeepTheClearance)
{
  MurrayTreeParameters p = SmallTree(5);
  const TubeTree       tree = MakeMurrayTree(p);
  const auto           nodesOf = BranchNodes(tree);
  double               closest = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < tree.GetNumberOfBranches(); ++a)
  {
    const double len = tree.GetBranchLength(a);
    const auto   n = static_cast<std::size_t>(std::ceil(len / 0.05));
    for (std::size_t b = 0; b < tree.GetNumberOfBranches(); ++b)
    {
      std::vector<std::size_t> shared;
      std::set_intersection(nodesOf[a].begin(), nodesOf[a].end(), nodesOf[b].begin(), nodesOf[b].end(),
                            std::back_inserter(shared));
      if (a == b || !shared.empty())
        continue;
      for (std::size_t i = 0; i <= n; ++i)
      {
        const AxisPoint c = tree.EvaluateBranch(a, len * static_cast<double>(i) / static_cast<double>(n));
        for (std::size_t s = 0; s < tree.GetBranches()[b].GetNumberOfSegments(); ++s)
          closest = std::min(closest, tree.SegmentCanalDistance(c.Position, b, s) - c.Radius);
      }
    }
  }
  EXPECT_GE(closest, p.Clearance - 1e-9) << "surfaces of non-adjacent branches closer than the clearance";
}

TEST(MurrayTree, SameSeedSameTreeOtherSeedOtherTree)
{
  const TubeTree a = MakeMurrayTree(SmallTree(11));
  const TubeTree b = MakeMurrayTree(SmallTree(11));
  const TubeTree c = MakeMurrayTree(SmallTree(12));
  ASSERT_EQ(a.GetNumberOfBranches(), b.GetNumberOfBranches());
  for (std::size_t k = 0; k < a.GetNumberOfBranches(); ++k)
  {
    EXPECT_EQ(a.GetBranches()[k].Points, b.GetBranches()[k].Points);
    EXPECT_EQ(a.GetBranches()[k].Radii, b.GetBranches()[k].Radii);
  }
  EXPECT_NE(a.GetTotalLength(), c.GetTotalLength());
}

TEST(MurrayTree, DefaultTreeIsIssueSized)
{
  // The issue-19 tree: root 8 voxels, tips ~1 voxel at 0.5 mm, a few hundred
  // branches, one connected mask of at most ~300^3 voxels.
  MurrayTreeStatistics stats;
  const TubeTree       tree = MakeMurrayTree(MurrayTreeParameters(), &stats);
  EXPECT_GE(tree.GetNumberOfBranches(), 200u);
  EXPECT_LE(tree.GetNumberOfBranches(), 300u);
  EXPECT_NEAR(tree.GetMinimumRadius(), 0.475, 0.03);
  const auto   mask = Voxelize(tree, Spacing(0.5, 0.5, 0.5));
  const auto   size = mask->GetBufferedRegion().GetSize();
  const double voxels = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  EXPECT_LE(voxels, 1.5 * 300.0 * 300.0 * 300.0) << size;
  EXPECT_EQ(CountConnectedComponents(mask), 1u);
  const TreeMetrics m = EvaluateTree(*MakeGraphFromTree(tree, 0.25), tree);
  EXPECT_DOUBLE_EQ(m.F1, 1.0);
  EXPECT_EQ(m.MatchedJunctions, stats.Splits);
  EXPECT_EQ(m.MatchedEndpoints, stats.Tips + 1);
}

TEST(MurrayTree, BadParametersThrow)
{
  MurrayTreeParameters p;
  p.TerminalRadius = 5.0;
  EXPECT_THROW(MakeMurrayTree(p), std::invalid_argument);
  p = MurrayTreeParameters();
  p.MinimumRadiusRatio = 0.0;
  EXPECT_THROW(MakeMurrayTree(p), std::invalid_argument);
  p = MurrayTreeParameters();
  p.Taper = 0.8;
  EXPECT_THROW(MakeMurrayTree(p), std::invalid_argument);
  p = MurrayTreeParameters();
  p.MaximumLengthFactor = 1.0;
  EXPECT_THROW(MakeMurrayTree(p), std::invalid_argument);
  MurrayTreeParameters one;
  one.MaximumBranches = 1;
  EXPECT_EQ(MakeMurrayTree(one).GetNumberOfBranches(), 1u);
}

// ------------------------------------------------------------- mask tools

TEST(MaskTools, MurrayMaskIsOneComponentAndNoiseStaysOnTheBoundary)
{
  const TubeTree tree = MakeMurrayTree(SmallTree());
  const auto     mask = Voxelize(tree, Spacing(0.5, 0.5, 0.5));
  EXPECT_EQ(CountConnectedComponents(mask), 1u);

  BoundaryNoiseStatistics stats;
  const double            p = 0.3;
  const auto              noisy = AddBoundaryNoise(mask, p, 7, &stats);
  const auto              again = AddBoundaryNoise(mask, p, 7);
  EXPECT_EQ(CountConnectedComponents(noisy), 1u);

  // Boundary layer computed independently with face neighbours.
  const auto  region = mask->GetBufferedRegion();
  std::size_t changed = 0, changedOffBoundary = 0, layer = 0, differFromAgain = 0;
  for (itk::ImageRegionConstIterator<MaskImageType> it(mask, region); !it.IsAtEnd(); ++it)
  {
    const auto idx = it.GetIndex();
    bool       boundary = false;
    for (unsigned d = 0; d < 3; ++d)
      for (int s : { -1, 1 })
      {
        auto j = idx;
        j[d] += s;
        if (region.IsInside(j) && (mask->GetPixel(j) != 0) != (it.Get() != 0))
          boundary = true;
      }
    layer += boundary ? 1 : 0;
    const bool flipped = (noisy->GetPixel(idx) != 0) != (it.Get() != 0);
    changed += flipped ? 1 : 0;
    changedOffBoundary += flipped && !boundary ? 1 : 0;
    differFromAgain += noisy->GetPixel(idx) != again->GetPixel(idx) ? 1 : 0;
  }
  EXPECT_EQ(changedOffBoundary, 0u);
  EXPECT_EQ(differFromAgain, 0u) << "same seed, same noise";
  EXPECT_EQ(layer, stats.InnerLayer + stats.OuterLayer);
  EXPECT_EQ(changed, stats.Removed + stats.Added);
  const double eligible = static_cast<double>(stats.Removable + stats.Addable);
  EXPECT_NEAR(static_cast<double>(changed) / eligible, p, 0.02);
  EXPECT_GT(static_cast<double>(changed) / static_cast<double>(layer), 0.5 * p)
    << "most of the boundary layer may flip";
  EXPECT_GT(stats.Removed, 0u);
  EXPECT_GT(stats.Added, 0u);
}

TEST(MaskTools, MarchingCubesMeshIsClosedOutwardAndOnTheSurface)
{
  // A rotated, anisotropic grid: the mesh must be in physical space.
  const TubeTree tree = MakeRightAngleBranch({ 2.0, 16.0, 0.75, 8.0 });
  const auto     spacing = Spacing(0.4, 0.5, 0.6);
  const auto     mask = Voxelize(tree, spacing, MakeRotation(0.3, -0.4, 0.5), 1.5);
  const TriangleMesh mesh = MakeMarchingCubesMesh(mask);
  ASSERT_GT(mesh.faces.size(), 1000u);
  bool consistent = false;
  EXPECT_EQ(CountNonManifoldEdges(mesh, &consistent), 0u) << "every edge in exactly two faces";
  EXPECT_TRUE(consistent) << "neighbouring faces traverse their shared edge in opposite directions";
  const double volume = SignedVolume(mesh);
  EXPECT_GT(volume, 0.0) << "wound outward";
  EXPECT_NEAR(volume, MaskVolume(mask), 0.1 * MaskVolume(mask));
  double worst = 0.0;
  for (const auto & v : mesh.vertices)
    worst = std::max(worst, std::abs(tree.CanalDistance(v)));
  EXPECT_LE(worst, 0.6) << "vertices within a voxel of the true surface";

  // A left-handed direction: still wound outward.
  auto flipped = MakeRotation(0.0, 0.0, 0.0);
  flipped(0, 0) = -1.0;
  const TriangleMesh mirrored = MakeMarchingCubesMesh(Voxelize(tree, spacing, flipped, 1.5));
  EXPECT_GT(SignedVolume(mirrored), 0.0);
  EXPECT_EQ(CountNonManifoldEdges(mirrored), 0u);
}

TEST(MaskTools, MurrayTreeMarchingCubesIsClosed)
{
  const TubeTree     tree = MakeMurrayTree(SmallTree());
  const auto         mask = Voxelize(tree, Spacing(0.5, 0.5, 0.5));
  const TriangleMesh mesh = MakeMarchingCubesMesh(mask);
  bool               consistent = false;
  EXPECT_EQ(CountNonManifoldEdges(mesh, &consistent), 0u);
  EXPECT_TRUE(consistent);
  EXPECT_GT(SignedVolume(mesh), 0.0);
}

// --------------------------------------------------- artery-vein and right angle

TEST(ArteryVein, GapDecidesTheMaskComponents)
{
  ArteryVeinParameters p;
  p.Gap = 1.0; // two voxels of 0.5 mm
  const TubeTree apart = MakeArteryVeinPair(p);
  const TopologyCounts c = apart.ComputeTopology();
  EXPECT_EQ(c.Junctions, 2u);
  EXPECT_EQ(c.Endpoints, 6u);
  EXPECT_EQ(c.Components, 2u);
  EXPECT_EQ(apart.GetExpectedTopology().Components, 2u);
  EXPECT_EQ(CountConnectedComponents(Voxelize(apart, Spacing(0.5, 0.5, 0.5))), 2u);
  // The walls are Gap apart: the canal distance from the vein's axis to the
  // artery is VeinRadius + Gap.
  const Point3 veinAxisPoint = apart.GetBranches()[3].Points.front();
  EXPECT_NEAR(apart.SegmentCanalDistance(veinAxisPoint, 0, 0), p.VeinRadius + p.Gap, 1e-12);
  // Boundary noise never joins them.
  EXPECT_EQ(CountConnectedComponents(AddBoundaryNoise(Voxelize(apart, Spacing(0.5, 0.5, 0.5)), 0.3, 2)), 2u);
  p.Gap = 0.5; // one voxel
  EXPECT_EQ(CountConnectedComponents(Voxelize(MakeArteryVeinPair(p), Spacing(0.5, 0.5, 0.5))), 2u);

  p.Gap = -0.5; // overlapping by one voxel
  const TubeTree touching = MakeArteryVeinPair(p);
  EXPECT_EQ(touching.GetExpectedTopology().Components, 2u) << "the truth stays two trees";
  EXPECT_EQ(CountConnectedComponents(Voxelize(touching, Spacing(0.5, 0.5, 0.5))), 1u);
  p.Gap = -3.0;
  EXPECT_THROW(MakeArteryVeinPair(p), std::invalid_argument);
}

TEST(RightAngleBranch, TopologyAndMask)
{
  const TubeTree tree = MakeRightAngleBranch();
  const TopologyCounts c = tree.ComputeTopology();
  EXPECT_EQ(c.Junctions, 1u);
  EXPECT_EQ(c.Endpoints, 3u);
  EXPECT_EQ(tree.GetExpectedNumberOfJunctions(), 1u);
  EXPECT_EQ(tree.GetExpectedNumberOfEndpoints(), 3u);
  const Vector3 trunk = tree.GetBranches()[1].Points.back() - tree.GetBranches()[1].Points.front();
  const Vector3 thin = tree.GetBranches()[2].Points.back() - tree.GetBranches()[2].Points.front();
  EXPECT_NEAR(trunk * thin, 0.0, 1e-12);
  EXPECT_EQ(CountConnectedComponents(Voxelize(tree, Spacing(0.5, 0.5, 0.5))), 1u);
  EXPECT_THROW(MakeRightAngleBranch({ 4.0, 40.0, 4.5, 16.0 }), std::invalid_argument);
}

// ------------------------------------------------------------ EvaluateTree

TEST(TreeMetrics, ExactAxisGraphIsPerfect)
{
  const TubeTree tree = MakeMurrayTree(SmallTree());
  const auto     mask = Voxelize(tree, Spacing(0.5, 0.5, 0.5));
  const auto     graph = MakeGraphFromTree(tree, 0.25);
  const TreeMetrics m = EvaluateTree(*graph, tree, TreeMetricOptions(), mask);
  EXPECT_DOUBLE_EQ(m.Precision, 1.0);
  EXPECT_DOUBLE_EQ(m.Recall, 1.0);
  EXPECT_DOUBLE_EQ(m.F1, 1.0);
  for (std::size_t c = 0; c < 4; ++c)
  {
    if (m.ClassSamples[c] > 0)
      EXPECT_DOUBLE_EQ(m.ClassRecall[c], 1.0) << "class " << c;
    else
      EXPECT_TRUE(std::isnan(m.ClassRecall[c]));
  }
  EXPECT_GT(m.ClassSamples[0], 0u);
  EXPECT_GT(m.ClassSamples[1], 0u);
  EXPECT_GT(m.ClassSamples[2], 0u);
  EXPECT_GT(m.ClassSamples[3], 0u) << "the root is 5 voxels thick";
  EXPECT_EQ(m.Components, 1u);
  EXPECT_EQ(m.MaskComponents, 1u);
  EXPECT_EQ(m.TruthJunctions, tree.GetExpectedNumberOfJunctions());
  EXPECT_EQ(m.Junctions, m.TruthJunctions);
  EXPECT_EQ(m.MatchedJunctions, m.TruthJunctions);
  EXPECT_EQ(m.TruthEndpoints, tree.GetExpectedNumberOfEndpoints());
  EXPECT_EQ(m.Endpoints, m.TruthEndpoints);
  EXPECT_EQ(m.MatchedEndpoints, m.TruthEndpoints);
  EXPECT_NEAR(m.TipMean, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.TipWithin2, 1.0);
  EXPECT_NE(FormatTreeMetrics(m).find("f1 1 precision 1 recall 1"), std::string::npos) << FormatTreeMetrics(m);
}

TEST(TreeMetrics, GraphOffsetByTwoRadiiScoresNearZero)
{
  const TubeTree tree = MakeRightAngleBranch();
  Vector3        offset(0.0);
  offset[1] = 2.0 * tree.GetMaximumRadius();
  const TreeMetrics m = EvaluateTree(*MakeGraphFromTree(tree, 0.25, offset), tree);
  EXPECT_LT(m.Precision, 0.05);
  EXPECT_LT(m.Recall, 0.05);
  EXPECT_EQ(m.MatchedEndpoints, 0u);
  EXPECT_NEAR(m.TipMean, offset.GetNorm(), 1e-9);
  EXPECT_DOUBLE_EQ(m.TipWithin2, 0.0);
  // A junction matches within 2 parent radii (the junction region), not beyond.
  EXPECT_EQ(m.MatchedJunctions, 1u);
  offset[1] = 2.5 * tree.GetMaximumRadius();
  EXPECT_EQ(EvaluateTree(*MakeGraphFromTree(tree, 0.25, offset), tree).MatchedJunctions, 0u);
}

TEST(TreeMetrics, RemovedThinBranchLowersItsClassOnly)
{
  const TubeTree tree = MakeMurrayTree(SmallTree());
  // A thin tip branch (radius < 1.5 voxels all along): not a junction's parent.
  const auto  nodesOf = BranchNodes(tree);
  const auto  nodes = tree.GetNodes();
  std::size_t removed = TubeTree::NoBranch;
  for (std::size_t b = 0; b < tree.GetNumberOfBranches() && removed == TubeTree::NoBranch; ++b)
  {
    const auto & br = tree.GetBranches()[b];
    const bool   thin = br.Radii.front() < 0.75;
    const bool   tip = nodes[*nodesOf[b].rbegin()].GetDegree() == 1 || nodes[*nodesOf[b].begin()].GetDegree() == 1;
    if (thin && tip && b != 0)
      removed = b;
  }
  ASSERT_NE(removed, TubeTree::NoBranch);
  const TubeTree    pruned = WithoutBranch(tree, removed);
  const TreeMetrics full = EvaluateTree(*MakeGraphFromTree(tree, 0.25), tree);
  const TreeMetrics m = EvaluateTree(*MakeGraphFromTree(pruned, 0.25), tree);
  EXPECT_DOUBLE_EQ(m.Precision, 1.0);
  EXPECT_LT(m.Recall, 1.0);
  EXPECT_LT(m.ClassRecall[0], 1.0);
  // The branch's share of the thin class is lost (up to its ends, which lie
  // within tolerance of the parent's node and of nothing else).
  const double share = tree.GetBranchLength(removed) / full.Step / static_cast<double>(full.ClassSamples[0]);
  EXPECT_NEAR(1.0 - m.ClassRecall[0], share, 0.3 * share);
  EXPECT_DOUBLE_EQ(m.ClassRecall[2], 1.0);
  EXPECT_EQ(m.TruthJunctions, full.TruthJunctions);
  EXPECT_EQ(m.MatchedJunctions, full.TruthJunctions - 1) << "its parent's split is gone";
  EXPECT_EQ(m.MatchedEndpoints, full.TruthEndpoints - 1) << "its tip is gone";
  EXPECT_LT(m.TipWithin2, 1.0);
  EXPECT_GT(m.TipMax, 2.0 * 0.5);
}

TEST(TreeMetrics, JunctionVerticesWithinALocalRadiusAreOneJunction)
{
  // Truth: a trunk of radius 4 mm with a right-angle branch. Graph: the
  // junction split in two degree-3 vertices 1.5 mm apart along the trunk,
  // each with a short stub, as a centerline method may give.
  const TubeTree tree = MakeRightAngleBranch();
  using GraphType = itk::CenterlineGraph;
  auto graph = GraphType::New();
  auto add = [&](double x, double y, double z) {
    GraphType::Vertex v;
    v.Position[0] = x;
    v.Position[1] = y;
    v.Position[2] = z;
    v.Radius = 1.0;
    return graph->AddVertex(v);
  };
  const auto bottom = add(0, 0, -20), j1 = add(0, 0, 0), j2 = add(0, 0, 1.5), top = add(0, 0, 20);
  const auto tip = add(16, 0, 0), stub = add(-1.0, 0, 1.5);
  graph->AddEdge(bottom, j1);
  graph->AddEdge(j1, j2);
  graph->AddEdge(j2, top);
  graph->AddEdge(j1, tip);
  graph->AddEdge(j2, stub);
  const TreeMetrics m = EvaluateTree(*graph, tree);
  EXPECT_EQ(m.JunctionVertices, 2u);
  EXPECT_EQ(m.Junctions, 1u);
  EXPECT_EQ(m.MatchedJunctions, 1u);
  EXPECT_EQ(m.Endpoints, 4u);
  EXPECT_EQ(m.MatchedEndpoints, 3u);
  EXPECT_THROW(EvaluateTree(*graph, tree, TreeMetricOptions{ 0.0 }), std::invalid_argument);
}
