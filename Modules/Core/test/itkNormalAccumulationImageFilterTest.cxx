/*=========================================================================
 *  TubeVote: tests of NormalAccumulationImageFilter.
 *=========================================================================*/
#include "itkNormalAccumulationImageFilter.h"
#include "tvCoreTestPhantoms.h"

#include "itkImageRegionConstIterator.h"

#include <gtest/gtest.h>

#include <limits>
#include <numeric>

namespace
{
using PointSet = itk::OrientedPointSet3;
using AccumulationFilter = itk::NormalAccumulationImageFilter<PointSet>;
using AccumulationImage = AccumulationFilter::OutputImageType;

double
Sum(const AccumulationImage * image)
{
  double s = 0;
  for (itk::ImageRegionConstIterator<AccumulationImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    s += it.Get();
  }
  return s;
}

PointSet::Pointer
OnePoint(double x, double y, double z, double nx, double ny, double nz)
{
  auto    ps = PointSet::New();
  tvtest::Vec p, n;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  n[0] = nx;
  n[1] = ny;
  n[2] = nz;
  tvtest::AddPoint(ps, p, n);
  return ps;
}

std::string
ErrorOf(AccumulationFilter * filter)
{
  try
  {
    filter->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    return e.GetDescription();
  }
  return "";
}
} // namespace

TEST(NormalAccumulationImageFilter, AxisAlignedRayCountsEachVoxelOnce)
{
  auto ps = OnePoint(2.0, 3.0, 4.0, 1.0, 0.0, 0.0);
  auto filter = AccumulationFilter::New();
  filter->SetInput(ps);
  filter->SetAccumulationDistance(5.5);
  filter->SetSize({ { 12, 8, 8 } });
  filter->Update();
  const AccumulationImage * acc = filter->GetOutput();
  for (int x = 0; x < 12; ++x)
  {
    const uint32_t expected = (x >= 2 && x <= 7) ? 1 : 0;
    EXPECT_EQ(acc->GetPixel({ { x, 3, 4 } }), expected) << "x = " << x;
  }
  EXPECT_EQ(Sum(acc), 6.0);
  EXPECT_EQ(filter->GetNumberOfVisits(), 6u);
}

TEST(NormalAccumulationImageFilter, DerivedGridHoldsEveryRayAndHonoursSpacingAndDirection)
{
  tvtest::Vec c0, axis;
  c0.Fill(5.0);
  axis[0] = 0.3;
  axis[1] = 1.0;
  axis[2] = 0.2;
  auto ps = tvtest::Frustum(c0, axis, 40.0, 6.0, 6.0, 1.0);

  auto filter = AccumulationFilter::New();
  filter->SetInput(ps);
  filter->SetMaximumRadius(7.0);
  AccumulationFilter::SpacingType spacing;
  spacing[0] = 0.8;
  spacing[1] = 1.1;
  spacing[2] = 1.3;
  filter->SetSpacing(spacing);
  filter->SetDirection(tvtest::Rotation(1, 2, 3, 0.7));
  filter->Update();
  const AccumulationImage * acc = filter->GetOutput();
  EXPECT_EQ(acc->GetSpacing(), spacing);
  EXPECT_EQ(acc->GetDirection(), tvtest::Rotation(1, 2, 3, 0.7));
  EXPECT_DOUBLE_EQ(filter->GetEffectiveAccumulationDistance(), 8.4);
  // Every point and every ray end lies inside the derived domain.
  for (auto it = ps->GetPoints()->Begin(); it != ps->GetPoints()->End(); ++it)
  {
    itk::Point<double, 3> p, q;
    const auto &          n = ps->GetPointData()->ElementAt(it.Index());
    for (int k = 0; k < 3; ++k)
    {
      p[k] = it.Value()[k];
      q[k] = p[k] + 8.4 * n[k];
    }
    itk::ContinuousIndex<double, 3> ci;
    EXPECT_TRUE(acc->TransformPhysicalPointToContinuousIndex(p, ci));
    EXPECT_TRUE(acc->TransformPhysicalPointToContinuousIndex(q, ci));
  }
  // Rays are not clipped, so the image sums to the number of visits, and a
  // ray of length 8.4 mm crosses at least 8.4 / max spacing voxels.
  EXPECT_EQ(Sum(acc), static_cast<double>(filter->GetNumberOfVisits()));
  EXPECT_GE(filter->GetNumberOfVisits(), ps->GetNumberOfPoints() * static_cast<unsigned>(8.4 / 1.3));
}

