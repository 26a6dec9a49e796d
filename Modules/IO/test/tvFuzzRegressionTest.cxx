/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// The volume fuzzer's corpus replayed in the suite (Release and sanitizer
// builds), with the fuzzer's own rule: each input reads or throws
// InputError. And the finding it made: floating-point data converted to a
// narrower pixel type saturates instead of ITK's undefined plain cast.

#include "tvIOTestUtilities.h"
#include "tvImageIO.h"
#include "tvInputError.h"

#include "itkImage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <vector>

using tubevote::testing::TempDir;

namespace
{
template <typename TPixel>
std::string
WriteLine(const std::vector<TPixel> & values, const std::string & path)
{
  using ImageType = itk::Image<TPixel, 3>;
  auto                         image = ImageType::New();
  typename ImageType::SizeType size = { { values.size(), 1, 1 } };
  image->SetRegions(typename ImageType::RegionType(size));
  image->Allocate();
  std::copy(values.begin(), values.end(), image->GetBufferPointer());
  tubevote::WriteImageFile(image.GetPointer(), path, false);
  return path;
}

/** Reading `path` throws InputError: one line, naming `expected`. */
void
ExpectRefusedInOneLine(const std::string & path, const std::string & expected)
{
  try
  {
    tubevote::ReadImageFile<itk::Image<unsigned char, 3>>(path);
    ADD_FAILURE() << path << " was read; expected a refusal naming '" << expected << "'";
  }
  catch (const tubevote::InputError & e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find(expected), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}
} // namespace

TEST(FuzzRegression, FloatDataOutOfRangeSaturatesInANarrowerPixelType)
{
  TempDir     dir;
  const float inf = std::numeric_limits<float>::infinity();
  const auto  path = WriteLine<float>({ 1e30f, -1e30f, std::nanf(""), 200.7f, -3.0f, inf, 7.0f }, dir / "f.nrrd");
  const auto  bytes = tubevote::ReadImageFile<itk::Image<unsigned char, 3>>(path);
  const std::vector<int> expected{ 255, 0, 0, 200, 0, 255, 7 };
  for (std::size_t i = 0; i < expected.size(); ++i)
  {
    EXPECT_EQ(static_cast<int>(bytes->GetBufferPointer()[i]), expected[i]) << "voxel " << i;
  }
  const auto shorts = tubevote::ReadImageFile<itk::Image<short, 3>>(path);
  EXPECT_EQ(shorts->GetBufferPointer()[0], std::numeric_limits<short>::max());
  EXPECT_EQ(shorts->GetBufferPointer()[4], -3);
  EXPECT_EQ(shorts->GetLargestPossibleRegion().GetSize()[0], expected.size());

  const double dinf = std::numeric_limits<double>::infinity();
  const auto   wide = WriteLine<double>({ 1e300, -1e300, 0.25, dinf, -dinf }, dir / "d.nrrd");
  const auto   floats = tubevote::ReadImageFile<itk::Image<float, 3>>(wide);
  EXPECT_EQ(floats->GetBufferPointer()[0], std::numeric_limits<float>::max());
  EXPECT_EQ(floats->GetBufferPointer()[1], std::numeric_limits<float>::lowest());
  EXPECT_EQ(floats->GetBufferPointer()[2], 0.25f);
  EXPECT_EQ(floats->GetBufferPointer()[3], inf);
  EXPECT_EQ(floats->GetBufferPointer()[4], -inf);
  // Same type: read as is.
  const auto same = tubevote::ReadImageFile<itk::Image<double, 3>>(wide);
  EXPECT_EQ(same->GetBufferPointer()[0], 1e300);
}

TEST(FuzzRegression, VolumeCorpusReadsOrThrowsInputError)
{
  namespace fs = std::filesystem;
  const fs::path corpus = fs::path(__FILE__).parent_path() / "../../../Testing/Fuzz/corpus/tvFuzzVolumeReader";
  ASSERT_TRUE(fs::is_directory(corpus)) << corpus;
  static const char * extensions[] = { ".mha", ".nii", ".nii.gz", ".nrrd" };
  TempDir             dir;
  std::size_t         inputs = 0;
  std::size_t         read = 0;
  for (const auto & entry : fs::directory_iterator(corpus))
  {
    std::ifstream           in(entry.path(), std::ios::binary);
    const std::vector<char> data{ std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>() };
    if (data.empty())
    {
      continue;
    }
    ++inputs;
    const std::string path = dir / ("input" + std::string(extensions[static_cast<unsigned char>(data[0]) % 4]));
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(data.data() + 1, static_cast<std::streamsize>(data.size() - 1));
    }
    try
    {
      const auto header = tubevote::ReadImageHeader(path);
      if (header->GetImageSizeInBytes() <= (std::size_t{ 16 } << 20) && header->GetNumberOfDimensions() == 3)
      {
        tubevote::ReadImageFile<itk::Image<unsigned char, 3>>(path, header);
        ++read;
      }
    }
    catch (const tubevote::InputError & e)
    {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << entry.path().filename() << ": " << what;
    }
    catch (const std::exception & e)
    {
      ADD_FAILURE() << entry.path().filename() << ": not an InputError: " << e.what();
    }
  }
  EXPECT_GE(inputs, 25u);
  EXPECT_GE(read, 1u); // the corpus holds readable volumes too
}

