/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::WriteImageFile: NRRD written with compression and read
// back with the same values and geometry.

#include "tvIOTestUtilities.h"
#include "tvImageIO.h"

#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIterator.h"

using tubevote::testing::ExpectInputError;
using tubevote::testing::TempDir;

TEST(ImageIO, WritesCompressedNRRD)
{
  TempDir dir;
  using ImageType = itk::Image<float, 3>;
  auto                 image = ImageType::New();
  ImageType::SizeType  size = { { 4, 3, 2 } };
  image->SetRegions(ImageType::RegionType(size));
  ImageType::SpacingType spacing;
  spacing[0] = 0.5;
  spacing[1] = 1.0;
  spacing[2] = 2.0;
  image->SetSpacing(spacing);
  ImageType::PointType origin;
  origin[0] = -1.0;
  origin[1] = 2.0;
  origin[2] = 3.5;
  image->SetOrigin(origin);
  image->Allocate();
  float v = 0.0f;
  for (itk::ImageRegionIterator<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(v += 0.25f);
  }
  tubevote::WriteImageFile(image.GetPointer(), dir / "confidence.nrrd");

  using ReaderType = itk::ImageFileReader<ImageType>;
  auto reader = ReaderType::New();
  reader->SetFileName(dir / "confidence.nrrd");
  reader->Update();
  ImageType::Pointer back = reader->GetOutput();
  EXPECT_EQ(back->GetLargestPossibleRegion().GetSize(), size);
  EXPECT_EQ(back->GetSpacing(), spacing);
  EXPECT_EQ(back->GetOrigin(), origin);
  itk::ImageRegionConstIterator<ImageType> a(image, image->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<ImageType> b(back, back->GetLargestPossibleRegion());
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    EXPECT_EQ(a.Get(), b.Get());
  }
  std::ifstream in(dir / "confidence.nrrd", std::ios::binary);
  std::string   text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("encoding: gzip"), std::string::npos);

  ExpectInputError([&] { tubevote::WriteImageFile(image.GetPointer(), dir / "no/folder/x.nrrd"); }, { "x.nrrd" });
}
