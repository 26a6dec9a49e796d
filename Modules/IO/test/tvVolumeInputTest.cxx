/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::ReadVolumeInput: the header checks, the float-volume
// rule with the caller's spelling of the threshold option, and the
// foreground box of integer and float volumes on the file's grid.

#include "tvIOTestUtilities.h"
#include "tvImageIO.h"
#include "tvUsageError.h"
#include "tvVolumeInput.h"

#include "itkImage.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>

using tubevote::testing::ExpectInputError;
using tubevote::testing::TempDir;
using tubevote::testing::WriteFile;

namespace
{
/** A 10 x 8 x 6 image, spacing (0.5, 1, 2), origin (1, 2, 3), valued
 * `inside` on the box [3, 5] x [2, 4] x [1, 3] and `outside` elsewhere. */
template <typename TPixel>
typename itk::Image<TPixel, 3>::Pointer
MakeBoxImage(TPixel inside, TPixel outside)
{
  using ImageType = itk::Image<TPixel, 3>;
  auto                          image = ImageType::New();
  typename ImageType::SizeType size = { { 10, 8, 6 } };
  image->SetRegions(typename ImageType::RegionType(size));
  typename ImageType::SpacingType spacing;
  spacing[0] = 0.5;
  spacing[1] = 1.0;
  spacing[2] = 2.0;
  image->SetSpacing(spacing);
  typename ImageType::PointType origin;
  origin[0] = 1.0;
  origin[1] = 2.0;
  origin[2] = 3.0;
  image->SetOrigin(origin);
  image->Allocate();
  image->FillBuffer(outside);
  for (itk::IndexValueType z = 1; z <= 3; ++z)
    for (itk::IndexValueType y = 2; y <= 4; ++y)
      for (itk::IndexValueType x = 3; x <= 5; ++x)
        image->SetPixel({ { x, y, z } }, inside);
  return image;
}

const char * const CLISpelling = "--threshold X (and --inside below|above)";

/** The box plus one voxel: index [2, 6] x [1, 5] x [0, 4] of the file's
 * grid, whose geometry the grid keeps; as the foreground's mask (the
 * default) or, with keepValues, as the float ForegroundBox. */
void
ExpectForegroundBox(const tubevote::PipelineInput & in, const std::string & path)
{
  EXPECT_EQ(in.kind, tubevote::PipelineInputKind::Volume);
  EXPECT_EQ(in.name, path);
  ASSERT_TRUE(in.grid);
  ASSERT_TRUE(in.volume || in.mask);
  const itk::Size<3> gridSize = { { 10, 8, 6 } };
  EXPECT_EQ(in.grid->GetLargestPossibleRegion().GetSize(), gridSize);
  EXPECT_DOUBLE_EQ(in.grid->GetSpacing()[2], 2.0);
  EXPECT_DOUBLE_EQ(in.grid->GetOrigin()[0], 1.0);
  const itk::ImageBase<3> * box = in.volume ? static_cast<const itk::ImageBase<3> *>(in.volume.GetPointer())
                                            : static_cast<const itk::ImageBase<3> *>(in.mask.GetPointer());
  const itk::Size<3> size = { { 5, 5, 5 } };
  EXPECT_EQ(box->GetLargestPossibleRegion().GetSize(), size);
  itk::Point<double, 3> first;
  box->TransformIndexToPhysicalPoint(box->GetLargestPossibleRegion().GetIndex(), first);
  EXPECT_DOUBLE_EQ(first[0], 1.0 + 2 * 0.5);
  EXPECT_DOUBLE_EQ(first[1], 2.0 + 1 * 1.0);
  EXPECT_DOUBLE_EQ(first[2], 3.0 + 0 * 2.0);
}
} // namespace

