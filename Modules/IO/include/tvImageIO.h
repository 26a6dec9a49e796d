/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvImageIO_h
#define tvImageIO_h

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "tvInputError.h"

#include <string>

namespace tubevote
{
/** Reads an ITK image with itk::ImageFileReader, converting the pixels to
 * TImage's type. Throws InputError (one line: "cannot read the image: ...")
 * if ITK cannot read the file. */
template <typename TImage>
typename TImage::Pointer
ReadImageFile(const std::string & path)
{
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(path);
  try
  {
    reader->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw InputError(path, std::string("cannot read the image: ") + e.GetDescription());
  }
  typename TImage::Pointer image = reader->GetOutput();
  image->DisconnectPipeline();
  return image;
}

/** Writes an ITK image with itk::ImageFileWriter (format from the
 * extension: .nrrd, .nii.gz, .mha, ...), compression on by default.
 * - image: any itk::Image (origin, spacing and direction are kept);
 * - path: output file;
 * - compress: use the format's compression (gzip for NRRD).
 * Throws InputError (one line) if ITK cannot write the file.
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
  try
  {
    writer->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    std::string message = e.GetDescription();
    for (char & c : message)
    {
      if (c == '\n' || c == '\r')
      {
        c = ' ';
      }
    }
    throw InputError(path, "cannot write image: " + message);
  }
}
} // namespace tubevote

#endif
