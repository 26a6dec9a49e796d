/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvImageIO_h
#define tvImageIO_h

#include "itkImageFileWriter.h"
#include "tvInputError.h"

#include <string>

namespace tubevote
{
/** Writes an ITK image with itk::ImageFileWriter (format from the
 * extension: .nrrd, .nii.gz, .mha, ...), compression on by default.
 * - image: any itk::Image (origin, spacing and direction are kept);
 * - path: output file;
 * - compress: use the format's compression (gzip for NRRD).
 * Throws InputError (one line) if ITK cannot write the file. */
template <typename TImage>
void
WriteImage(const TImage * image, const std::string & path, bool compress = true)
{
  using WriterType = itk::ImageFileWriter<TImage>;
  auto writer = WriterType::New();
  writer->SetInput(image);
  writer->SetFileName(path);
  writer->SetUseCompression(compress);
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
