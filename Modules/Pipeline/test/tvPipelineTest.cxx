/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  RunPipeline on analytic phantoms: the axis, the radius and the topology
 *  of the truth; the same graph for any thread count; the monitor's steps
 *  and abort; bad input.
 *=========================================================================*/
#include "tvPipeline.h"

#include "itkCommand.h"
#include "itkImageRegionIterator.h"
#include "tvGraphMetrics.h"
#include "tvInputError.h"
#include "tvTriangleMesh.h"
#include "tvTubeTree.h"
#include "tvUsageError.h"
#include "tvVoxelize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace
{
using namespace tubevote;
using tubevote::testing::EvaluateGraph;
using tubevote::testing::MakeTubeMesh;
using tubevote::testing::MeshOptions;
using tubevote::testing::Point3;
using tubevote::testing::ToITKMesh;
using tubevote::testing::TubeTree;
using tubevote::testing::Voxelize;

PipelineInput
MeshInput(const TubeTree & tree, double edge = 0.5)
{
  MeshOptions options;
  options.EdgeLength = edge;
  return MakeMeshInput(ToITKMesh(MakeTubeMesh(tree, options)), "phantom.off");
}

PipelineInput
VolumeInput(const TubeTree & tree, double spacing)
{
  itk::Vector<double, 3> s;
  s.Fill(spacing);
  return MakeVolumeInput(Voxelize(tree, s).GetPointer(), PipelineParameters(), "phantom.nrrd");
}

/** Every vertex within `tolerance` mm of the truth axis. */
void
ExpectOnAxis(const itk::CenterlineGraph & graph, const TubeTree & truth, double tolerance)
{
  ASSERT_GT(graph.GetNumberOfVertices(), 0u);
  for (const auto & v : graph.GetVertices())
  {
    Point3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = v.Position[k];
    EXPECT_LE(truth.DistanceToAxis(p), tolerance) << "vertex at " << v.Position;
  }
}

void
ExpectSameGraph(const itk::CenterlineGraph & a, const itk::CenterlineGraph & b)
{
  ASSERT_EQ(a.GetNumberOfVertices(), b.GetNumberOfVertices());
  ASSERT_EQ(a.GetNumberOfEdges(), b.GetNumberOfEdges());
  for (std::size_t i = 0; i < a.GetNumberOfVertices(); ++i)
  {
    EXPECT_EQ(a.GetVertex(i).Position, b.GetVertex(i).Position) << "vertex " << i;
    EXPECT_EQ(a.GetVertex(i).Radius, b.GetVertex(i).Radius) << "vertex " << i;
  }
  for (std::size_t e = 0; e < a.GetNumberOfEdges(); ++e)
  {
    EXPECT_EQ(a.GetEdges()[e], b.GetEdges()[e]) << "edge " << e;
  }
}
} // namespace

TEST(Pipeline, CylinderMeshGivesItsAxisAndRadius)
{
  const double       radius = 2.0;
  const TubeTree     truth = TubeTree::MakeCylinder(24.0, radius);
  PipelineParameters p;
  p.rmax = 3.0;
  const auto result = RunPipeline(MeshInput(truth), p);
  ASSERT_TRUE(result.graph);
  ExpectOnAxis(*result.graph, truth, 0.25);
  EXPECT_EQ(result.graph->GetNumberOfComponents(), 1u);
  EXPECT_EQ(result.graph->GetJunctions().size(), 0u);
  EXPECT_EQ(result.graph->GetEndpoints().size(), 2u);
  std::vector<double> radii;
  for (const auto & v : result.graph->GetVertices())
    radii.push_back(v.Radius);
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  EXPECT_NEAR(radii[radii.size() / 2], radius, 0.1 * radius);
  // Per-face thickness: the distance to the axis where a ray found it.
  ASSERT_EQ(result.thickness.size(), result.summary.numberOfPoints);
  std::size_t nearRadius = 0, measured = 0;
  for (const float t : result.thickness)
  {
    if (std::isnan(t))
      continue;
    ++measured;
    nearRadius += std::abs(t - radius) < 0.25 * radius;
  }
  EXPECT_GT(measured, result.thickness.size() / 2);
  EXPECT_GT(nearRadius, 9 * measured / 10);
  // The tables and the summary follow the graph.
  EXPECT_EQ(result.branches.size(), result.graph->GetBranches().size());
  EXPECT_EQ(result.components.size(), 1u);
  EXPECT_DOUBLE_EQ(result.summary.rmax, 3.0);
  EXPECT_FALSE(result.summary.rmaxEstimated);
  EXPECT_GT(result.summary.gridStep, 0.3);
  EXPECT_FALSE(result.summary.foregroundMask);
  EXPECT_TRUE(result.maps.accumulation); // keepMaps by default
}

