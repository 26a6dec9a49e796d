/*=========================================================================
 *  TubeVote: tests of AccumulationConfidenceImageFilter against analytic
 *  tubes (straight, one-sided, cone, torus arc) on oriented and anisotropic
 *  grids.
 *=========================================================================*/
#include "itkAccumulationConfidenceImageFilter.h"
#include "itkNormalAccumulationImageFilter.h"
#include "tvCoreTestPhantoms.h"

#include "itkImageRegionConstIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <set>

namespace
{
using PointSet = itk::OrientedPointSet3;
using AccumulationFilter = itk::NormalAccumulationImageFilter<PointSet>;
using ConfidenceFilter = itk::AccumulationConfidenceImageFilter<PointSet>;
using FloatImage = ConfidenceFilter::OutputImageType;
using Vec = tvtest::Vec;

struct Vote
{
  AccumulationFilter::Pointer accumulation;
  ConfidenceFilter::Pointer   confidence;
};

Vote
RunVote(const PointSet * ps, double rmax, const itk::Vector<double, 3> & spacing,
        const FloatImage::DirectionType & direction, unsigned threads = 0,
        ConfidenceFilter::RadiusEstimatorEnum estimator = ConfidenceFilter::RadiusEstimatorEnum::Mean)
{
  Vote v;
  v.accumulation = AccumulationFilter::New();
  v.accumulation->SetInput(ps);
  v.accumulation->SetMaximumRadius(rmax);
  AccumulationFilter::SpacingType s;
  for (int k = 0; k < 3; ++k)
  {
    s[k] = spacing[k];
  }
  v.accumulation->SetSpacing(s);
  v.accumulation->SetDirection(direction);
  v.confidence = ConfidenceFilter::New();
  v.confidence->SetAccumulationImage(v.accumulation->GetOutput());
  v.confidence->SetPointSet(ps);
  v.confidence->SetMaximumRadius(rmax);
  v.confidence->SetRadiusEstimator(estimator);
  if (threads)
  {
    v.accumulation->SetNumberOfWorkUnits(threads);
    v.confidence->SetNumberOfWorkUnits(threads);
  }
  v.confidence->Update();
  return v;
}

/** A tube of radius r along coordinate axis `axisIndex` from the origin,
 * `length` mm long, sampled every 0.5 mm. */
auto
AxialTube(unsigned int axisIndex, double length, double r)
{
  Vec c0, axis;
  c0.Fill(0.0);
  axis.Fill(0.0);
  axis[axisIndex] = 1.0;
  return tvtest::Frustum(c0, axis, length, r, r, 0.5);
}

/** RunVote on a 1 mm grid with the identity direction. */
Vote
RunVoteOnUnitGrid(const PointSet * ps, double rmax,
                  ConfidenceFilter::RadiusEstimatorEnum estimator = ConfidenceFilter::RadiusEstimatorEnum::Mean)
{
  itk::Vector<double, 3> spacing;
  spacing.Fill(1.0);
  FloatImage::DirectionType identity;
  identity.SetIdentity();
  return RunVote(ps, rmax, spacing, identity, 0, estimator);
}

struct AxisCheck
{
  double maxDistance = 0;     // of confident voxels to the axis, mm
  double coverage = 0;        // fraction of the axis within `reach` of a confident voxel
  double meanRadiusError = 0; // relative, radius image at confident voxels against the truth
  int    voxels = 0;
};

/** An analytic axis: position and tube radius at arc length s in [0, length]. */
struct Axis
{
  std::function<itk::Point<double, 3>(double)> at;
  std::function<double(double)>                radius;
  double                                       length;
};

/** Compares the voxels with confidence >= threshold with the axis: their
 * distance to it, the fraction of the axis that lies within `reach` mm of
 * one of them, and their radius estimate. */
AxisCheck
CheckAgainstAxis(ConfidenceFilter * f, const Axis & axis, double reach, double threshold = 1.0)
{
  std::vector<itk::Point<double, 3>> samples;
  std::vector<double>                radii;
  const int                          n = static_cast<int>(std::ceil(axis.length / 0.05));
  for (int i = 0; i <= n; ++i)
  {
    samples.push_back(axis.at(axis.length * i / n));
    radii.push_back(axis.radius(axis.length * i / n));
  }
  std::vector<bool>  covered(samples.size(), false);
  AxisCheck          c;
  const FloatImage * conf = f->GetConfidenceOutput();
  const FloatImage * radius = f->GetRadiusOutput();
  double             errorSum = 0;
  for (itk::ImageRegionConstIteratorWithIndex<FloatImage> it(conf, conf->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    if (it.Get() < threshold)
    {
      continue;
    }
    itk::Point<double, 3> p;
    conf->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    double      best = std::numeric_limits<double>::infinity();
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < samples.size(); ++i)
    {
      const double d = p.EuclideanDistanceTo(samples[i]);
      if (d < best)
      {
        best = d;
        nearest = i;
      }
      if (d <= reach)
      {
        covered[i] = true;
      }
    }
    c.maxDistance = std::max(c.maxDistance, best);
    errorSum += std::abs(radius->GetPixel(it.GetIndex()) - radii[nearest]) / radii[nearest];
    ++c.voxels;
  }
  c.coverage = static_cast<double>(std::count(covered.begin(), covered.end(), true)) / samples.size();
  c.meanRadiusError = c.voxels ? errorSum / c.voxels : 1.0;
  return c;
}

double
Diagonal(const itk::Vector<double, 3> & s)
{
  return s.GetNorm();
}

Axis
StraightAxis(const Vec & c0, const Vec & axis, double length, double r0, double r1)
{
  const Vec w = axis / axis.GetNorm();
  return Axis{ [=](double s) {
                itk::Point<double, 3> p;
                for (int k = 0; k < 3; ++k)
                {
                  p[k] = c0[k] + s * w[k];
                }
                return p;
              },
               [=](double s) { return r0 + (r1 - r0) * s / length; },
               length };
}
} // namespace

