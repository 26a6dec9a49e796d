/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Writing a map computed on a crop of a large volume back onto the volume's
// grid as gzip NRRD (Documentation/Performance.md): tubevote::WriteNrrdOnGrid
// straight from the crop, against pasting the crop into a zero image of the
// whole grid and writing that with itk::ImageFileWriter (level 1, as the
// command line did before). Grid: 512 x 512 x range(0) slices; crop: the
// foreground box of the e2e benchmark's tree (403 x 251 voxels in x, y, all
// slices), 2 % of its voxels non-zero.

#include "tvImageIO.h"
#include "tvNrrdOnGridWriter.h"

#include "itkImage.h"
#include "itkImageAlgorithm.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace
{
using ImageType = itk::Image<float, 3>;

struct Case
{
  ImageType::Pointer grid; // geometry only
  ImageType::Pointer crop;
};

Case
MakeCase(itk::SizeValueType slices)
{
  Case c;
  c.grid = ImageType::New();
  c.grid->SetRegions(ImageType::RegionType(ImageType::SizeType{ { 512, 512, slices } }));
  ImageType::SpacingType spacing;
  spacing.Fill(0.5);
  c.grid->SetSpacing(spacing);
  const ImageType::IndexType start = { { 54, 130, 0 } };
  c.crop = ImageType::New();
  c.crop->SetRegions(ImageType::RegionType(ImageType::SizeType{ { 403, 251, slices } }));
  c.crop->SetSpacing(spacing);
  ImageType::PointType origin;
  c.grid->TransformIndexToPhysicalPoint(start, origin);
  c.crop->SetOrigin(origin);
  c.crop->Allocate(true);
  float * p = c.crop->GetBufferPointer();
  const auto n = c.crop->GetBufferedRegion().GetNumberOfPixels();
  for (itk::SizeValueType i = 0; i < n; i += 50)
  {
    p[i] = 1.0f + static_cast<float>(i % 97);
  }
  return c;
}

std::string
ScratchPath(const char * name)
{
  return (std::filesystem::temp_directory_path() / (std::string("tvMapWriterBenchmark-") + std::to_string(getpid()) + name))
    .string();
}

void
BM_WriteNrrdOnGrid(benchmark::State & state)
{
  const Case        c = MakeCase(static_cast<itk::SizeValueType>(state.range(0)));
  const std::string path = ScratchPath("-ongrid.nrrd");
  for (auto _ : state)
  {
    tubevote::WriteNrrdOnGrid(c.crop.GetPointer(), c.grid.GetPointer(), path);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * 512 * 512 * state.range(0) * 4);
  std::remove(path.c_str());
}

void
BM_PasteAndITKWriter(benchmark::State & state)
{
  const Case        c = MakeCase(static_cast<itk::SizeValueType>(state.range(0)));
  const std::string path = ScratchPath("-itk.nrrd");
  for (auto _ : state)
  {
    // What the command line did: a zero image of the whole grid per map.
    auto full = ImageType::New();
    full->CopyInformation(c.grid);
    full->SetRegions(c.grid->GetLargestPossibleRegion());
    full->Allocate(true);
    ImageType::IndexType start;
    c.grid->TransformPhysicalPointToIndex(c.crop->GetOrigin(), start);
    itk::ImageAlgorithm::Copy(c.crop.GetPointer(),
                              full.GetPointer(),
                              c.crop->GetLargestPossibleRegion(),
                              ImageType::RegionType(start, c.crop->GetLargestPossibleRegion().GetSize()));
    tubevote::WriteImageFile(full.GetPointer(), path);
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * 512 * 512 * state.range(0) * 4);
  std::remove(path.c_str());
}
} // namespace

BENCHMARK(BM_WriteNrrdOnGrid)->Arg(128)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_PasteAndITKWriter)->Arg(128)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
