/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// tubevote::ForegroundBoundingRegion, the crop of `tubevote centerline` on a
// volume: the exact box of the foreground for each rule, on a buffer that
// does not start at index 0, whatever the number of threads; an empty
// region for an empty mask.

#include "tvForegroundRule.h"

#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"

#include <gtest/gtest.h>

namespace
{
using ImageType = itk::Image<short, 3>;

/** A 40 x 30 x 20 image whose buffer starts at (-5, 3, 2), zero except the
 * voxels set by the test. */
ImageType::Pointer
MakeImage()
{
  auto                  image = ImageType::New();
  ImageType::IndexType  start = { { -5, 3, 2 } };
  ImageType::SizeType   size = { { 40, 30, 20 } };
  image->SetRegions(ImageType::RegionType(start, size));
  image->Allocate(true);
  return image;
}

void
ExpectBox(const itk::ImageRegion<3> & box, itk::Index<3> lo, itk::Index<3> hi)
{
  for (unsigned int k = 0; k < 3; ++k)
  {
    EXPECT_EQ(box.GetIndex(k), lo[k]) << "axis " << k;
    EXPECT_EQ(box.GetUpperIndex()[k], hi[k]) << "axis " << k;
  }
}
} // namespace

TEST(ForegroundBox, IsTheExactBoxForEveryRuleAndThreadCount)
{
  const auto image = MakeImage();
  // Three voxels that fix the six faces of the box, each alone on its row.
  image->SetPixel({ { -5, 10, 7 } }, 3);  // x minimum (the buffer's first column)
  image->SetPixel({ { 20, 4, 21 } }, 3);  // y minimum, z maximum (the buffer's last slice)
  image->SetPixel({ { 34, 32, 2 } }, 7);  // x maximum (last column), y maximum (last row), z minimum
  image->SetPixel({ { 0, 15, 10 } }, -2); // negative: foreground for NonZero only
  const int saved = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  for (int threads : { 1, 2, 7 })
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
    tubevote::ForegroundRule nonZero;
    ExpectBox(tubevote::ForegroundBoundingRegion(image.GetPointer(), nonZero), { { -5, 4, 2 } }, { { 34, 32, 21 } });
    tubevote::ForegroundRule label;
    label.mode = tubevote::ForegroundRule::Mode::Label;
    label.label = 3.0f;
    ExpectBox(tubevote::ForegroundBoundingRegion(image.GetPointer(), label), { { -5, 4, 7 } }, { { 20, 10, 21 } });
    tubevote::ForegroundRule below;
    below.mode = tubevote::ForegroundRule::Mode::Threshold;
    below.threshold = 0.0;
    below.insideBelow = true;
    ExpectBox(tubevote::ForegroundBoundingRegion(image.GetPointer(), below), { { 0, 15, 10 } }, { { 0, 15, 10 } });
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(saved);
}

TEST(ForegroundBox, IsEmptyWithoutForeground)
{
  const auto               image = MakeImage();
  tubevote::ForegroundRule rule;
  const auto               box = tubevote::ForegroundBoundingRegion(image.GetPointer(), rule);
  EXPECT_EQ(box.GetNumberOfPixels(), 0u);
}