class StraightCylinder : public ::testing::TestWithParam<bool>
{};

TEST_P(StraightCylinder, ConfidentVoxelsLieOnTheAxisWithTheRightRadius)
{
  const bool   oneSided = GetParam();
  const double r = 8.0, length = 60.0;
  Vec          c0, axis;
  c0[0] = 3;
  c0[1] = -2;
  c0[2] = 7;
  axis[0] = 0.2;
  axis[1] = 0.3;
  axis[2] = 1.0;
  auto keep = [oneSided](double theta) { return !oneSided || std::sin(theta) > 0.0; };
  auto ps = tvtest::Frustum(c0, axis, length, r, r, 0.6, keep);

  itk::Vector<double, 3> spacing;
  spacing[0] = 0.7;
  spacing[1] = 0.9;
  spacing[2] = 1.1;
  const auto direction = tvtest::Rotation(0.3, -1.0, 0.5, 0.6);
  auto       vote = RunVote(ps, 10.0, spacing, direction);

  const auto check = CheckAgainstAxis(vote.confidence, StraightAxis(c0, axis, length, r, r), Diagonal(spacing));
  EXPECT_GT(check.voxels, 20);
  EXPECT_LE(check.maxDistance, Diagonal(spacing)) << (oneSided ? "one-sided" : "full");
  EXPECT_GE(check.coverage, 0.95);
  EXPECT_LE(check.meanRadiusError, 0.10);
}
INSTANTIATE_TEST_SUITE_P(FullAndOneSided, StraightCylinder, ::testing::Values(false, true));

TEST(AccumulationConfidenceImageFilter, VariableRadiusCone)
{
  const double length = 60.0, r0 = 9.0, r1 = 4.0;
  Vec          c0, axis;
  c0.Fill(0.0);
  axis[0] = 1.0;
  axis[1] = 0.1;
  axis[2] = 0.25;
  auto                   ps = tvtest::Frustum(c0, axis, length, r0, r1, 0.5);
  itk::Vector<double, 3> spacing;
  spacing.Fill(0.8);
  FloatImage::DirectionType identity;
  identity.SetIdentity();
  auto       vote = RunVote(ps, 10.0, spacing, identity);
  const auto check = CheckAgainstAxis(vote.confidence, StraightAxis(c0, axis, length, r0, r1), Diagonal(spacing));
  EXPECT_LE(check.maxDistance, Diagonal(spacing));
  EXPECT_GE(check.coverage, 0.95);
  EXPECT_LE(check.meanRadiusError, 0.10);
}