TEST(VolumeInput, ReadsAnIntegerMaskAsItsForegroundBox)
{
  TempDir           dir;
  const std::string path = dir / "mask.nrrd";
  tubevote::WriteImageFile(MakeBoxImage<uint16_t>(7, 0).GetPointer(), path);
  // By default the foreground's mask (no float copy); with keepValues the
  // values as float.
  const auto masked = tubevote::ReadVolumeInput(path, tubevote::PipelineParameters(), CLISpelling);
  ExpectForegroundBox(masked, path);
  ASSERT_TRUE(masked.mask);
  EXPECT_FALSE(masked.volume);
  const auto in = tubevote::ReadVolumeInput(path, tubevote::PipelineParameters(), CLISpelling, true);
  ExpectForegroundBox(in, path);
  ASSERT_TRUE(in.volume);
  // Voxel (4, 3, 2) of the file (inside) and (2, 1, 0) (the padding).
  itk::Index<3> inside, padding;
  itk::Point<double, 3> p;
  in.grid->TransformIndexToPhysicalPoint({ { 4, 3, 2 } }, p);
  ASSERT_TRUE(in.volume->TransformPhysicalPointToIndex(p, inside));
  ASSERT_TRUE(masked.mask->TransformPhysicalPointToIndex(p, inside));
  EXPECT_EQ(masked.mask->GetPixel(inside), 1);
  ASSERT_TRUE(in.volume->TransformPhysicalPointToIndex(p, inside));
  in.grid->TransformIndexToPhysicalPoint({ { 2, 1, 0 } }, p);
  ASSERT_TRUE(in.volume->TransformPhysicalPointToIndex(p, padding));
  EXPECT_FLOAT_EQ(in.volume->GetPixel(inside), 7.0f);
  EXPECT_FLOAT_EQ(in.volume->GetPixel(padding), 0.0f);
  ASSERT_TRUE(masked.mask->TransformPhysicalPointToIndex(p, padding));
  EXPECT_EQ(masked.mask->GetPixel(padding), 0);
}

TEST(VolumeInput, FloatVolumeNeedsAThresholdNamedAsTheCallerSpellsIt)
{
  TempDir           dir;
  const std::string path = dir / "level.mha";
  tubevote::WriteImageFile(MakeBoxImage<float>(-1.0f, 1.0f).GetPointer(), path);
  for (const std::string spelling : { CLISpelling, "threshold=X (and inside='below'|'above')" })
  {
    try
    {
      tubevote::ReadVolumeInput(path, tubevote::PipelineParameters(), spelling);
      ADD_FAILURE() << "no UsageError";
    }
    catch (const tubevote::UsageError & e)
    {
      EXPECT_EQ(std::string(e.what()), path + ": a floating-point image needs " + spelling);
    }
  }
  tubevote::PipelineParameters p;
  p.threshold = 0.0; // inside below 0: the box
  ExpectForegroundBox(tubevote::ReadVolumeInput(path, p, CLISpelling), path);
  tubevote::PipelineParameters labelled;
  labelled.label = -1.0; // a label is a rule too
  ExpectForegroundBox(tubevote::ReadVolumeInput(path, labelled, CLISpelling), path);
}

TEST(VolumeInput, RefusesWhatIsNoScalar3DVolume)
{
  TempDir           dir;
  const auto        none = tubevote::PipelineParameters();
  const std::string missing = dir / "missing.nrrd";
  ExpectInputError([&] { tubevote::ReadVolumeInput(missing, none, CLISpelling); }, { missing, "no such file" });
  ExpectInputError([&] { tubevote::ReadVolumeInput(dir.Path().string(), none, CLISpelling); },
                   { "is a folder, not a file" });

  const std::string garbage = dir / "garbage.nrrd";
  WriteFile(garbage, "this is no image\n");
  ExpectInputError([&] { tubevote::ReadVolumeInput(garbage, none, CLISpelling); }, { garbage });

  using Slice = itk::Image<uint8_t, 2>;
  auto             slice = Slice::New();
  Slice::SizeType  sliceSize = { { 4, 4 } };
  slice->SetRegions(Slice::RegionType(sliceSize));
  slice->Allocate(true);
  const std::string flat = dir / "slice.nrrd";
  tubevote::WriteImageFile(slice.GetPointer(), flat);
  ExpectInputError([&] { tubevote::ReadVolumeInput(flat, none, CLISpelling); }, { flat, "2-D; a 3-D volume is needed" });

  using Vectors = itk::Image<itk::Vector<float, 3>, 3>;
  auto              field = Vectors::New();
  Vectors::SizeType fieldSize = { { 3, 3, 3 } };
  field->SetRegions(Vectors::RegionType(fieldSize));
  field->Allocate(true);
  const std::string vectors = dir / "field.nrrd";
  tubevote::WriteImageFile(field.GetPointer(), vectors);
  ExpectInputError([&] { tubevote::ReadVolumeInput(vectors, none, CLISpelling); }, { vectors, "3 components per voxel" });

  const std::string empty = dir / "empty.nrrd";
  tubevote::WriteImageFile(MakeBoxImage<uint8_t>(0, 0).GetPointer(), empty);
  ExpectInputError([&] { tubevote::ReadVolumeInput(empty, none, CLISpelling); }, { empty, "the foreground is empty" });
}

