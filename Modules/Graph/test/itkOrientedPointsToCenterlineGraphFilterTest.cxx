/*=========================================================================
 *  TubeVote: tests of the one-call OrientedPointsToCenterlineGraphFilter.
 *=========================================================================*/
#include "itkOrientedPointsToCenterlineGraphFilter.h"
#include "tvGraphMetrics.h"
#include "tvSurfaceSampler.h"
#include "tvTubeTree.h"

#include <gtest/gtest.h>

using namespace tubevote::testing;

TEST(OrientedPointsToCenterlineGraphFilter, OneCallMatchesTheTruthAndExposesTheMaps)
{
  const TubeTree  tree = TubeTree::MakeYBranch();
  SamplingOptions sampling;
  sampling.Spacing = 0.3;
  sampling.OneSided = true;
  auto points = SampleOrientedPoints(tree, sampling);

  using Filter = itk::OrientedPointsToCenterlineGraphFilter<>;
  auto filter = Filter::New();
  filter->SetInput(points);
  filter->SetMaximumRadius(2.4);
  Filter::AccumulationFilterType::SpacingType spacing;
  spacing.Fill(0.4);
  filter->GetAccumulationFilter()->SetSpacing(spacing);
  filter->Update();

  EXPECT_DOUBLE_EQ(filter->GetConfidenceFilter()->GetEffectiveAccumulationDistance(),
                   filter->GetAccumulationFilter()->GetEffectiveAccumulationDistance());
  MetricOptions options;
  options.EndMargin = tree.GetMaximumRadius();
  const auto m = EvaluateGraph(*filter->GetOutput(), tree, options);
  EXPECT_GE(m.Precision, 0.9) << m;
  EXPECT_GE(m.Recall, 0.9) << m;
  EXPECT_EQ(m.NumberOfJunctions, 1u) << m;
  EXPECT_EQ(m.NumberOfEndpoints, 3u) << m;
  EXPECT_EQ(m.NumberOfComponents, 1u) << m;

  // The maps are the outputs of the steps, on one grid.
  const auto region = filter->GetAccumulationOutput()->GetLargestPossibleRegion();
  EXPECT_EQ(filter->GetConfidenceOutput()->GetLargestPossibleRegion(), region);
  EXPECT_EQ(filter->GetRadiusOutput()->GetLargestPossibleRegion(), region);
  EXPECT_EQ(filter->GetVotesOutput()->GetLargestPossibleRegion(), region);
  EXPECT_EQ(filter->GetConfidenceOutput()->GetSpacing()[0], 0.4);
  EXPECT_EQ(filter->GetRayMaxima().size(), points->GetNumberOfPoints());

  // Without clean-up, the raw graph has spurs: more endpoints.
  filter->CleanupOff();
  filter->Update();
  EXPECT_GT(filter->GetOutput()->GetEndpoints().size(), 3u);
  // A parameter of a step re-runs the pipeline.
  filter->CleanupOn();
  filter->GetGraphFilter()->SetConfidenceThreshold(0.99);
  filter->Update();
  EXPECT_LT(filter->GetGraphFilter()->GetNumberOfCenterlineVoxels(), static_cast<itk::SizeValueType>(m.NumberOfVertices * 10));
}

TEST(OrientedPointsToCenterlineGraphFilter, RefinementBringsAThinTubeNearerItsAxis)
{
  // A tube 1 mm in radius, oblique to a 0.8 mm grid: the barycentres of the
  // confident voxels are quantised by the grid; the refinement moves the
  // vertices to the rays' centre. Same topology either way.
  const TubeTree  tree = TubeTree::MakeCylinder(24.0, 1.0, TubeTree::MakeVector(0.3, 0.5, 1.0));
  SamplingOptions sampling;
  sampling.Spacing = 0.2;
  auto points = SampleOrientedPoints(tree, sampling);

  using Filter = itk::OrientedPointsToCenterlineGraphFilter<>;
  auto filter = Filter::New();
  filter->SetInput(points);
  filter->SetMaximumRadius(2.0);
  Filter::AccumulationFilterType::SpacingType spacing;
  spacing.Fill(0.8);
  filter->GetAccumulationFilter()->SetSpacing(spacing);
  MetricOptions options;
  options.EndMargin = 2.0;
  options.Tolerance = 0.5;

  filter->RefinementOff();
  filter->Update();
  const auto before = EvaluateGraph(*filter->GetOutput(), tree, options);
  filter->RefinementOn();
  filter->Update();
  const auto after = EvaluateGraph(*filter->GetOutput(), tree, options);
  std::cout << "without refinement: " << before << "\nwith refinement: " << after << std::endl;
  EXPECT_EQ(filter->GetRefinementFilter()->GetGridStep(), 0.8);
  EXPECT_GT(filter->GetRefinementFilter()->GetNumberOfMovedVertices(), after.NumberOfVertices / 2);
  EXPECT_EQ(after.NumberOfComponents, 1u) << after;
  EXPECT_EQ(after.NumberOfEndpoints, 2u) << after;
  EXPECT_EQ(after.NumberOfVertices, before.NumberOfVertices);
  // Measured: 0.13 mm -> 0.06 mm. The largest distance is at the tube's
  // open ends, past the truth, and does not change.
  EXPECT_LT(after.MeanDistance, 0.6 * before.MeanDistance);
  EXPECT_LT(after.MeanDistance, 0.08);
  EXPECT_GE(after.Precision, before.Precision);
}
