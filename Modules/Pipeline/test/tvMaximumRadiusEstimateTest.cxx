/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// tubevote::EstimateMaximumRadius without a distance map of the box: on a
// cylinder and a ball of known radius it is 1.2 x the radius within a
// voxel; on a branching union of tubes on an anisotropic grid it
// equals the largest value of ITK's signed Maurer distance map (the former
// method) to float rounding; it does not depend on the number of threads.

#include "tvMaximumRadiusEstimate.h"
#include "tvPredicateMask.h"

#include "itkImageRegionConstIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace
{
using MaskType = itk::Image<uint8_t, 3>;
using Point = itk::Point<double, 3>;

/** A mask of `size` voxels at `spacing`, 1 where inside(p), one voxel of
 * background around. */
MaskType::Pointer
MakeMask(const itk::Size<3> & size, const MaskType::SpacingType & spacing, const std::function<bool(const Point &)> & inside)
{
  return tubevote::testing::MakePredicateMask(size, spacing, inside);
}

/** The former estimate: the largest value of the signed Maurer distance map. */
double
MaurerEstimate(const MaskType * mask)
{
  auto distance = itk::SignedMaurerDistanceMapImageFilter<MaskType, itk::Image<float, 3>>::New();
  distance->SetInput(mask);
  distance->SetUseImageSpacing(true);
  distance->SetInsideIsPositive(true);
  distance->SetSquaredDistance(true);
  distance->Update();
  float largest = 0.0f;
  for (itk::ImageRegionConstIterator<itk::Image<float, 3>> it(distance->GetOutput(), mask->GetBufferedRegion());
       !it.IsAtEnd();
       ++it)
    largest = std::max(largest, it.Get());
  const auto & s = mask->GetSpacing();
  return 1.2 * (std::sqrt(static_cast<double>(largest)) + std::max({ s[0], s[1], s[2] }));
}

/** Distance from p to the segment a-b. */
double
SegmentDistance(const Point & p, const Point & a, const Point & b)
{
  const auto   ab = b - a;
  const double t = std::clamp(((p - a) * ab) / (ab * ab), 0.0, 1.0);
  return (p - (a + ab * t)).GetNorm();
}

MaskType::SpacingType
Spacing(double x, double y, double z)
{
  MaskType::SpacingType s;
  s[0] = x;
  s[1] = y;
  s[2] = z;
  return s;
}

TEST(MaximumRadiusEstimate, CylinderOfKnownRadius)
{
  constexpr double radius = 6.0;
  const auto       mask = MakeMask({ { 40, 40, 60 } }, Spacing(0.5, 0.5, 0.5), [](const Point & p) {
    return std::hypot(p[0] - 10.0, p[1] - 10.0) < radius;
  });
  const double rmax = tubevote::EstimateMaximumRadius(mask);
  // 1.2 x (inscribed radius + one voxel): the distance to the contour
  // voxels' centres falls short of the radius by up to a voxel, which the
  // added voxel makes up (measured: 5.82 mm for 6).
  EXPECT_NEAR(rmax / 1.2, radius, 0.5);
}

TEST(MaximumRadiusEstimate, BallOfKnownRadius)
{
  constexpr double radius = 9.0;
  const auto       mask = MakeMask({ { 50, 50, 50 } }, Spacing(0.4, 0.4, 0.4), [](const Point & p) {
    return (p - Point(std::array<double, 3>{ 10.0, 10.0, 10.0 }.data())).GetNorm() < radius;
  });
  const double rmax = tubevote::EstimateMaximumRadius(mask);
  EXPECT_NEAR(rmax / 1.2, radius, 0.4); // measured: 8.71 mm for 9
}

/** Three tubes of radii 3, 2 and 1.2 mm meeting at a junction, a ball of
 * radius 3.5 on one end, on a 0.4 x 0.5 x 0.7 mm grid. */
MaskType::Pointer
BranchingMask()
{
  const Point j(std::array<double, 3>{ 12.0, 12.0, 15.0 }.data());
  const Point a(std::array<double, 3>{ 12.0, 12.0, 2.0 }.data());
  const Point b(std::array<double, 3>{ 4.0, 20.0, 28.0 }.data());
  const Point c(std::array<double, 3>{ 21.0, 6.0, 27.0 }.data());
  return MakeMask({ { 64, 56, 44 } }, Spacing(0.4, 0.5, 0.7), [=](const Point & p) {
    return SegmentDistance(p, a, j) < 3.0 || SegmentDistance(p, j, b) < 2.0 || SegmentDistance(p, j, c) < 1.2 ||
           (p - b).GetNorm() < 3.5;
  });
}

TEST(MaximumRadiusEstimate, EqualsTheDistanceMapMaximum)
{
  const auto mask = BranchingMask();
  EXPECT_NEAR(tubevote::EstimateMaximumRadius(mask), MaurerEstimate(mask), 1e-6);
  const auto thin = MakeMask({ { 30, 30, 30 } }, Spacing(0.5, 0.5, 0.5), [](const Point & p) {
    return std::hypot(p[0] - 7.0, p[2] - 7.3) < 0.6;
  });
  EXPECT_NEAR(tubevote::EstimateMaximumRadius(thin), MaurerEstimate(thin), 1e-6);
}

TEST(MaximumRadiusEstimate, SameForAnyNumberOfThreads)
{
  const auto   mask = BranchingMask();
  const auto   saved = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  double       results[3];
  unsigned int threads[3] = { 1, 2, 7 };
  for (int i = 0; i < 3; ++i)
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads[i]);
    results[i] = tubevote::EstimateMaximumRadius(mask);
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(saved);
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
}
} // namespace
