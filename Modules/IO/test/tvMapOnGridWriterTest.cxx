/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// tubevote::PasteIntoGrid and WriteMapOnGrid (tvMapOnGridWriter.h): a map on
// a crop of a grid (offset, anisotropic, flipped direction) lands on the
// grid at the crop's voxels, zero elsewhere; a .nrrd and a .mha of it read
// back to the same pixels and geometry; the peak bytes of the paste; the
// pages of a lazily mapped map that were never written are not read in.

#include "tvAddressSanitizer.h"
#include "tvImageIO.h"
#include "tvMapOnGridWriter.h"
#include "tvMemoryBudget.h"

#include "itkLazyZeroImageContainer.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkRegionOfInterestImageFilter.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <unistd.h>

namespace
{
using ImageType = itk::Image<float, 3>;

/** A 30 x 20 x 25 grid, spacing (0.6, 0.5, 0.4), origin (30, -25, -8), x flipped. */
ImageType::Pointer
MakeGrid()
{
  auto                 grid = ImageType::New();
  ImageType::SizeType  size = { { 30, 20, 25 } };
  ImageType::IndexType start = { { 0, 0, 0 } };
  grid->SetRegions(ImageType::RegionType(start, size));
  ImageType::SpacingType spacing;
  spacing[0] = 0.6;
  spacing[1] = 0.5;
  spacing[2] = 0.4;
  grid->SetSpacing(spacing);
  ImageType::PointType origin;
  origin[0] = 30.0;
  origin[1] = -25.0;
  origin[2] = -8.0;
  grid->SetOrigin(origin);
  ImageType::DirectionType direction;
  direction.SetIdentity();
  direction(0, 0) = -1.0;
  grid->SetDirection(direction);
  return grid; // geometry only, never allocated
}

/** The crop of `grid` at index (4, 7, 3), size 9 x 5 x 6, each voxel 1 + its grid index sum. */
ImageType::Pointer
MakeCrop(const ImageType * grid)
{
  auto full = ImageType::New();
  full->CopyInformation(grid);
  full->SetRegions(grid->GetLargestPossibleRegion());
  full->Allocate(true);
  ImageType::RegionType box({ { 4, 7, 3 } }, { { 9, 5, 6 } });
  for (itk::ImageRegionIteratorWithIndex<ImageType> it(full, box); !it.IsAtEnd(); ++it)
  {
    const auto & i = it.GetIndex();
    it.Set(static_cast<float>(1 + i[0] + i[1] + i[2]));
  }
  auto roi = itk::RegionOfInterestImageFilter<ImageType, ImageType>::New();
  roi->SetInput(full);
  roi->SetRegionOfInterest(box);
  roi->Update();
  ImageType::Pointer crop = roi->GetOutput();
  crop->DisconnectPipeline();
  return crop;
}

/** `image` is the grid's geometry with the crop's pixels at their voxels, zero elsewhere. */
void
ExpectOnGrid(const ImageType * image, const ImageType * grid)
{
  ASSERT_EQ(image->GetLargestPossibleRegion(), grid->GetLargestPossibleRegion());
  for (unsigned int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(image->GetSpacing()[k], grid->GetSpacing()[k], 1e-9);
    EXPECT_NEAR(image->GetOrigin()[k], grid->GetOrigin()[k], 1e-9);
    for (unsigned int j = 0; j < 3; ++j)
      EXPECT_NEAR(image->GetDirection()(k, j), grid->GetDirection()(k, j), 1e-9);
  }
  const ImageType::RegionType box({ { 4, 7, 3 } }, { { 9, 5, 6 } });
  std::size_t                 nonzero = 0;
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    const auto & i = it.GetIndex();
    const float  expected = box.IsInside(i) ? static_cast<float>(1 + i[0] + i[1] + i[2]) : 0.0f;
    ASSERT_EQ(it.Get(), expected) << "at " << i;
    nonzero += it.Get() != 0.0f;
  }
  EXPECT_EQ(nonzero, box.GetNumberOfPixels());
}

TEST(MapOnGridWriter, PasteIntoGridPutsTheCropAtItsVoxels)
{
  const auto grid = MakeGrid();
  const auto crop = MakeCrop(grid);
  ASSERT_NE(crop->GetOrigin(), grid->GetOrigin());
  ExpectOnGrid(tubevote::PasteIntoGrid(crop.GetPointer(), grid.GetPointer()), grid);
}

