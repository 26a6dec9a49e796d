/*=========================================================================
 *  TubeVote: tests of ConfidenceToCenterlineGraphFilter on analytic
 *  phantoms (canal surfaces sampled as oriented points).
 *=========================================================================*/
#include "itkAccumulationConfidenceImageFilter.h"
#include "itkCenterlineGraphCleanupFilter.h"
#include "itkConfidenceToCenterlineGraphFilter.h"
#include "itkNormalAccumulationImageFilter.h"
#include "tvGraphMetrics.h"
#include "tvSurfaceSampler.h"
#include "tvTubeTree.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <tuple>

namespace
{
using namespace tubevote::testing;
using PointSet = itk::OrientedPointSet3;
using AccumulationFilter = itk::NormalAccumulationImageFilter<PointSet>;
using ConfidenceFilter = itk::AccumulationConfidenceImageFilter<PointSet>;
using GraphFilter = itk::ConfidenceToCenterlineGraphFilter<>;

struct Run
{
  AccumulationFilter::Pointer accumulation;
  ConfidenceFilter::Pointer   confidence;
  GraphFilter::Pointer        graph;
};

Run
Extract(const TubeTree & tree, const SamplingOptions & sampling, double h, unsigned threads = 0)
{
  Run          run;
  auto         points = SampleOrientedPoints(tree, sampling);
  const double rmax = tree.GetMaximumRadius() * 1.2;
  run.accumulation = AccumulationFilter::New();
  run.accumulation->SetInput(points);
  run.accumulation->SetMaximumRadius(rmax);
  AccumulationFilter::SpacingType spacing;
  spacing.Fill(h);
  run.accumulation->SetSpacing(spacing);
  run.confidence = ConfidenceFilter::New();
  run.confidence->SetAccumulationImage(run.accumulation->GetOutput());
  run.confidence->SetPointSet(points);
  run.confidence->SetMaximumRadius(rmax);
  run.graph = GraphFilter::New();
  run.graph->SetConfidenceImage(run.confidence->GetConfidenceOutput());
  run.graph->SetAccumulationImage(run.accumulation->GetOutput());
  run.graph->SetRadiusImage(run.confidence->GetRadiusOutput());
  if (threads)
  {
    run.accumulation->SetNumberOfWorkUnits(threads);
    run.confidence->SetNumberOfWorkUnits(threads);
    run.graph->SetNumberOfWorkUnits(threads);
  }
  run.graph->Update();
  return run;
}

GraphMetrics
Evaluate(const itk::CenterlineGraph * graph, const TubeTree & tree)
{
  MetricOptions options;
  options.EndMargin = tree.GetMaximumRadius();
  return EvaluateGraph(*graph, tree, options);
}
enum class Damage
{
  Full,
  OneSided,
  Holes,
  Noisy,
  NoisyOneSided
};

const char *
Name(Damage d)
{
  const char * names[] = { "full", "one-sided", "holes", "noisy", "noisy one-sided" };
  return names[static_cast<int>(d)];
}

SamplingOptions
Sampling(Damage d)
{
  SamplingOptions s;
  s.Spacing = 0.3;
  s.OneSided = d == Damage::OneSided || d == Damage::NoisyOneSided;
  s.NumberOfHoles = d == Damage::Holes ? 8 : 0;
  s.HoleRadius = 1.5;
  const bool noisy = d == Damage::Noisy || d == Damage::NoisyOneSided;
  s.PositionNoiseSigma = noisy ? 0.1 : 0.0;  // a third of the sample spacing
  s.NormalNoiseSigma = noisy ? 0.15 : 0.0;   // radians
  s.Seed = 5;
  return s;
}

itk::CenterlineGraph::Pointer
Cleaned(const itk::CenterlineGraph * raw)
{
  auto clean = itk::CenterlineGraphCleanupFilter::New();
  clean->SetInput(raw);
  clean->Update();
  itk::CenterlineGraph::Pointer out = clean->GetOutput();
  return out;
}

struct PhantomCase
{
  const char * name;
  TubeTree (*make)();
};

TubeTree
Straight()
{
  return TubeTree::MakeCylinder(30.0, 2.0);
}
TubeTree
Bent()
{
  return TubeTree::MakeTorusArc();
}
TubeTree
YBranch()
{
  return TubeTree::MakeYBranch();
}
TubeTree
ThreeLevelTree()
{
  return TubeTree::MakeBinaryTree();
}
TubeTree
Torus()
{
  return TubeTree::MakeTorus();
}
} // namespace