TEST(Pipeline, YBranchVolumeEstimatesRmaxAndFindsTheJunction)
{
  const TubeTree truth = TubeTree::MakeYBranch();
  PipelineParameters p; // r_max estimated
  p.keepMaps = true;
  const auto result = RunPipeline(VolumeInput(truth, 0.4), p);
  ASSERT_TRUE(result.graph);
  EXPECT_TRUE(result.summary.rmaxEstimated);
  // 1.2 x (the deepest voxel's distance to the boundary voxels + one voxel):
  // more than the trunk radius (2 mm), so that the rays reach the axis, and
  // at most 1.2 x (2 mm + one voxel).
  EXPECT_GT(result.summary.rmax, 2.0);
  EXPECT_LE(result.summary.rmax, 1.2 * (2.0 + 0.4));
  EXPECT_TRUE(result.summary.foregroundMask);
  EXPECT_EQ(result.graph->GetNumberOfComponents(), 1u);
  EXPECT_EQ(result.graph->GetJunctions().size(), 1u);
  EXPECT_EQ(result.graph->GetEndpoints().size(), 3u);
  ExpectOnAxis(*result.graph, truth, 0.6);
  const auto metrics = EvaluateGraph(*result.graph, truth);
  EXPECT_GT(metrics.Precision, 0.9) << metrics;
  EXPECT_GT(metrics.Recall, 0.85) << metrics;
  EXPECT_LT(metrics.MeanRelativeRadiusError, 0.15) << metrics;
  ASSERT_TRUE(result.maps.accumulation);
  ASSERT_TRUE(result.maps.confidence);
  EXPECT_EQ(result.maps.accumulation->GetSpacing(), result.maps.confidence->GetSpacing());
}

TEST(Pipeline, LabelTagsTheVertices)
{
  const TubeTree truth = TubeTree::MakeCylinder(20.0, 2.0);
  auto           input = VolumeInput(truth, 0.5);
  // The label map: the cylinder is label 5.
  for (itk::ImageRegionIterator<VolumeImageType> it(input.volume, input.volume->GetBufferedRegion()); !it.IsAtEnd(); ++it)
    it.Set(it.Get() != 0.0f ? 5.0f : 0.0f);
  PipelineParameters p;
  p.rmax = 3.0;
  p.label = 5.0;
  const auto result = RunPipeline(input, p);
  ASSERT_GT(result.graph->GetNumberOfVertices(), 0u);
  for (const auto & v : result.graph->GetVertices())
    EXPECT_EQ(v.Label, 5);
  ASSERT_EQ(result.components.size(), 1u);
  EXPECT_EQ(result.components[0].Label, 5);
}

TEST(Pipeline, SameGraphForAnyThreadCount)
{
  const TubeTree     truth = TubeTree::MakeYBranch();
  const auto         mesh = MeshInput(truth);
  const auto         volume = VolumeInput(truth, 0.4);
  PipelineParameters p;
  p.rmax = 3.0;
  p.threads = 1;
  const auto mesh1 = RunPipeline(mesh, p);
  const auto volume1 = RunPipeline(volume, p);
  for (const unsigned threads : { 2u, 3u, 8u })
  {
    p.threads = threads;
    SCOPED_TRACE("threads " + std::to_string(threads));
    ExpectSameGraph(*mesh1.graph, *RunPipeline(mesh, p).graph);
    ExpectSameGraph(*volume1.graph, *RunPipeline(volume, p).graph);
  }
}