// ---------------------------------------------------------------------------
// Incomplete data and bad geometry (issue 22): every format cut, padded and
// (compressed) damaged must throw one InputError naming the file before a
// voxel is read.
namespace
{
/** The bytes of `path`. */
std::string
ReadBytes(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/** `path` rewritten as its first `size` bytes, or padded with zeros. */
void
Resize(const std::string & path, std::size_t size)
{
  std::string bytes = ReadBytes(path);
  bytes.resize(size, '\0');
  WriteFile(path, bytes);
}
} // namespace

TEST(VolumeInput, RefusesTruncatedAndOverlongRawData)
{
  TempDir dir;
  for (const std::string name : { "mask.mha", "mask.nii", "mask.nrrd" })
  {
    const std::string path = dir / name;
    tubevote::WriteImageFile(MakeBoxImage<uint8_t>(1, 0).GetPointer(), path, false);
    const std::size_t size = std::filesystem::file_size(path);
    EXPECT_NO_THROW(tubevote::ReadImageHeader(path)) << name;
    for (const std::size_t cut : { size - 1, size - 240, size - 470 })
    {
      Resize(path, cut);
      ExpectInputError([&] { tubevote::ReadImageHeader(path); }, { path, "truncated" });
      ExpectInputError([&] { tubevote::ReadVolumeInput(path, {}, CLISpelling); }, { path, "truncated" });
    }
    Resize(path, size + 7);
    ExpectInputError([&] { tubevote::ReadImageHeader(path); }, { path, "over-long", "480" });
  }
}

TEST(VolumeInput, RefusesCutAndDamagedCompressedData)
{
  TempDir dir;
  for (const std::string name : { "mask.mha", "mask.nii.gz", "mask.nrrd" })
  {
    const std::string path = dir / name;
    tubevote::WriteImageFile(MakeBoxImage<uint8_t>(1, 0).GetPointer(), path, true);
    const std::string whole = ReadBytes(path);
    EXPECT_NO_THROW(tubevote::ReadImageHeader(path)) << name;
    for (const std::size_t cut : { whole.size() - 1, whole.size() - 9, whole.size() / 2 })
    {
      WriteFile(path, whole.substr(0, cut));
      ExpectInputError([&] { tubevote::ReadImageHeader(path); }, { path });
    }
    std::string damaged = whole;
    // The stream's checksum: zlib's Adler-32 ends a MetaImage stream, gzip's
    // CRC-32 comes before the length.
    damaged[damaged.size() - (name == "mask.mha" ? 2 : 6)] ^= 0x55;
    WriteFile(path, damaged);
    ExpectInputError([&] { tubevote::ReadImageHeader(path); }, { path, "corrupt compressed data" });
  }
}

TEST(VolumeInput, RefusesBadGeometry)
{
  TempDir           dir;
  const std::string head = "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\n";
  const std::string tail = "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n" + std::string(8, '\0');
  const struct
  {
    const char * line;
    const char * words;
  } cases[] = {
    { "ElementSpacing = 1 0 1\n", "spacing of axis 1 is 0" },
    { "ElementSpacing = nan 1 1\n", "ElementSpacing has 'nan'" },
    { "ElementSpacing = 1 1 -inf\n", "ElementSpacing has '-inf'" },
    { "TransformMatrix = 1 0 0 2 0 0 0 0 1\n", "singular" },
    { "TransformMatrix = 1 0 0 0 inf 0 0 0 1\n", "TransformMatrix has 'inf'" },
    { "Offset = 0 0 2e9\n", "origin" },
    { "Offset = nan 0 0\n", "Offset has 'nan'" },
  };
  for (const auto & c : cases)
  {
    const std::string path = dir / "bad.mha";
    WriteFile(path, head + c.line + tail);
    ExpectInputError([&] { tubevote::ReadImageFile<itk::Image<uint8_t, 3>>(path); }, { path, c.words });
  }
}

TEST(VolumeInput, NegativeSpacingIsFoldedIntoTheDirection)
{
  // The choice of Robustness.md: ITK's reader makes the spacing positive and
  // flips the direction's column, so every voxel keeps its physical place.
  TempDir           dir;
  const std::string path = dir / "flipped.mha";
  WriteFile(path, "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementSpacing = -2 1 0.5\n"
                  "Offset = 10 0 0\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n" +
                    std::string(8, '\1'));
  const auto image = tubevote::ReadImageFile<itk::Image<uint8_t, 3>>(path);
  EXPECT_DOUBLE_EQ(image->GetSpacing()[0], 2.0);
  EXPECT_DOUBLE_EQ(image->GetDirection()(0, 0), -1.0);
  itk::Point<double, 3> p;
  image->TransformIndexToPhysicalPoint({ { 1, 1, 1 } }, p);
  EXPECT_DOUBLE_EQ(p[0], 10.0 - 2.0);
  EXPECT_DOUBLE_EQ(p[1], 1.0);
  EXPECT_DOUBLE_EQ(p[2], 0.5);
}
