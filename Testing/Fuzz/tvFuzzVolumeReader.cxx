/*=========================================================================
 *  libFuzzer target: the volume readers (MetaImage .mha, NIfTI .nii and
 *  .nii.gz, NRRD .nrrd) behind ReadImageHeader and ReadImageFile. The first
 *  byte picks the format; the rest is the file. Any input must either read
 *  or throw tubevote::InputError: no crash, no hang, no other exception.
 *  Images over 16 MiB are not read (the header checks still run).
 *=========================================================================*/
#include "tvFuzzUtilities.h"
#include "tvImageIO.h"
#include "tvInputError.h"

extern "C" int
LLVMFuzzerTestOneInput(const uint8_t * data, size_t size)
{
  if (size < 1)
  {
    return 0;
  }
  static const char * extensions[] = { ".mha", ".nii", ".nii.gz", ".nrrd" };
  const std::string   path = tvfuzz::WriteInput(data + 1, size - 1, extensions[data[0] % 4]);
  try
  {
    const auto header = tubevote::ReadImageHeader(path);
    if (header->GetImageSizeInBytes() <= (std::size_t{ 16 } << 20) && header->GetNumberOfDimensions() == 3)
    {
      tubevote::ReadImageFile<itk::Image<unsigned char, 3>>(path, header);
    }
  }
  catch (const tubevote::InputError &)
  {
  }
  return 0;
}