class PhantomGraph : public ::testing::TestWithParam<std::tuple<PhantomCase, Damage>>
{};

TEST_P(PhantomGraph, MatchesTheTruth)
{
  const auto [phantom, damage] = GetParam();
  const TubeTree tree = phantom.make();
  auto           run = Extract(tree, Sampling(damage), 0.4);
  auto           graph = Cleaned(run.graph->GetOutput());
  const auto     m = Evaluate(graph, tree);
  SCOPED_TRACE(std::string(phantom.name) + " " + Name(damage));
  std::cerr << phantom.name << " " << Name(damage) << ": " << m << "\n";

  const bool   perfect = damage == Damage::Full;
  const double floor = perfect ? 0.95 : 0.9;
  EXPECT_GE(m.Precision, floor) << m;
  EXPECT_GE(m.Recall, floor) << m;
  EXPECT_LE(m.MeanRelativeRadiusError, 0.10) << m;
  EXPECT_EQ(m.NumberOfComponents, 1u) << m;
  const auto expected = tree.GetExpectedTopology();
  if (perfect)
  {
    EXPECT_EQ(m.NumberOfJunctions, expected.Junctions) << m;
    EXPECT_EQ(m.NumberOfEndpoints, expected.Endpoints) << m;
  }
  else
  {
    EXPECT_LE(std::abs(static_cast<int>(m.NumberOfJunctions) - static_cast<int>(expected.Junctions)), 1) << m;
  }
  if (tree.HasCycle())
  {
    EXPECT_EQ(m.NumberOfCycles, 1u) << m;
    EXPECT_EQ(m.NumberOfEndpoints, 0u) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(
  Phantoms,
  PhantomGraph,
  ::testing::Combine(::testing::Values(PhantomCase{ "straight", Straight },
                                       PhantomCase{ "bent", Bent },
                                       PhantomCase{ "ybranch", YBranch },
                                       PhantomCase{ "tree", ThreeLevelTree },
                                       PhantomCase{ "torus", Torus }),
                     ::testing::Values(Damage::Full, Damage::OneSided, Damage::Holes, Damage::Noisy,
                                       Damage::NoisyOneSided)),
  [](const ::testing::TestParamInfo<PhantomGraph::ParamType> & info) {
    std::string name = std::string(std::get<0>(info.param).name) + "_" + Name(std::get<1>(info.param));
    std::replace(name.begin(), name.end(), ' ', '_');
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
  });

TEST(ConfidenceToCenterlineGraphFilter, RawGraphIsPlacedOnTheAxisWithBarycentresInPhysicalSpace)
{
  const TubeTree tree = TubeTree::MakeYBranch();
  auto           run = Extract(tree, Sampling(Damage::Full), 0.4);
  const auto *   g = run.graph->GetOutput();
  ASSERT_GT(g->GetNumberOfVertices(), 20u);
  // Vertices carry the maps' values and lie near the axis.
  std::size_t near = 0;
  for (const auto & v : g->GetVertices())
  {
    EXPECT_GT(v.Radius, 0.0);
    EXPECT_GE(v.Confidence, 0.0);
    EXPECT_LE(v.Confidence, 1.0);
    near += tree.DistanceToAxis(v.Position) < 0.5 * tree.GetMinimumRadius();
  }
  EXPECT_GE(near, 0.9 * g->GetNumberOfVertices());
  // Each kept component of the dilated set gives one connected piece of the
  // raw graph; the raw set may be cut where the confidence dips (the
  // dilation only joins centerline voxels closer than 2 grid steps), and
  // the clean-up's gap bridging joins the pieces into the one tube.
  EXPECT_EQ(g->GetNumberOfComponents(), run.graph->GetNumberOfComponents());
  EXPECT_LE(run.graph->GetNumberOfComponents(), 3u);
  EXPECT_EQ(Cleaned(g)->GetNumberOfComponents(), 1u);
  EXPECT_DOUBLE_EQ(run.graph->GetEffectiveDilationDistance(), 0.8);
  EXPECT_DOUBLE_EQ(run.graph->GetEffectiveGeodesicInterval(), 1.2);
}

TEST(ConfidenceToCenterlineGraphFilter, ThreadCountDoesNotChangeTheGraph)
{
  const TubeTree tree = TubeTree::MakeBinaryTree();
  std::vector<itk::CenterlineGraph::Pointer> graphs;
  for (unsigned threads : { 1u, 2u, 8u })
  {
    auto run = Extract(tree, Sampling(Damage::NoisyOneSided), 0.4, threads);
    graphs.push_back(Cleaned(run.graph->GetOutput()));
  }
  for (int i = 1; i < 3; ++i)
  {
    ASSERT_EQ(graphs[0]->GetNumberOfVertices(), graphs[i]->GetNumberOfVertices());
    EXPECT_EQ(graphs[0]->GetEdges(), graphs[i]->GetEdges());
    for (std::size_t v = 0; v < graphs[0]->GetNumberOfVertices(); ++v)
    {
      EXPECT_EQ(graphs[0]->GetVertex(v).Position, graphs[i]->GetVertex(v).Position);
      EXPECT_EQ(graphs[0]->GetVertex(v).Radius, graphs[i]->GetVertex(v).Radius);
    }
  }
}

// With the rays' maxima, step 1 looks only at their voxels: the same graph
// as the scan of the whole confidence image, vertex for vertex.
TEST(ConfidenceToCenterlineGraphFilter, RayMaximaGiveTheSameGraphAsTheFullScan)
{
  const TubeTree tree = TubeTree::MakeBinaryTree();
  auto           run = Extract(tree, Sampling(Damage::NoisyOneSided), 0.4);
  const auto     scanned = Cleaned(run.graph->GetOutput());
  const auto     scannedVoxels = run.graph->GetNumberOfCenterlineVoxels();
  run.graph->SetRayMaxima(run.confidence->GetRayMaximaOutput());
  run.graph->Update();
  const auto listed = Cleaned(run.graph->GetOutput());
  EXPECT_EQ(run.graph->GetNumberOfCenterlineVoxels(), scannedVoxels);
  ASSERT_EQ(listed->GetNumberOfVertices(), scanned->GetNumberOfVertices());
  EXPECT_EQ(listed->GetEdges(), scanned->GetEdges());
  for (std::size_t v = 0; v < scanned->GetNumberOfVertices(); ++v)
  {
    EXPECT_EQ(listed->GetVertex(v).Position, scanned->GetVertex(v).Position);
    EXPECT_EQ(listed->GetVertex(v).Radius, scanned->GetVertex(v).Radius);
  }
  // The graph is the tree's: 3 junctions and 4 + 1 endpoints.
  EXPECT_EQ(listed->GetJunctions().size(), tree.GetExpectedNumberOfJunctions());
  EXPECT_EQ(listed->GetEndpoints().size(), tree.GetExpectedNumberOfEndpoints());

  // Maxima that are not this image's: a clear error, not a read out of bounds.
  auto bad = GraphFilter::RayMaximumObjectType::New();
  GraphFilter::RayMaximumContainer maxima(1);
  maxima[0].Offset = static_cast<itk::OffsetValueType>(
    run.confidence->GetConfidenceOutput()->GetLargestPossibleRegion().GetNumberOfPixels());
  bad->Set(maxima);
  run.graph->SetRayMaxima(bad);
  try
  {
    run.graph->Update();
    ADD_FAILURE() << "no exception for a maximum outside the image";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("outside the confidence image"), std::string::npos)
      << e.GetDescription();
  }
}

TEST(ConfidenceToCenterlineGraphFilter, EmptyConfidenceMapThrowsAClearError)
{
  using Image = itk::Image<float, 3>;
  auto conf = Image::New();
  conf->SetRegions(itk::Size<3>{ { 10, 10, 10 } });
  conf->Allocate(true);
  conf->FillBuffer(0.2f);
  auto acc = itk::Image<uint32_t, 3>::New();
  acc->SetRegions(conf->GetLargestPossibleRegion());
  acc->Allocate(true);
  auto filter = GraphFilter::New();
  filter->SetConfidenceImage(conf);
  filter->SetAccumulationImage(acc);
  filter->SetRadiusImage(conf);
  try
  {
    filter->Update();
    FAIL() << "no exception";
  }
  catch (const itk::ExceptionObject & e)
  {
    const std::string what = e.GetDescription();
    EXPECT_NE(what.find("No centerline voxel"), std::string::npos) << what;
    EXPECT_NE(what.find("0.2"), std::string::npos) << what; // names the largest confidence
  }
}

// Two runs of centerline voxels along x, on an anisotropic grid, separated
// by `gap` empty voxels. The dilation joins voxels strictly closer than the
// dilation distance (default 2 grid steps h, the largest spacing): with
// spacing 0.5 along x and h = 1, it reaches 3 voxels along x (1.5 mm, not
// 2), so the dilated runs touch across up to 6 empty voxels, and 7 split
// them. The vertices
// keep the physical positions of the voxels.
TEST(ConfidenceToCenterlineGraphFilter, DilationJoinsVoxelsCloserThanTheDistanceInPhysicalSpace)
{
  using Image = itk::Image<float, 3>;
  for (const unsigned gap : { 6u, 7u })
  {
    SCOPED_TRACE("gap of " + std::to_string(gap) + " voxels");
    auto conf = Image::New();
    conf->SetRegions(itk::Size<3>{ { 40, 9, 9 } });
    const double spacing[3] = { 0.5, 1.0, 1.0 };
    conf->SetSpacing(spacing);
    const double origin[3] = { 10.0, -4.0, 2.0 };
    conf->SetOrigin(origin);
    conf->Allocate(true);
    auto acc = itk::Image<uint32_t, 3>::New();
    acc->CopyInformation(conf);
    acc->SetRegions(conf->GetLargestPossibleRegion());
    acc->Allocate(true);
    auto radius = Image::New();
    radius->CopyInformation(conf);
    radius->SetRegions(conf->GetLargestPossibleRegion());
    radius->Allocate(true);
    unsigned x = 2;
    for (unsigned run = 0; run < 2; ++run, x += gap)
    {
      for (unsigned k = 0; k < 12; ++k, ++x)
      {
        const itk::Index<3> idx{ { x, 4, 4 } };
        conf->SetPixel(idx, 0.9f);
        acc->SetPixel(idx, 10);
        radius->SetPixel(idx, 1.5f);
      }
    }
    auto filter = GraphFilter::New();
    filter->SetConfidenceImage(conf);
    filter->SetAccumulationImage(acc);
    filter->SetRadiusImage(radius);
    filter->Update();
    EXPECT_DOUBLE_EQ(filter->GetEffectiveDilationDistance(), 2.0);
    const auto * g = filter->GetOutput();
    EXPECT_EQ(filter->GetNumberOfComponents(), gap <= 6 ? 1u : 2u);
    EXPECT_EQ(g->GetNumberOfComponents(), gap <= 6 ? 1u : 2u);
    EXPECT_EQ(g->GetJunctions().size(), 0u);
    for (const auto & v : g->GetVertices())
    {
      EXPECT_NEAR(v.Position[1], 0.0, 1e-9);
      EXPECT_NEAR(v.Position[2], 6.0, 1e-9);
      EXPECT_GE(v.Position[0], 11.0 - 1e-9);
      EXPECT_NEAR(v.Radius, 1.5, 1e-6);
    }
  }
}

TEST(ConfidenceToCenterlineGraphFilter, DilationOffsetsAreTheVoxelsStrictlyInsideThePhysicalBall)
{
  // Isotropic, distance 2 steps: |o|^2 in {0, 1, 2, 3} (1 + 6 + 12 + 8);
  // the 6 offsets at exactly 2 steps are left out.
  GraphFilter::SpacingType iso;
  iso.Fill(1.0);
  const auto ball = GraphFilter::GetDilationOffsets(iso, 2.0);
  EXPECT_EQ(ball.size(), 27u);
  for (const auto & o : ball)
  {
    EXPECT_LT(o[0] * o[0] + o[1] * o[1] + o[2] * o[2], 4) << o;
  }
  // Slices 2 mm apart: z = +-1 lies at exactly the distance, so only the
  // disc of the middle slice (1 + 4 + 4) is left.
  GraphFilter::SpacingType thick;
  thick[0] = 1.0;
  thick[1] = 1.0;
  thick[2] = 2.0;
  const auto disc = GraphFilter::GetDilationOffsets(thick, 2.0);
  EXPECT_EQ(disc.size(), 9u);
  for (const auto & o : disc)
  {
    EXPECT_EQ(o[2], 0) << o;
  }
  // Just over the distance: the 4 in-slice offsets at 2 mm and the voxel
  // right above and right below come in (13 + 2).
  EXPECT_EQ(GraphFilter::GetDilationOffsets(thick, 2.001).size(), 15u);
}

TEST(ConfidenceToCenterlineGraphFilter, StartPointOutsideTheSetSnapsToTheNearestVoxel)
{
  const TubeTree tree = TubeTree::MakeCylinder(30.0, 2.0);
  auto           run = Extract(tree, Sampling(Damage::Full), 0.4);
  // Far outside the tube, beyond its top end.
  GraphFilter::PointType start;
  start[0] = 10.0;
  start[1] = 0.0;
  start[2] = 40.0;
  run.graph->SetStartPoint(start);
  run.graph->Update();
  const auto * g = run.graph->GetOutput();
  ASSERT_GT(g->GetNumberOfVertices(), 10u);
  // Vertex 0 is the start region: at the top end of the tube.
  EXPECT_GT(g->GetVertex(0).Position[2], 13.0);
  auto clean = Cleaned(g);
  const auto m = Evaluate(clean, tree);
  EXPECT_GE(m.Recall, 0.95) << m;
  EXPECT_EQ(m.NumberOfEndpoints, 2u) << m;
}

TEST(ConfidenceToCenterlineGraphFilter, RejectsBadParameters)
{
  auto filter = GraphFilter::New();
  auto image = itk::Image<float, 3>::New();
  image->SetRegions(itk::Size<3>{ { 4, 4, 4 } });
  image->Allocate(true);
  auto acc = itk::Image<uint32_t, 3>::New();
  acc->SetRegions(image->GetLargestPossibleRegion());
  acc->Allocate(true);
  filter->SetConfidenceImage(image);
  filter->SetAccumulationImage(acc);
  filter->SetRadiusImage(image);
  auto error = [&filter]() -> std::string {
    try
    {
      filter->Update();
    }
    catch (const itk::ExceptionObject & e)
    {
      return e.GetDescription();
    }
    return "";
  };
  filter->SetConfidenceThreshold(1.5);
  EXPECT_NE(error().find("ConfidenceThreshold"), std::string::npos);
  filter->SetConfidenceThreshold(0.5);
  filter->SetGeodesicInterval(0.5); // below the 1 mm spacing
  EXPECT_NE(error().find("GeodesicInterval"), std::string::npos);
  filter->SetGeodesicInterval(0.0);
  filter->SetDilationDistance(-1.0);
  EXPECT_NE(error().find("DilationDistance"), std::string::npos);
}