TEST(Pipeline, MonitorSeesEveryStepAndTheMaps)
{
  const TubeTree     truth = TubeTree::MakeCylinder(20.0, 2.0);
  PipelineParameters p;
  p.rmax = 3.0;
  p.keepMaps = false; // the monitor still shows them
  auto                     monitor = PipelineMonitor::New();
  std::vector<std::string> names;
  bool                     maps = false;
  double                   last = 0.0;
  monitor->AddObserver(PipelineStepEvent(), [&](const itk::EventObject &) { names.push_back(monitor->GetStepName()); });
  monitor->AddObserver(PipelineMapsEvent(), [&](const itk::EventObject &) {
    maps = monitor->GetMaps().accumulation && monitor->GetMaps().confidence && monitor->GetMaps().radius;
  });
  monitor->AddObserver(itk::ProgressEvent(), [&](const itk::EventObject &) { last = monitor->GetProgress(); });
  const auto result = RunPipeline(MeshInput(truth), p, monitor);
  const std::vector<std::string> expected{ "face normals", "orientation rays", "orientation vote", "normal smoothing",
                                           "accumulation", "confidence",       "geodesic graph",   "clean-up",
                                           "refinement" };
  EXPECT_EQ(names, expected);
  EXPECT_EQ(PipelineStepCount(PipelineInputKind::Mesh, p), expected.size());
  EXPECT_TRUE(maps);
  EXPECT_DOUBLE_EQ(last, 1.0);
  ASSERT_EQ(result.summary.stepTimes.size(), expected.size());
  EXPECT_FALSE(result.maps.accumulation);
}

TEST(Pipeline, AbortStopsTheRun)
{
  const TubeTree     truth = TubeTree::MakeCylinder(20.0, 2.0);
  PipelineParameters p;
  p.rmax = 3.0;
  auto monitor = PipelineMonitor::New();
  monitor->AddObserver(PipelineStepEvent(), [&](const itk::EventObject &) {
    if (monitor->GetStepName() == "accumulation")
      monitor->AbortPipeline();
  });
  EXPECT_THROW(RunPipeline(MeshInput(truth), p, monitor), itk::ProcessAborted);
}

TEST(Pipeline, BadInputThrowsTheCommandLinesErrors)
{
  PipelineParameters p;
  p.rmax = 2.0;
  PipelineInput cloud;
  cloud.kind = PipelineInputKind::PointCloud;
  cloud.name = "two.xyz";
  cloud.points = itk::OrientedPointSet3::New();
  for (unsigned i = 0; i < 2; ++i)
  {
    itk::OrientedPointSet3::PointType q;
    q.Fill(static_cast<float>(i));
    cloud.points->SetPoint(i, q);
  }
  try
  {
    RunPipeline(cloud, p);
    FAIL() << "no exception";
  }
  catch (const InputError & e)
  {
    EXPECT_EQ(std::string(e.what()), "two.xyz: a point cloud needs at least 3 points, got 2");
  }
  p.rmax = 0.0;
  EXPECT_THROW(RunPipeline(MeshInput(TubeTree::MakeCylinder()), p), UsageError);
  p.rmax = -1.0;
  EXPECT_THROW(VerifyPipelineParameters(p), UsageError);
  p.rmax = 3.0;
  p.memoryBudget = 1e6; // bytes: the faces fit (5000 rays), the run does not
  try
  {
    RunPipeline(MeshInput(TubeTree::MakeCylinder()), p);
    FAIL() << "no exception";
  }
  catch (const UsageError & e)
  {
    EXPECT_NE(std::string(e.what()).find("not enough memory"), std::string::npos) << e.what();
  }
}

TEST(ForegroundRule, FindLabelsListsTheNonZeroIntegerValues)
{
  using ImageType = itk::Image<float, 3>;
  auto                  image = ImageType::New();
  ImageType::RegionType region;
  region.SetSize({ { 4, 3, 2 } });
  image->SetRegions(region);
  image->Allocate(true);
  image->SetPixel({ { 1, 1, 0 } }, 7.0f);
  image->SetPixel({ { 2, 1, 1 } }, 3.0f);
  image->SetPixel({ { 3, 2, 1 } }, 7.0f);
  EXPECT_EQ(FindLabels(image), (std::vector<int>{ 3, 7 }));
  image->SetPixel({ { 0, 0, 0 } }, 2.5f);
  EXPECT_THROW(FindLabels(image), UsageError);
  image->FillBuffer(0.0f);
  EXPECT_TRUE(FindLabels(image).empty());
}