TEST(MapOnGridWriter, NrrdAndOtherFormatsReadBackTheSameGrid)
{
  const auto  grid = MakeGrid();
  const auto  crop = MakeCrop(grid);
  const auto  folder = std::filesystem::temp_directory_path() / "tvMapOnGridWriterTest";
  std::filesystem::create_directories(folder);
  for (const char * name : { "map.nrrd", "map.mha", "map.nii.gz" })
  {
    const std::string path = (folder / name).string();
    tubevote::WriteMapOnGrid(crop.GetPointer(), grid.GetPointer(), path);
    SCOPED_TRACE(name);
    if (std::string(name) == "map.nii.gz")
    {
      // NIfTI keeps the geometry as a float quaternion: compare the pixels only.
      const auto back = tubevote::ReadImageFile<ImageType>(path);
      back->CopyInformation(grid);
      ExpectOnGrid(back, grid);
    }
    else
      ExpectOnGrid(tubevote::ReadImageFile<ImageType>(path), grid);
  }
  std::filesystem::remove_all(folder);
}

TEST(MapOnGridWriter, WithoutGridTheMapsOwnGrid)
{
  const auto  grid = MakeGrid();
  const auto  crop = MakeCrop(grid);
  const auto  folder = std::filesystem::temp_directory_path() / "tvMapOnGridWriterTestOwn";
  std::filesystem::create_directories(folder);
  for (const char * name : { "map.nrrd", "map.mha" })
  {
    const std::string path = (folder / name).string();
    tubevote::WriteMapOnGrid(crop.GetPointer(), nullptr, path);
    const auto back = tubevote::ReadImageFile<ImageType>(path);
    SCOPED_TRACE(name);
    ASSERT_EQ(back->GetLargestPossibleRegion().GetSize(), crop->GetLargestPossibleRegion().GetSize());
    for (unsigned int k = 0; k < 3; ++k)
      EXPECT_NEAR(back->GetOrigin()[k], crop->GetOrigin()[k], 1e-9);
    itk::ImageRegionConstIterator<ImageType> a(crop, crop->GetLargestPossibleRegion());
    itk::ImageRegionConstIterator<ImageType> b(back, back->GetLargestPossibleRegion());
    for (; !a.IsAtEnd(); ++a, ++b)
      ASSERT_EQ(a.Get(), b.Get());
  }
  std::filesystem::remove_all(folder);
}

TEST(MapOnGridWriter, PeakBytesOnlyWhenAMapIsPasted)
{
  const auto   grid = MakeGrid();
  const double full = 4.0 * 30 * 20 * 25;
  EXPECT_EQ(tubevote::MapOnGridPeakBytes(grid, { "", "a.nrrd", "b.NRRD" }), 0.0);
  EXPECT_EQ(tubevote::MapOnGridPeakBytes(grid, { "a.nrrd", "b.mha" }), full);
  EXPECT_EQ(tubevote::MapOnGridPeakBytes(grid, { "a.nii.gz", "b.mha" }), full); // written one after the other
  EXPECT_EQ(tubevote::MapOnGridPeakBytes(nullptr, { "b.mha" }), 0.0);
}
} // namespace

TEST(MapOnGridWriter, PagesNeverWrittenAreNotReadIn)
{
  // A 64 MB lazily mapped map with 200 voxels set: the file holds them and
  // zeros, and writing it does not fault in the pages never written (on a
  // kernel without a shared zero page, as on our VMs, a read fault
  // allocates a page: scanning the map made all of it resident).
  auto                image = ImageType::New();
  ImageType::SizeType size = { { 256, 256, 256 } };
  image->SetRegions(size);
  itk::AllocateLazyZero(image.GetPointer(), false);
  float * buffer = image->GetBufferPointer();
  for (std::size_t k = 0; k < 200; ++k)
  {
    const std::size_t voxel = (k * 2654435761u) % (256u * 256u * 256u);
    buffer[voxel] = static_cast<float>(k + 1);
  }
  const auto path = std::filesystem::temp_directory_path() / ("tv_lazy_map_" + std::to_string(getpid()) + ".nrrd");
  double before = 0.0, peak = 0.0, after = 0.0;
  tubevote::ResidentBytes(before, peak);
  tubevote::WriteMapOnGrid(image.GetPointer(), nullptr, path.string());
  tubevote::ResidentBytes(after, peak);
#ifndef TUBEVOTE_ASAN
  EXPECT_LT(after - before, 16.0 * 1048576.0) << "the write faulted in the map's untouched pages";
#endif
  const auto back = tubevote::ReadImageFile<ImageType>(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(back->GetLargestPossibleRegion().GetSize(), size);
  const float * read = back->GetBufferPointer();
  std::size_t   nonzero = 0;
  for (std::size_t k = 0; k < 200; ++k)
  {
    const std::size_t voxel = (k * 2654435761u) % (256u * 256u * 256u);
    EXPECT_EQ(read[voxel], static_cast<float>(k + 1)) << "voxel " << voxel;
  }
  for (std::size_t v = 0; v < 256u * 256u * 256u; ++v)
    nonzero += read[v] != 0.0f;
  EXPECT_EQ(nonzero, 200u);
}