TEST(AccumulationConfidenceImageFilter, BentTubeTorusArc)
{
  const double R = 30.0, r = 6.0, arc = M_PI;
  Vec          c;
  c.Fill(0.0);
  auto                   ps = tvtest::TorusArc(c, R, r, arc, 0.5);
  itk::Vector<double, 3> spacing;
  spacing[0] = 0.8;
  spacing[1] = 0.8;
  spacing[2] = 1.0;
  FloatImage::DirectionType identity;
  identity.SetIdentity();
  auto vote = RunVote(ps, 8.0, spacing, identity);
  const Axis axis{ [=](double s) {
                     itk::Point<double, 3> p;
                     p[0] = R * std::cos(s / R);
                     p[1] = R * std::sin(s / R);
                     p[2] = 0.0;
                     return p;
                   },
                    [=](double) { return r; },
                    arc * R };
  const auto check = CheckAgainstAxis(vote.confidence, axis, Diagonal(spacing));
  EXPECT_LE(check.maxDistance, Diagonal(spacing));
  EXPECT_GE(check.coverage, 0.95);
  EXPECT_LE(check.meanRadiusError, 0.10);
}

TEST(AccumulationConfidenceImageFilter, ThreadCountDoesNotChangeAnyOutput)
{
  Vec c0, axis;
  c0.Fill(1.0);
  axis[0] = 1.0;
  axis[1] = -0.5;
  axis[2] = 0.3;
  auto                   ps = tvtest::Frustum(c0, axis, 40.0, 7.0, 5.0, 0.5);
  itk::Vector<double, 3> spacing;
  spacing.Fill(0.9);
  FloatImage::DirectionType identity;
  identity.SetIdentity();
  for (auto estimator : { ConfidenceFilter::RadiusEstimatorEnum::Mean, ConfidenceFilter::RadiusEstimatorEnum::Median })
  {
    std::vector<std::vector<float>>    conf, rad;
    std::vector<std::vector<uint32_t>> votes;
    std::vector<std::vector<float>>    thickness;
    for (unsigned threads : { 1u, 2u, 8u })
    {
      auto         v = RunVote(ps, 8.0, spacing, identity, threads, estimator);
      const auto   n = v.accumulation->GetOutput()->GetBufferedRegion().GetNumberOfPixels();
      const float * c = v.confidence->GetConfidenceOutput()->GetBufferPointer();
      const float * r = v.confidence->GetRadiusOutput()->GetBufferPointer();
      const auto *  k = v.confidence->GetVotesOutput()->GetBufferPointer();
      conf.emplace_back(c, c + n);
      rad.emplace_back(r, r + n);
      votes.emplace_back(k, k + n);
      std::vector<float> t;
      for (const auto & m : v.confidence->GetRayMaxima())
      {
        t.push_back(m.Distance);
      }
      thickness.push_back(t);
    }
    for (int i = 1; i < 3; ++i)
    {
      EXPECT_EQ(conf[0], conf[i]);
      EXPECT_EQ(rad[0], rad[i]);
      EXPECT_EQ(votes[0], votes[i]);
      EXPECT_EQ(thickness[0], thickness[i]);
    }
  }
}

TEST(AccumulationConfidenceImageFilter, ConfidenceIsARatioAndThicknessIsTheRadius)
{
  const double r = 6.0;
  auto         ps = AxialTube(2, 30.0, r);
  auto         v = RunVoteOnUnitGrid(ps, 8.0);

  const auto * acc = v.accumulation->GetOutput();
  const auto * votes = v.confidence->GetVotesOutput();
  const auto * conf = v.confidence->GetConfidenceOutput();
  double       voteSum = 0;
  const auto   n = acc->GetBufferedRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
  {
    const float c = conf->GetBufferPointer()[i];
    EXPECT_GE(c, 0.0f);
    EXPECT_LE(c, 1.0f);
    EXPECT_LE(votes->GetBufferPointer()[i], acc->GetBufferPointer()[i]);
    voteSum += votes->GetBufferPointer()[i];
  }
  EXPECT_EQ(voteSum, static_cast<double>(ps->GetNumberOfPoints())); // one vote per ray

  // Thickness (distance to the ray maximum) is the tube radius, to about a
  // voxel, away from the open ends.
  int    counted = 0;
  double errorSum = 0;
  for (std::size_t i = 0; i < ps->GetNumberOfPoints(); ++i)
  {
    const auto z = ps->GetPoint(i)[2];
    if (z < r || z > 30.0 - r)
    {
      continue;
    }
    errorSum += std::abs(v.confidence->GetRayMaxima()[i].Distance - r);
    ++counted;
  }
  ASSERT_GT(counted, 100);
  EXPECT_LT(errorSum / counted, 0.5);
}

