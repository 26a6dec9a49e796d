/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvVolumeInput.h"

#include "tvImageIO.h"
#include "tvInputError.h"
#include "tvUsageError.h"

#include <cmath>
#include <cstdint>
#include <filesystem>

namespace tubevote
{
namespace
{
/** Reads the file as TPixel and keeps its ForegroundBox; the image read is
 * freed on return. */
template <typename TPixel>
PipelineInput
ReadAs(const std::string & path, itk::ImageIOBase * header, const PipelineParameters & parameters, bool keepValues)
{
  const auto image = ReadImageFile<itk::Image<TPixel, 3>>(path, header);
  return keepValues ? MakeVolumeInput(image.GetPointer(), parameters, path)
                    : MakeMaskVolumeInput(image.GetPointer(), parameters, path);
}
} // namespace

PipelineInput
ReadVolumeInput(const std::string & path, const PipelineParameters & parameters, const std::string & thresholdOption,
                bool keepValues)
{
  namespace fs = std::filesystem;
  if (!fs::exists(path))
  {
    throw InputError(path, "no such file");
  }
  if (fs::is_directory(path))
  {
    throw InputError(path, "is a folder, not a file");
  }
  // The header, the geometry and the completeness of the data.
  const auto io = ReadImageHeader(path);
  if (io->GetNumberOfDimensions() != 3)
  {
    throw InputError(path, "the image is " + std::to_string(io->GetNumberOfDimensions()) +
                             "-D; a 3-D volume is needed");
  }
  if (io->GetNumberOfComponents() != 1)
  {
    throw InputError(path, "the image has " + std::to_string(io->GetNumberOfComponents()) +
                             " components per voxel; a scalar label or mask image is needed");
  }
  const auto component = io->GetComponentType();
  const bool isFloat = component == itk::IOComponentEnum::FLOAT || component == itk::IOComponentEnum::DOUBLE;
  if (isFloat && std::isnan(parameters.threshold) && std::isnan(parameters.label))
  {
    throw UsageError(path + ": a floating-point image needs " + thresholdOption);
  }
  switch (component)
  {
    case itk::IOComponentEnum::UCHAR:
      return ReadAs<uint8_t>(path, io, parameters, keepValues);
    case itk::IOComponentEnum::CHAR:
      return ReadAs<int8_t>(path, io, parameters, keepValues);
    case itk::IOComponentEnum::USHORT:
      return ReadAs<uint16_t>(path, io, parameters, keepValues);
    case itk::IOComponentEnum::SHORT:
      return ReadAs<int16_t>(path, io, parameters, keepValues);
    case itk::IOComponentEnum::UINT:
      return ReadAs<uint32_t>(path, io, parameters, keepValues);
    case itk::IOComponentEnum::INT:
      return ReadAs<int32_t>(path, io, parameters, keepValues);
    default: // float, double and 64-bit integers: as float
      return ReadAs<float>(path, io, parameters, keepValues);
  }
}
} // namespace tubevote