TEST(NormalAccumulationImageFilter, BidirectionalCastsBothWays)
{
  auto ps = OnePoint(6.0, 4.0, 4.0, 1.0, 0.0, 0.0);
  auto filter = AccumulationFilter::New();
  filter->SetInput(ps);
  filter->SetAccumulationDistance(3.0);
  filter->SetSize({ { 13, 9, 9 } });
  filter->BidirectionalOn();
  filter->Update();
  const AccumulationImage * acc = filter->GetOutput();
  EXPECT_EQ(acc->GetPixel({ { 3, 4, 4 } }), 1u);
  EXPECT_EQ(acc->GetPixel({ { 9, 4, 4 } }), 1u);
  EXPECT_EQ(acc->GetPixel({ { 6, 4, 4 } }), 2u); // the origin voxel, once per ray
  EXPECT_EQ(Sum(acc), 8.0);
}

TEST(NormalAccumulationImageFilter, ThreadCountDoesNotChangeTheImage)
{
  tvtest::Vec c0, axis;
  c0.Fill(0.0);
  axis[0] = 1.0;
  axis[1] = 0.4;
  axis[2] = -0.3;
  auto ps = tvtest::Frustum(c0, axis, 50.0, 8.0, 4.0, 0.7);
  std::vector<std::vector<uint32_t>> images;
  for (unsigned threads : { 1u, 2u, 8u })
  {
    auto filter = AccumulationFilter::New();
    filter->SetInput(ps);
    filter->SetMaximumRadius(9.0);
    filter->SetNumberOfWorkUnits(threads);
    filter->Update();
    const auto * acc = filter->GetOutput();
    images.emplace_back(acc->GetBufferPointer(), acc->GetBufferPointer() + acc->GetBufferedRegion().GetNumberOfPixels());
  }
  EXPECT_EQ(images[0], images[1]);
  EXPECT_EQ(images[0], images[2]);
}

TEST(NormalAccumulationImageFilter, RejectsBadInput)
{
  auto filter = AccumulationFilter::New();
  filter->SetMaximumRadius(5.0);
  filter->SetInput(PointSet::New());
  EXPECT_NE(ErrorOf(filter).find("empty"), std::string::npos);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  filter->SetInput(OnePoint(nan, 0, 0, 1, 0, 0));
  EXPECT_NE(ErrorOf(filter).find("non-finite"), std::string::npos);
  filter->SetInput(OnePoint(0, 0, 0, 1, nan, 0));
  EXPECT_NE(ErrorOf(filter).find("non-finite"), std::string::npos);
  filter->SetInput(OnePoint(0, 0, 0, 0, 0, 0));
  EXPECT_NE(ErrorOf(filter).find("normals are zero"), std::string::npos);

  // A zero normal among good ones is skipped and counted.
  auto ps = OnePoint(0, 0, 0, 1, 0, 0);
  tvtest::Vec p, zero;
  p.Fill(1.0);
  zero.Fill(0.0);
  tvtest::AddPoint(ps, p, zero);
  filter->SetInput(ps);
  EXPECT_EQ(ErrorOf(filter), "");
  EXPECT_EQ(filter->GetNumberOfSkippedPoints(), 1u);

  filter->SetMaximumRadius(-1.0);
  EXPECT_NE(ErrorOf(filter).find("positive"), std::string::npos);
  filter->SetMaximumRadius(0.0);
  EXPECT_NE(ErrorOf(filter).find("positive"), std::string::npos);
  filter->SetMaximumRadius(nan);
  EXPECT_NE(ErrorOf(filter).find("positive"), std::string::npos);

  // A grid far beyond the budget is refused before allocating, with numbers.
  auto huge = OnePoint(0, 0, 0, 1, 0, 0);
  p.Fill(1e12);
  tvtest::AddPoint(huge, p, p);
  filter->SetInput(huge);
  filter->SetMaximumRadius(5.0);
  const std::string error = ErrorOf(filter);
  EXPECT_NE(error.find("bytes"), std::string::npos) << error;
  EXPECT_NE(error.find("budget"), std::string::npos) << error;
}