TEST(AccumulationConfidenceImageFilter, VotedRegionIsTheTightBoxOfTheVotes)
{
  // A tube along z: its votes lie near the axis, a small part of the grid.
  auto ps = AxialTube(2, 30.0, 6.0);
  auto v = RunVoteOnUnitGrid(ps, 8.0);

  const auto * votes = v.confidence->GetVotesOutput();
  const auto * conf = v.confidence->GetConfidenceOutput();
  const auto * radius = v.confidence->GetRadiusOutput();
  const auto   voted = v.confidence->GetVotedRegion();
  const auto   whole = votes->GetLargestPossibleRegion();
  ASSERT_GT(voted.GetNumberOfPixels(), 0u);
  EXPECT_TRUE(whole.IsInside(voted));
  EXPECT_LT(voted.GetNumberOfPixels(), whole.GetNumberOfPixels() / 4) << "the votes gather near the axis";
  // Every nonzero voxel of the three maps lies inside; each face of the
  // region holds a vote (tight).
  std::size_t outside = 0;
  itk::Index<3> lo = whole.GetUpperIndex(), hi = whole.GetIndex();
  for (itk::ImageRegionConstIteratorWithIndex<std::remove_pointer_t<decltype(votes)>> it(votes, whole); !it.IsAtEnd();
       ++it)
  {
    const auto index = it.GetIndex();
    const bool nonzero = it.Get() != 0 || conf->GetPixel(index) != 0.0f || radius->GetPixel(index) != 0.0f;
    if (!nonzero)
    {
      continue;
    }
    outside += voted.IsInside(index) ? 0 : 1;
    if (it.Get() != 0)
    {
      for (unsigned int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], index[k]);
        hi[k] = std::max(hi[k], index[k]);
      }
    }
  }
  EXPECT_EQ(outside, 0u);
  EXPECT_EQ(voted.GetIndex(), lo);
  EXPECT_EQ(voted.GetUpperIndex(), hi);
}

TEST(AccumulationConfidenceImageFilter, RadiusEstimatorsAreOrdered)
{
  auto ps = AxialTube(1, 30.0, 6.0);
  using E = ConfidenceFilter::RadiusEstimatorEnum;
  auto         lo = RunVoteOnUnitGrid(ps, 8.0, E::Minimum);
  auto         mid = RunVoteOnUnitGrid(ps, 8.0, E::Median);
  auto         hi = RunVoteOnUnitGrid(ps, 8.0, E::Maximum);
  const auto   n = lo.accumulation->GetOutput()->GetBufferedRegion().GetNumberOfPixels();
  const float *a = lo.confidence->GetRadiusOutput()->GetBufferPointer();
  const float *b = mid.confidence->GetRadiusOutput()->GetBufferPointer();
  const float *c = hi.confidence->GetRadiusOutput()->GetBufferPointer();
  int          voted = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    EXPECT_LE(a[i], b[i]);
    EXPECT_LE(b[i], c[i]);
    voted += c[i] > 0;
  }
  EXPECT_GT(voted, 10);
}

TEST(AccumulationConfidenceImageFilter, MinimumAccumulationZeroesWeakVoxels)
{
  auto ps = AxialTube(2, 20.0, 5.0);
  auto v = RunVoteOnUnitGrid(ps, 6.0);
  v.confidence->SetMinimumAccumulation(1000000);
  v.confidence->Update();
  const auto * conf = v.confidence->GetConfidenceOutput();
  const auto   n = conf->GetBufferedRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
  {
    ASSERT_EQ(conf->GetBufferPointer()[i], 0.0f);
  }
}

TEST(AccumulationConfidenceImageFilter, RejectsBadInput)
{
  auto ps = PointSet::New();
  auto acc = AccumulationFilter::OutputImageType::New();
  acc->SetRegions(itk::Size<3>{ { 4, 4, 4 } });
  acc->Allocate(true);
  auto f = ConfidenceFilter::New();
  f->SetAccumulationImage(acc);
  f->SetMaximumRadius(3.0);
  auto error = [&f]() -> std::string {
    try
    {
      f->Update();
    }
    catch (const itk::ExceptionObject & e)
    {
      return e.GetDescription();
    }
    return "";
  };
  EXPECT_NE(error().find("oriented point set"), std::string::npos);
  f->SetPointSet(ps);
  EXPECT_NE(error().find("empty"), std::string::npos);
  Vec p, n;
  p.Fill(1.0);
  n.Fill(std::numeric_limits<double>::infinity());
  tvtest::AddPoint(ps, p, n);
  ps->Modified();
  EXPECT_NE(error().find("non-finite"), std::string::npos);
  f->SetMaximumRadius(-2.0);
  EXPECT_NE(error().find("positive"), std::string::npos);
}
