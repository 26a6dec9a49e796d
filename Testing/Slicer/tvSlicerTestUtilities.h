/*=========================================================================
 *  TubeVote Slicer / volume tests: running the real binary, reading files.
 *=========================================================================*/
#ifndef tvSlicerTestUtilities_h
#define tvSlicerTestUtilities_h

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "tvCommandRunner.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace tvtest
{
namespace fs = std::filesystem;

using tubevote::testing::CommandOptions;
using tubevote::testing::CommandResult;

inline std::string
ReadText(const fs::path & path)
{
  std::ifstream      in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/** A fresh folder for one test: <work dir>/<test suite>.<test name>. */
inline fs::path
TestFolder()
{
  const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(TUBEVOTE_TEST_WORK_DIR) /
                       (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/** Runs `command` (an argument vector) with RunCommand (tvCommandRunner.h):
 * stdout, stderr and the exit code; killed after 300 s by default (CTest
 * gives these tests 600). Not called Run: inside a TEST body that name is
 * ::testing::Test::Run. */
inline CommandResult
RunProgram(const std::vector<std::string> & command, const CommandOptions & options = CommandOptions{ 300.0 })
{
  return tubevote::testing::RunCommand(command, options);
}

/** `name = value` lines of a Slicer return-parameter file. */
inline std::map<std::string, std::string>
ReadReturnParameters(const fs::path & path)
{
  std::map<std::string, std::string> values;
  std::ifstream                      in(path);
  std::string                        line;
  while (std::getline(in, line))
  {
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      continue;
    auto trim = [](std::string s) {
      const auto a = s.find_first_not_of(" \t\r");
      const auto b = s.find_last_not_of(" \t\r");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    values[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return values;
}

template <typename TImage>
typename TImage::Pointer
ReadImage(const fs::path & path)
{
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(path.string());
  reader->Update();
  return reader->GetOutput();
}

template <typename TImage>
void
WriteImageFile(const TImage * image, const fs::path & path)
{
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(image);
  writer->SetFileName(path.string());
  writer->SetUseCompression(true);
  writer->Update();
}

/** Same size, spacing, origin and direction (tolerances in mm / unitless). */
template <typename TA, typename TB>
::testing::AssertionResult
SameGrid(const TA * a, const TB * b, double tolerance = 1e-4)
{
  if (a->GetLargestPossibleRegion().GetSize() != b->GetLargestPossibleRegion().GetSize())
    return ::testing::AssertionFailure() << "size " << a->GetLargestPossibleRegion().GetSize() << " vs "
                                         << b->GetLargestPossibleRegion().GetSize();
  if (a->GetLargestPossibleRegion().GetIndex() != b->GetLargestPossibleRegion().GetIndex())
    return ::testing::AssertionFailure() << "start index differs";
  for (int k = 0; k < 3; ++k)
  {
    if (std::abs(a->GetSpacing()[k] - b->GetSpacing()[k]) > tolerance)
      return ::testing::AssertionFailure() << "spacing " << a->GetSpacing() << " vs " << b->GetSpacing();
    if (std::abs(a->GetOrigin()[k] - b->GetOrigin()[k]) > tolerance)
      return ::testing::AssertionFailure() << "origin " << a->GetOrigin() << " vs " << b->GetOrigin();
    for (int j = 0; j < 3; ++j)
      if (std::abs(a->GetDirection()[k][j] - b->GetDirection()[k][j]) > tolerance)
        return ::testing::AssertionFailure() << "direction\n" << a->GetDirection() << " vs\n" << b->GetDirection();
  }
  return ::testing::AssertionSuccess();
}
} // namespace tvtest

#endif
