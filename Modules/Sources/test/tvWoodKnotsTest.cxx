/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Wood knots (issue 8): a knot mask (12 cones from the pith, Testing/Phantoms
// tvWoodKnots.h) through the volume pipeline of the command line
// (SegmentationToOrientedPoints -> vote -> graph -> clean-up) and the branch
// measurements: one component per knot, its insertion angle, length and
// radius at the outer end against the truth. See Documentation/WoodKnots.md.
#include "itkCenterlineGraphMeasurements.h"
#include "itkOrientedPointsToCenterlineGraphFilter.h"
#include "itkSegmentationToOrientedPointsFilter.h"
#include "tvVoxelize.h"
#include "tvWoodKnots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>

namespace
{
using namespace tubevote::testing;
using PointSetType = itk::OrientedPointSet3;
using SegmentationType = itk::SegmentationToOrientedPointsFilter<MaskImageType, PointSetType>;
using VoteType = itk::OrientedPointsToCenterlineGraphFilter<PointSetType>;

struct KnotRun
{
  std::vector<WoodKnot>               knots;
  itk::CenterlineGraph::Pointer       graph;
  std::vector<itk::BranchMeasurement> branches;
  std::vector<itk::ComponentSummary>  components;
  std::size_t                         droppedByGraph{ 0 };
  std::size_t                         bridges{ 0 };
};

/** Runs the pipeline with the command line's volume defaults. */
const KnotRun &
RunKnots()
{
  static KnotRun run;
  if (run.graph)
    return run;
  WoodKnotsParameters parameters;
  TubeTree            tree = MakeWoodKnots(parameters, run.knots);
  itk::Vector<double, 3> spacing;
  spacing.Fill(1.25);
  auto mask = Voxelize(tree, spacing, itk::Matrix<double, 3, 3>::GetIdentity(), 4.0);

  auto boundary = SegmentationType::New();
  boundary->SetInput(mask);
  boundary->Update();

  double largestRadius = 0.0;
  for (const auto & k : run.knots)
    largestRadius = std::max(largestRadius, k.BaseRadius);
  auto vote = VoteType::New();
  vote->SetInput(boundary->GetOutput());
  vote->SetMaximumRadius(1.2 * largestRadius); // the CLI's automatic r_max
  VoteType::AccumulationFilterType::SpacingType gridSpacing;
  gridSpacing.Fill(1.25);
  vote->GetAccumulationFilter()->SetSpacing(gridSpacing);
  vote->GetConfidenceFilter()->SetMinimumAccumulation(3); // CLI default
  vote->Update();
  run.graph = vote->GetOutput();
  run.droppedByGraph = vote->GetGraphFilter()->GetNumberOfDroppedComponents();
  run.bridges = vote->GetCleanupFilter()->GetNumberOfBridges();
  auto measurements = itk::CenterlineGraphMeasurements::New();
  measurements->SetGraph(run.graph);
  measurements->Compute();
  run.branches = measurements->GetBranchMeasurements();
  run.components = measurements->GetComponentSummaries();
  return run;
}

/** The knot nearest (mean axis distance) to a component's vertices. */
std::size_t
MatchKnot(const KnotRun & run, std::size_t component, const std::vector<std::size_t> & componentOf)
{
  std::vector<double> sum(run.knots.size(), 0.0);
  for (std::size_t v = 0; v < run.graph->GetNumberOfVertices(); ++v)
  {
    if (componentOf[v] != component)
      continue;
    const auto & p = run.graph->GetVertex(v).Position;
    for (std::size_t k = 0; k < run.knots.size(); ++k)
    {
      const auto & knot = run.knots[k];
      const double s = std::clamp(knot.AxisCoordinate(p), 0.0, knot.Length);
      sum[k] += (p - (knot.Start + knot.Direction * s)).GetNorm();
    }
  }
  return static_cast<std::size_t>(std::min_element(sum.begin(), sum.end()) - sum.begin());
}
} // namespace

TEST(WoodKnots, PhantomTruthIsConsistent)
{
  std::vector<WoodKnot> knots;
  const TubeTree        tree = MakeWoodKnots(WoodKnotsParameters(), knots);
  ASSERT_EQ(knots.size(), 12u);
  ASSERT_EQ(tree.GetNumberOfBranches(), 12u);
  for (const auto & k : knots)
  {
    EXPECT_GE(k.InsertionAngle, 50.0);
    EXPECT_LE(k.InsertionAngle, 80.0);
    EXPECT_GE(k.Length, 40.0);
    EXPECT_LE(k.Length, 120.0);
    EXPECT_GE(k.BaseRadius, 5.0);
    EXPECT_LE(k.BaseRadius, 15.0);
    EXPECT_NEAR(std::acos(k.Direction[2]) * 180.0 / 3.14159265358979323846, k.InsertionAngle, 1e-9);
    EXPECT_NEAR(k.Start[0], 0.0, 1e-12);
    EXPECT_NEAR(k.Start[1], 0.0, 1e-12);
    EXPECT_NEAR(k.RadiusAt(k.Length), k.BaseRadius, 1e-12);
  }
  EXPECT_EQ(tree.ComputeTopology().Components, 12u);
  WoodKnotsParameters tight;
  tight.HeightStep = 2.0;
  EXPECT_THROW(MakeWoodKnots(tight, knots), std::invalid_argument);
}

TEST(WoodKnots, EveryKnotIsOneComponentWithItsAngleLengthAndRadius)
{
  const KnotRun & run = RunKnots();
  const auto &    graph = *run.graph;
  std::size_t     componentCount = 0;
  const auto      componentOf = graph.GetConnectedComponents(&componentCount);
  EXPECT_EQ(componentCount, run.knots.size());
  // A stray cluster of one centerline voxel may be dropped
  // (MinimumComponentSize 2); the count is reported, no knot is lost (below).
  std::cout << "dropped clusters: " << run.droppedByGraph << "\n";
  EXPECT_EQ(run.bridges, 0u); // no bridge between knots

  std::map<std::size_t, std::size_t> knotOfComponent;
  std::vector<int>                   hits(run.knots.size(), 0);
  for (std::size_t c = 0; c < componentCount; ++c)
  {
    knotOfComponent[c] = MatchKnot(run, c, componentOf);
    ++hits[knotOfComponent[c]];
  }
  for (std::size_t k = 0; k < run.knots.size(); ++k)
    EXPECT_EQ(hits[k], 1) << "knot " << k;

  std::cout << " knot angle  meas   | length  meas   expect | r_base r_end  truth@end | s_in   s_out\n";
  for (std::size_t c = 0; c < componentCount; ++c)
  {
    // The knot's branch: the longest branch of its component.
    const itk::BranchMeasurement * main = nullptr;
    for (const auto & b : run.branches)
      if (b.ComponentId == c && (main == nullptr || b.Length > main->Length))
        main = &b;
    ASSERT_NE(main, nullptr) << "component " << c << " has no branch";
    const WoodKnot & knot = run.knots[knotOfComponent[c]];
    const auto &     p0 = graph.GetVertex(main->StartVertex);
    const auto &     p1 = graph.GetVertex(main->EndVertex);
    const bool       startIsInner = knot.AxisCoordinate(p0.Position) < knot.AxisCoordinate(p1.Position);
    const double     sInner = knot.AxisCoordinate(startIsInner ? p0.Position : p1.Position);
    const double     sOuter = knot.AxisCoordinate(startIsInner ? p1.Position : p0.Position);
    const double     outerRadius = startIsInner ? main->EndRadius : main->StartRadius;
    // Fair length: the centerline starts where the cone is thick enough to
    // vote (a few mm from the pith, where the truth radius is ~1 mm) and,
    // with the rounded outer end of this phantom, stops within ~2 mm of the
    // outer end. The knot length from the pith adds the gap between the
    // inner end and the pith along the chord, from measured values only:
    // rho / sin(angle), rho the distance of the inner end to the pith (the z
    // axis). See Documentation/WoodKnots.md.
    const auto & inner = (startIsInner ? p0 : p1).Position;
    const double rho = std::hypot(inner[0], inner[1]);
    const double corrected = main->Length + rho / std::sin(main->AngleToReferenceAxis * 3.14159265358979323846 / 180.0);
    std::cout << std::fixed << std::setprecision(2) << std::setw(4) << knotOfComponent[c] << " " << std::setw(6)
              << knot.InsertionAngle << " " << std::setw(6) << main->AngleToReferenceAxis << " | " << std::setw(6)
              << knot.Length << " " << std::setw(6) << main->Length << " " << std::setw(6) << corrected << " | "
              << std::setw(6) << knot.BaseRadius << " " << std::setw(6) << outerRadius << " " << std::setw(6)
              << knot.RadiusAt(sOuter) << " | " << std::setw(6) << sInner << " " << std::setw(6) << sOuter << "\n";
    EXPECT_NEAR(main->AngleToReferenceAxis, knot.InsertionAngle, 3.0) << "knot " << knotOfComponent[c];
    // Within 5%, allowing the open-end shortfall of up to one end radius.
    EXPECT_LE(corrected, 1.05 * knot.Length) << "knot " << knotOfComponent[c];
    EXPECT_GE(corrected + outerRadius, 0.95 * knot.Length) << "knot " << knotOfComponent[c];
    EXPECT_GE(sOuter, knot.Length - outerRadius) << "knot " << knotOfComponent[c];
    EXPECT_NEAR(outerRadius, knot.BaseRadius, 0.15 * knot.BaseRadius) << "knot " << knotOfComponent[c];
    // The knot's branch carries most of its component (spurs are short).
    EXPECT_GT(main->Length, 0.8 * run.components[c].TotalLength) << "knot " << knotOfComponent[c];
  }
}
