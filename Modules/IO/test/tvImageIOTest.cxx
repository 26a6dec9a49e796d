/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::WriteImageFile: NRRD written with compression and read
// back with the same values and geometry.

#include "tvIOTestUtilities.h"
#include "tvImageIO.h"
#include "tvNrrdOnGridWriter.h"

#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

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

// tubevote::WriteNrrdOnGrid: a crop written on its full grid reads back
// through ITK's NRRD reader with the grid's geometry (a rotated, anisotropic
// grid with an origin off zero), the crop's values inside it and zeros
// outside, for several pixel types; the bytes do not depend on the number of
// threads; bad boxes and unwritable paths give one-line errors.
namespace
{
template <typename TPixel>
typename itk::Image<TPixel, 3>::Pointer
MakeGrid(itk::Size<3> size = { { 23, 17, 11 } })
{
  using ImageType = itk::Image<TPixel, 3>;
  auto grid = ImageType::New();
  grid->SetRegions(typename ImageType::RegionType(size));
  typename ImageType::SpacingType spacing;
  spacing[0] = 0.7;
  spacing[1] = 1.3;
  spacing[2] = 2.1;
  grid->SetSpacing(spacing);
  typename ImageType::PointType origin;
  origin[0] = -12.25;
  origin[1] = 40.5;
  origin[2] = 3.0;
  grid->SetOrigin(origin);
  // A rotation of 30 degrees about z, then of 20 degrees about x.
  const double a = 30.0 * 3.14159265358979 / 180.0, b = 20.0 * 3.14159265358979 / 180.0;
  typename ImageType::DirectionType rz, rx;
  rz.SetIdentity();
  rx.SetIdentity();
  rz(0, 0) = std::cos(a);
  rz(0, 1) = -std::sin(a);
  rz(1, 0) = std::sin(a);
  rz(1, 1) = std::cos(a);
  rx(1, 1) = std::cos(b);
  rx(1, 2) = -std::sin(b);
  rx(2, 1) = std::sin(b);
  rx(2, 2) = std::cos(b);
  grid->SetDirection(rx * rz);
  return grid;
}

/** The crop of \a grid at \a start with \a size, pixel value from its grid index. */
template <typename TPixel>
typename itk::Image<TPixel, 3>::Pointer
MakeCrop(const itk::Image<TPixel, 3> * grid, itk::Index<3> start, itk::Size<3> size)
{
  using ImageType = itk::Image<TPixel, 3>;
  auto crop = ImageType::New();
  crop->SetRegions(typename ImageType::RegionType(size));
  crop->SetSpacing(grid->GetSpacing());
  crop->SetDirection(grid->GetDirection());
  typename ImageType::PointType origin;
  grid->TransformIndexToPhysicalPoint(start, origin);
  crop->SetOrigin(origin);
  crop->Allocate();
  for (itk::ImageRegionIterator<ImageType> it(crop, crop->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    it.Set(static_cast<TPixel>(1 + (i[0] + start[0]) + 3 * (i[1] + start[1]) + 7 * (i[2] + start[2])));
  }
  return crop;
}

std::string
FileBytes(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

template <typename TPixel>
void
ExpectCropReadsBackOnGrid(const std::string &  path,
                          itk::Index<3>        start,
                          itk::Size<3>         size,
                          itk::Size<3>         gridSize = { { 23, 17, 11 } })
{
  using ImageType = itk::Image<TPixel, 3>;
  const auto grid = MakeGrid<TPixel>(gridSize);
  const auto crop = MakeCrop<TPixel>(grid.GetPointer(), start, size);
  tubevote::WriteNrrdOnGrid(crop.GetPointer(), grid.GetPointer(), path);

  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(path);
  reader->Update();
  const auto * back = reader->GetOutput();
  ASSERT_EQ(back->GetLargestPossibleRegion().GetSize(), grid->GetLargestPossibleRegion().GetSize());
  for (unsigned int i = 0; i < 3; ++i)
  {
    EXPECT_NEAR(back->GetSpacing()[i], grid->GetSpacing()[i], 1e-12);
    EXPECT_NEAR(back->GetOrigin()[i], grid->GetOrigin()[i], 1e-12);
    for (unsigned int j = 0; j < 3; ++j)
    {
      EXPECT_NEAR(back->GetDirection()(i, j), grid->GetDirection()(i, j), 1e-12);
    }
  }
  const typename ImageType::RegionType inside(start, size);
  std::size_t                          wrong = 0;
  for (itk::ImageRegionConstIterator<ImageType> it(back, back->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    const auto expected = inside.IsInside(i) ? static_cast<TPixel>(1 + i[0] + 3 * i[1] + 7 * i[2]) : TPixel{ 0 };
    wrong += it.Get() != expected;
  }
  EXPECT_EQ(wrong, 0u) << path;
}
} // namespace

TEST(ImageIO, NrrdOnGridReadsBackWithTheGridGeometry)
{
  TempDir dir;
  // A box inside, one touching every face of the grid, and the whole grid.
  ExpectCropReadsBackOnGrid<float>(dir / "inside.nrrd", { { 3, 5, 2 } }, { { 9, 7, 6 } });
  ExpectCropReadsBackOnGrid<float>(dir / "whole.nrrd", { { 0, 0, 0 } }, { { 23, 17, 11 } });
  ExpectCropReadsBackOnGrid<unsigned int>(dir / "corner.nrrd", { { 0, 0, 0 } }, { { 1, 17, 4 } });
  ExpectCropReadsBackOnGrid<unsigned short>(dir / "far.nrrd", { { 22, 16, 10 } }, { { 1, 1, 1 } });
  ExpectCropReadsBackOnGrid<double>(dir / "slab.nrrd", { { 0, 4, 7 } }, { { 23, 3, 4 } });
  // Zero runs longer than the writer's 256 KiB block of zeros, before,
  // between and after the box's slices.
  ExpectCropReadsBackOnGrid<float>(dir / "large.nrrd", { { 40, 30, 9 } }, { { 50, 20, 5 } }, { { 300, 250, 20 } });
  EXPECT_NE(FileBytes(dir / "inside.nrrd").find("encoding: gzip"), std::string::npos);
}

TEST(ImageIO, NrrdOnGridMatchesITKsWriterAndIgnoresTheThreadCount)
{
  TempDir    dir;
  const auto grid = MakeGrid<float>();
  const auto crop = MakeCrop<float>(grid.GetPointer(), { { 2, 1, 3 } }, { { 12, 9, 5 } });
  const int  saved = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
  tubevote::WriteNrrdOnGrid(crop.GetPointer(), grid.GetPointer(), dir / "one.nrrd");
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(7);
  tubevote::WriteNrrdOnGrid(crop.GetPointer(), grid.GetPointer(), dir / "seven.nrrd");
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(saved);
  EXPECT_EQ(FileBytes(dir / "one.nrrd"), FileBytes(dir / "seven.nrrd"));

  // ITK's writer on the same map pasted into the grid: the same header
  // (everything before the blank line) and the same pixels.
  using ImageType = itk::Image<float, 3>;
  auto full = ImageType::New();
  full->CopyInformation(grid);
  full->SetRegions(grid->GetLargestPossibleRegion());
  full->Allocate(true);
  for (itk::ImageRegionConstIterator<ImageType> it(crop, crop->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    ImageType::PointType p;
    crop->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    ImageType::IndexType i;
    ASSERT_TRUE(full->TransformPhysicalPointToIndex(p, i));
    full->SetPixel(i, it.Get());
  }
  tubevote::WriteImageFile(full.GetPointer(), dir / "itk.nrrd");
  const std::string ours = FileBytes(dir / "one.nrrd"), theirs = FileBytes(dir / "itk.nrrd");
  EXPECT_EQ(ours.substr(0, ours.find("\n\n")), theirs.substr(0, theirs.find("\n\n")));
  auto read = [](const std::string & path) {
    auto reader = itk::ImageFileReader<ImageType>::New();
    reader->SetFileName(path);
    reader->Update();
    return ImageType::Pointer(reader->GetOutput());
  };
  const auto a = read(dir / "one.nrrd"), b = read(dir / "itk.nrrd");
  itk::ImageRegionConstIterator<ImageType> ia(a, a->GetLargestPossibleRegion()), ib(b, b->GetLargestPossibleRegion());
  std::size_t                              differ = 0;
  for (; !ia.IsAtEnd(); ++ia, ++ib)
  {
    differ += ia.Get() != ib.Get();
  }
  EXPECT_EQ(differ, 0u);
}

TEST(ImageIO, NrrdOnGridRejectsABoxOffTheGridAndUnwritablePaths)
{
  TempDir    dir;
  const auto grid = MakeGrid<float>();
  // Starts inside but runs past the x end; starts before the grid.
  const auto tooLong = MakeCrop<float>(grid.GetPointer(), { { 20, 0, 0 } }, { { 5, 2, 2 } });
  ExpectInputError([&] { tubevote::WriteNrrdOnGrid(tooLong.GetPointer(), grid.GetPointer(), dir / "a.nrrd"); },
                   { "a.nrrd", "inside the grid" });
  const auto before = MakeCrop<float>(grid.GetPointer(), { { 0, -1, 0 } }, { { 2, 2, 2 } });
  ExpectInputError([&] { tubevote::WriteNrrdOnGrid(before.GetPointer(), grid.GetPointer(), dir / "b.nrrd"); },
                   { "b.nrrd", "inside the grid" });
  auto coarse = MakeCrop<float>(grid.GetPointer(), { { 0, 0, 0 } }, { { 2, 2, 2 } });
  auto spacing = coarse->GetSpacing();
  spacing[1] *= 2.0;
  coarse->SetSpacing(spacing);
  ExpectInputError([&] { tubevote::WriteNrrdOnGrid(coarse.GetPointer(), grid.GetPointer(), dir / "c.nrrd"); },
                   { "c.nrrd", "spacing" });
  const auto fine = MakeCrop<float>(grid.GetPointer(), { { 0, 0, 0 } }, { { 2, 2, 2 } });
  ExpectInputError([&] { tubevote::WriteNrrdOnGrid(fine.GetPointer(), grid.GetPointer(), dir / "no/folder/d.nrrd"); },
                   { "d.nrrd" });
}

// The writer shrinks the box to its nonzero pixels: a map that is zero but
// for a small blob, or zero everywhere, reads back exactly; a box whose
// rows overlap (pitch below the row length) is refused.
TEST(ImageIO, NrrdOnGridZeroMarginsInsideTheBox)
{
  TempDir    dir;
  using ImageType = itk::Image<float, 3>;
  const auto grid = MakeGrid<float>({ { 40, 30, 20 } });
  auto       map = ImageType::New();
  map->CopyInformation(grid);
  map->SetRegions(grid->GetLargestPossibleRegion());
  map->Allocate(true);
  const ImageType::RegionType blob({ { 7, 11, 5 } }, { { 3, 4, 2 } });
  for (itk::ImageRegionIterator<ImageType> it(map, blob); !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    it.Set(static_cast<float>(1 + i[0] + 3 * i[1] + 7 * i[2]));
  }
  map->SetPixel({ { 39, 29, 19 } }, -0.0f); // nonzero bytes: kept, in the box
  auto read = [](const std::string & path) {
    auto reader = itk::ImageFileReader<ImageType>::New();
    reader->SetFileName(path);
    reader->Update();
    return ImageType::Pointer(reader->GetOutput());
  };
  tubevote::WriteNrrdOnGrid(map.GetPointer(), grid.GetPointer(), dir / "blob.nrrd");
  const auto back = read(dir / "blob.nrrd");
  std::size_t wrong = 0;
  for (itk::ImageRegionConstIterator<ImageType> a(map, map->GetLargestPossibleRegion()),
       b(back, back->GetLargestPossibleRegion());
       !a.IsAtEnd(); ++a, ++b)
  {
    wrong += std::memcmp(&a.Value(), &b.Value(), sizeof(float)) != 0;
  }
  EXPECT_EQ(wrong, 0u);
  // The same map with the region that holds its nonzero pixels given: the
  // same pixels back; a region outside the map is ignored.
  const ImageType::RegionType holds({ { 7, 11, 5 } }, { { 33, 19, 15 } });
  tubevote::WriteNrrdOnGrid(map.GetPointer(), grid.GetPointer(), dir / "hinted.nrrd", &holds);
  const ImageType::RegionType away({ { 100, 0, 0 } }, { { 3, 3, 3 } });
  tubevote::WriteNrrdOnGrid(map.GetPointer(), grid.GetPointer(), dir / "away.nrrd", &away);
  for (const char * name : { "hinted.nrrd", "away.nrrd" })
  {
    const auto again = read(dir / name);
    std::size_t differ = 0;
    for (itk::ImageRegionConstIterator<ImageType> a(map, map->GetLargestPossibleRegion()),
         b(again, again->GetLargestPossibleRegion());
         !a.IsAtEnd(); ++a, ++b)
    {
      differ += std::memcmp(&a.Value(), &b.Value(), sizeof(float)) != 0;
    }
    EXPECT_EQ(differ, 0u) << name;
  }

  map->FillBuffer(0.0f);
  tubevote::WriteNrrdOnGrid(map.GetPointer(), grid.GetPointer(), dir / "zero.nrrd");
  const auto zero = read(dir / "zero.nrrd");
  const float * z = zero->GetBufferPointer();
  EXPECT_TRUE(std::all_of(z, z + zero->GetLargestPossibleRegion().GetNumberOfPixels(), [](float v) { return v == 0.0f; }));

  tubevote::NrrdOnGrid nrrd;
  nrrd.GridSize = { { 4, 4, 4 } };
  nrrd.BoxSize = { { 4, 4, 4 } };
  nrrd.BoxPixels = map->GetBufferPointer();
  nrrd.BytesPerPixel = 4;
  nrrd.TypeName = "float";
  nrrd.BoxPitch = { { 8, 0 } };
  ExpectInputError([&] { tubevote::WriteNrrdOnGrid(nrrd, dir / "e.nrrd"); }, { "e.nrrd", "pitch" });
}