TEST(FuzzRegression, MetaImageNDimsOutsideOneToTenIsRefusedInOneLine)
{
  // Finding 5: MetaIO loops without end on "NDims =-3".
  TempDir dir;
  for (const char * dims : { "-3", "0", "11", "x", "1e9" })
  {
    const std::string path = dir / "bad.mha";
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out << "ObjectType = Image\nNDims =" << dims
          << "\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"
          << std::string(8, '\1');
    }
    ExpectRefusedInOneLine(path, "NDims = " + std::string(dims));
  }
  // A valid header still reads.
  const std::string good = dir / "good.mha";
  {
    std::ofstream out(good, std::ios::binary | std::ios::trunc);
    out << "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"
        << std::string(8, '\1');
  }
  const auto image = tubevote::ReadImageFile<itk::Image<unsigned char, 3>>(good);
  EXPECT_EQ(image->GetLargestPossibleRegion().GetNumberOfPixels(), 8u);
}

TEST(FuzzRegression, MetaImageHeaderIsScannedAsMetaIOReadsIt)
{
  // Finding 6: MetaIO takes a line without '=' for a key whose value is
  // after the next separator, so "junk\nElementDataFile = LOCAL" is one
  // field and the header goes on; the pre-check had stopped at that line,
  // and missed a later ElementDataFile without a value, on which MetaIO
  // allocates the rest of the file from a failed stream (2^63 bytes).
  TempDir           dir;
  const std::string swallowed = dir / "swallowed.mha";
  {
    std::ofstream out(swallowed, std::ios::binary | std::ios::trunc);
    out << "junk line\nElementDataFile = LOCAL\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
           "ElementDataFile = LOCAL\n"
        << std::string(8, '\3');
  }
  const auto image = tubevote::ReadImageFile<itk::Image<unsigned char, 3>>(swallowed);
  EXPECT_EQ(image->GetLargestPossibleRegion().GetNumberOfPixels(), 8u);
  EXPECT_EQ(image->GetBufferPointer()[7], 3);

  const std::string noValue = dir / "novalue.mha";
  {
    std::ofstream out(noValue, std::ios::binary | std::ios::trunc);
    out << "junk\nElementDataFile = LOCAL\nNDims = 3\nDimSize = 6 6 6\nCompressedData = True\n"
           "ElementType = MET_UCHAR\nElementDataFile"
        << std::string(3, '\0') << "\n"
        << std::string(9, '\0');
  }
  ExpectRefusedInOneLine(noValue, "ElementDataFile has no value");
}

TEST(FuzzRegression, MultiFileMetaImageWithAMissingSliceIsRefused)
{
  // Found in the fuzzer's corpus: MetaIO reads a multi-file MetaImage
  // ("slice%d.raw 1 3 1") whose slice file is missing with zeros in its
  // place, says "cannot construct file" and succeeds; the run went on.
  TempDir           dir;
  const std::string header = dir / "slices.mha";
  {
    std::ofstream out(header, std::ios::binary | std::ios::trunc);
    out << "ObjectType = Image\nNDims = 3\nDimSize = 2 2 3\nElementType = MET_UCHAR\n"
           "ElementDataFile = slice%d.raw 1 3 1\n";
  }
  for (const int k : { 1, 2 })
  {
    std::ofstream out(dir / ("slice" + std::to_string(k) + ".raw"), std::ios::binary | std::ios::trunc);
    out << std::string(4, '\5');
  }
  ExpectRefusedInOneLine(header, "cannot construct file");
  // With the third slice it reads.
  {
    std::ofstream out(dir / "slice3.raw", std::ios::binary | std::ios::trunc);
    out << std::string(4, '\5');
  }
  const auto image = tubevote::ReadImageFile<itk::Image<unsigned char, 3>>(header);
  EXPECT_EQ(image->GetBufferPointer()[11], 5);
}
