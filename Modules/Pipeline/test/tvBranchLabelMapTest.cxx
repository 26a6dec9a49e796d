/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// tubevote::MakeBranchLabelMap on an analytic Y branch (a trunk and two
// thinner arms, on an offset, 0.5 mm grid) and its exact centerline graph:
// the map lies on the volume's grid, every foreground voxel gets a label,
// the background none, voxels near each axis carry that axis's branch; a
// foreground part out of every branch's reach stays 0 and is counted.

#include "tvBranchLabelMap.h"

#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <set>

namespace
{
using namespace tubevote;
using Point = itk::Point<double, 3>;

/** One straight tube of the phantom: its axis and radius, mm. */
struct Tube
{
  Point  from;
  Point  to;
  double radius;
};

/** Distance from p to the segment [a, b]. */
double
SegmentDistance(const Point & p, const Point & a, const Point & b)
{
  const auto   ab = b - a;
  const auto   ap = p - a;
  const double t = std::min(1.0, std::max(0.0, (ap * ab) / ab.GetSquaredNorm()));
  return (ap - ab * t).GetNorm();
}

Point
MakePoint(double x, double y, double z)
{
  Point p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}

/** The Y: trunk (radius 2) up the z axis to the junction, two arms (radius
 * 1.5) up and out along +x and -x. */
const Point               kJunction = MakePoint(8.75, 13.75, 12.0);
const std::array<Tube, 3> kTubes{ { { MakePoint(8.75, 13.75, 2.5), kJunction, 2.0 },
                                    { kJunction, MakePoint(16.0, 13.75, 22.0), 1.5 },
                                    { kJunction, MakePoint(1.5, 13.75, 22.0), 1.5 } } };
/** A blob (value 2) far from the Y, radius 1.5 mm. */
const Point kBlob = MakePoint(18.0, 23.0, 3.5);

/** 48^3 voxels of 0.5 mm from (-3, 2, 1): 1 inside the Y, 2 in the blob. */
VolumeImageType::Pointer
MakeVolume()
{
  auto                        volume = VolumeImageType::New();
  VolumeImageType::SizeType   size = { { 48, 48, 48 } };
  VolumeImageType::IndexType  start = { { 0, 0, 0 } };
  VolumeImageType::SpacingType spacing;
  spacing.Fill(0.5);
  volume->SetRegions(VolumeImageType::RegionType(start, size));
  volume->SetSpacing(spacing);
  volume->SetOrigin(MakePoint(-3.0, 2.0, 1.0));
  volume->Allocate(true);
  for (itk::ImageRegionIteratorWithIndex<VolumeImageType> it(volume, volume->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    Point p;
    volume->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    for (const auto & tube : kTubes)
    {
      if (SegmentDistance(p, tube.from, tube.to) <= tube.radius)
        it.Set(1.0f);
    }
    if (p.EuclideanDistanceTo(kBlob) <= 1.5)
      it.Set(2.0f);
  }
  return volume;
}

/** The Y's exact graph: a vertex every 0.5 mm on each axis, the junction
 * shared, radius of its tube (the trunk's at the junction). */
itk::CenterlineGraph::Pointer
MakeGraph()
{
  auto                         graph = itk::CenterlineGraph::New();
  itk::CenterlineGraph::Vertex junction;
  junction.Position = kJunction;
  junction.Radius = kTubes[0].radius;
  const auto junctionId = graph->AddVertex(junction);
  for (const auto & tube : kTubes)
  {
    const Point  far = tube.from == kJunction ? tube.to : tube.from;
    const auto   n = static_cast<int>(std::ceil(far.EuclideanDistanceTo(kJunction) / 0.5));
    auto         previous = junctionId;
    for (int i = 1; i <= n; ++i)
    {
      itk::CenterlineGraph::Vertex v;
      const double                 t = static_cast<double>(i) / n;
      for (unsigned int k = 0; k < 3; ++k)
        v.Position[k] = kJunction[k] + t * (far[k] - kJunction[k]);
      v.Radius = tube.radius;
      const auto id = graph->AddVertex(v);
      graph->AddEdge(previous, id);
      previous = id;
    }
  }
  return graph;
}

/** Label (1 + branch id) of the branch along each tube of kTubes. */
std::array<uint16_t, 3>
TubeLabels(const itk::CenterlineGraph & graph)
{
  std::array<uint16_t, 3> labels{ { 0, 0, 0 } };
  const auto              branches = graph.GetBranches();
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    const Point & middle = graph.GetVertex(branches[b][branches[b].size() / 2]).Position;
    const int     tube = middle[2] < kJunction[2] ? 0 : middle[0] > kJunction[0] ? 1 : 2;
    labels[tube] = static_cast<uint16_t>(b + 1);
  }
  return labels;
}

TEST(BranchLabelMap, YBranchEveryForegroundVoxelOnItsBranch)
{
  const auto volume = MakeVolume();
  const auto graph = MakeGraph();
  ASSERT_EQ(graph->GetBranches().size(), 3u);
  const auto tubeLabels = TubeLabels(*graph);
  ASSERT_EQ(std::set<uint16_t>(tubeLabels.begin(), tubeLabels.end()), (std::set<uint16_t>{ 1, 2, 3 }));

  ForegroundRule rule;
  rule.mode = ForegroundRule::Mode::Label;
  rule.label = 1.0f;
  std::size_t unlabelled = 99;
  const auto  labels = MakeBranchLabelMap(volume, rule, *graph, 2.0, &unlabelled);

  EXPECT_EQ(labels->GetLargestPossibleRegion(), volume->GetLargestPossibleRegion());
  EXPECT_EQ(labels->GetSpacing(), volume->GetSpacing());
  EXPECT_EQ(labels->GetOrigin(), volume->GetOrigin());
  EXPECT_EQ(labels->GetDirection(), volume->GetDirection());
  EXPECT_EQ(unlabelled, 0u);

  std::size_t foreground = 0, nearAxis = 0;
  for (itk::ImageRegionConstIteratorWithIndex<VolumeImageType> it(volume, volume->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    const uint16_t label = labels->GetPixel(it.GetIndex());
    if (it.Get() != 1.0f)
    {
      ASSERT_EQ(label, 0u) << "background (or another label) at " << it.GetIndex();
      continue;
    }
    ++foreground;
    ASSERT_GE(label, 1u) << "foreground unlabelled at " << it.GetIndex();
    ASSERT_LE(label, 3u);
    Point p;
    volume->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    if (p.EuclideanDistanceTo(kJunction) < 5.0)
      continue; // where the tubes meet, either may win
    for (std::size_t t = 0; t < kTubes.size(); ++t)
    {
      if (SegmentDistance(p, kTubes[t].from, kTubes[t].to) <= 0.75)
      {
        ++nearAxis;
        EXPECT_EQ(label, tubeLabels[t]) << "voxel " << it.GetIndex() << " near the axis of tube " << t;
      }
    }
  }
  EXPECT_GT(foreground, 1000u);
  EXPECT_GT(nearAxis, 100u);
}

TEST(BranchLabelMap, ForegroundOutOfReachStaysZeroAndIsCounted)
{
  const auto volume = MakeVolume();
  const auto graph = MakeGraph();
  std::size_t blob = 0;
  for (itk::ImageRegionConstIterator<VolumeImageType> it(volume, volume->GetBufferedRegion()); !it.IsAtEnd(); ++it)
    blob += it.Get() == 2.0f;
  ASSERT_GT(blob, 10u);

  std::size_t unlabelled = 0;
  const auto  labels = MakeBranchLabelMap(volume, ForegroundRule(), *graph, 2.0, &unlabelled); // every non-zero voxel
  EXPECT_EQ(unlabelled, blob);
  for (itk::ImageRegionConstIteratorWithIndex<VolumeImageType> it(volume, volume->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    if (it.Get() == 2.0f)
      ASSERT_EQ(labels->GetPixel(it.GetIndex()), 0u) << "blob voxel " << it.GetIndex();
    else if (it.Get() == 1.0f)
      ASSERT_NE(labels->GetPixel(it.GetIndex()), 0u) << "Y voxel " << it.GetIndex();
  }
}

TEST(BranchLabelMap, EmptyGraphLabelsNothing)
{
  const auto  volume = MakeVolume();
  const auto  graph = itk::CenterlineGraph::New();
  std::size_t unlabelled = 0;
  const auto  labels = MakeBranchLabelMap(volume, ForegroundRule(), *graph, 2.0, &unlabelled);
  std::size_t foreground = 0;
  for (itk::ImageRegionConstIteratorWithIndex<VolumeImageType> it(volume, volume->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    foreground += it.Get() != 0.0f;
    ASSERT_EQ(labels->GetPixel(it.GetIndex()), 0u);
  }
  EXPECT_EQ(unlabelled, foreground);
}
} // namespace
