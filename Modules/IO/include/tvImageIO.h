/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvImageIO_h
#define tvImageIO_h

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "tvInputError.h"
#include "tvWriteError.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <type_traits>
#include <filesystem>

#include <string>

namespace tubevote
{
/** Reads the header of the image file `path` and checks it before any
 * voxel is read: a known format, a sane geometry (finite, non-zero spacing;
 * a negative spacing is folded into the direction by itk::ImageFileReader;
 * a finite, non-singular direction; a finite origin within 1e9 mm), and
 * image data that is all there and no more (raw: the header's byte count,
 * overflow-checked, against the data file; gzip / zlib: the inflated
 * length and the stream's integrity). MetaImage, NIfTI and NRRD are
 * checked, with attached or detached data.
 * Returns the ImageIO with its information read. Throws InputError (one
 * line naming the file and the problem) otherwise; what ITK, MetaIO or
 * NrrdIO print meanwhile is kept out of stderr.
 * \sa ReadImageFile */
itk::ImageIOBase::Pointer
ReadImageHeader(const std::string & path);

/** Runs `reader`'s Update() for the image file `path`, with ITK's and
 * MetaIO's messages captured: an exception, or a warning that reports
 * lost data (a short read, a truncated or corrupt stream), becomes one
 * InputError "cannot read the image: ..."; other warnings are printed on
 * stderr as one line each. */
void
UpdateImageReader(itk::ProcessObject * reader, const std::string & path);

/** Reads an ITK image with itk::ImageFileReader, converting the pixels to
 * TImage's type, after ReadImageHeader's checks (or with `header`, its
 * result for `path`, when the caller has it). Floating-point data read
 * into a narrower pixel type saturates (NaN gives 0 in an integer type).
 * Throws InputError (one line) for a bad or incomplete file. */
template <typename TImage>
typename TImage::Pointer
ReadImageFile(const std::string & path, itk::ImageIOBase * header = nullptr)
{
  using PixelType = typename TImage::PixelType;
  const itk::ImageIOBase::Pointer io = header != nullptr ? itk::ImageIOBase::Pointer(header) : ReadImageHeader(path);
  if constexpr (std::is_arithmetic_v<PixelType>)
  {
    // ITK converts pixels with a plain cast, undefined for a floating-point
    // value out of the target's range (a level set of 1e30 read as float or
    // as a byte; found by tvFuzzVolumeReader): such files are read as
    // double and saturated instead.
    const auto component = io->GetComponentType();
    const bool floating = component == itk::IOComponentEnum::FLOAT || component == itk::IOComponentEnum::DOUBLE;
    const bool narrowing = floating && (std::is_integral_v<PixelType> ||
                                        (component == itk::IOComponentEnum::DOUBLE && sizeof(PixelType) < sizeof(double)));
    if (narrowing)
    {
      using WideImageType = itk::Image<double, TImage::ImageDimension>;
      const auto wide = ReadImageFile<WideImageType>(path, io);
      auto       image = TImage::New();
      image->CopyInformation(wide);
      image->SetRegions(wide->GetLargestPossibleRegion());
      image->Allocate();
      const double * in = wide->GetBufferPointer();
      PixelType *    out = image->GetBufferPointer();
      const std::size_t count = wide->GetLargestPossibleRegion().GetNumberOfPixels();
      const double      lowest = static_cast<double>(std::numeric_limits<PixelType>::lowest());
      const double      highest = static_cast<double>(std::numeric_limits<PixelType>::max());
      for (std::size_t i = 0; i < count; ++i)
      {
        const double v = in[i];
        if constexpr (std::is_integral_v<PixelType>)
        {
          out[i] = std::isnan(v) ? PixelType{ 0 } : v <= lowest ? std::numeric_limits<PixelType>::lowest() : v >= highest ? std::numeric_limits<PixelType>::max() : static_cast<PixelType>(v);
        }
        else
        {
          out[i] = std::isfinite(v) ? static_cast<PixelType>(std::clamp(v, lowest, highest)) : static_cast<PixelType>(v);
        }
      }
      return image;
    }
  }
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(path);
  reader->SetImageIO(io);
  UpdateImageReader(reader, path);
  typename TImage::Pointer image = reader->GetOutput();
  image->DisconnectPipeline();
  return image;
}

/** Writes an ITK image with itk::ImageFileWriter (format from the
 * extension: .nrrd, .nii.gz, .mha, ...), compression on by default.
 * - image: any itk::Image (origin, spacing and direction are kept);
 * - path: output file;
 * - compress: use the format's compression (gzip for NRRD).
 * Throws the one-line error of ThrowWriteError (EnvironmentError for a full
 * disk, a missing folder or no permission) if ITK cannot write the file.
 * Not called WriteImage: with an itk::Image argument, argument-dependent
 * lookup would prefer itk::WriteImage, which writes uncompressed. */
template <typename TImage>
void
WriteImageFile(const TImage * image, const std::string & path, bool compress = true)
{
  using WriterType = itk::ImageFileWriter<TImage>;
  auto writer = WriterType::New();
  writer->SetInput(image);
  writer->SetFileName(path);
  writer->SetUseCompression(compress);
  // gzip level 1: the maps are mostly zero, so it compresses them nearly as
  // well as the default level, several times faster (a 512^3 float map:
  // 2.4 MB either way).
  writer->SetCompressionLevel(1);
  errno = 0;
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    ThrowWriteError(path, errno, OneLineMessage(e.GetDescription()));
  }
  // ITK's NRRD writer does not check fwrite: a full disk can pass silently.
  // The file must be a regular file holding at least the raw voxels.
  std::error_code ec;
  const auto      voxels = image->GetBufferedRegion().GetNumberOfPixels() * sizeof(typename TImage::PixelType);
  if (!std::filesystem::is_regular_file(path, ec) || (!compress && std::filesystem::file_size(path, ec) < voxels))
  {
    ThrowWriteError(path, errno, "the image file is incomplete");
  }
}
} // namespace tubevote

#endif
