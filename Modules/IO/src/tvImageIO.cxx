/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvImageIO.h"

#include "itkImageIOFactory.h"
#include "tvFileUtilities.h"
#include "tvImageDataCheck.h"
#include "tvLibraryMessageCapture.h"

#include <iostream>
#include <sstream>

namespace tubevote
{
itk::ImageIOBase::Pointer
ReadImageHeader(const std::string & path)
{
  detail::CheckReadableFile(path);
  detail::CheckMetaImageHeaderText(path);
  itk::ImageIOBase::Pointer io;
  {
    detail::LibraryMessageCapture capture;
    io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::IOFileModeEnum::ReadMode);
    if (!io)
    {
      detail::DescribeUnreadableImage(path);
      throw InputError(path, "not a readable image (unknown format or corrupt header)");
    }
    try
    {
      io->SetFileName(path);
      io->ReadImageInformation();
    }
    catch (const itk::ExceptionObject & e)
    {
      // MetaIO says what is wrong on std::cerr and throws a generic
      // "cannot read"; NrrdIO's biff text is in the exception.
      detail::DescribeUnreadableImage(path);
      const std::string printed = capture.GetFirstMessage();
      throw InputError(path, "cannot read the image header: " +
                               (printed.empty() ? OneLineMessage(e.GetDescription()) : printed));
    }
  }
  if (io->GetComponentType() == itk::IOComponentEnum::UNKNOWNCOMPONENTTYPE || io->GetNumberOfComponents() == 0)
  {
    // MetaIO leaves an unrecognised ElementType unknown instead of failing;
    // every size computed from it would throw later (tvFuzzVolumeReader).
    throw InputError(path, "the header gives no known voxel type (e.g. MET_UCHAR, uint8, float): fix the element type");
  }
  detail::CheckImageGeometry(path, *io);
  detail::CheckImageData(path, *io);
  return io;
}

void
UpdateImageReader(itk::ProcessObject * reader, const std::string & path)
{
  std::string lost;
  std::string other;
  {
    detail::LibraryMessageCapture capture;
    try
    {
      reader->Update();
    }
    catch (const itk::ExceptionObject & e)
    {
      throw InputError(path, "cannot read the image: " + OneLineMessage(e.GetDescription()));
    }
    lost = capture.GetDataLossMessage();
    other = capture.GetText();
  }
  if (!lost.empty())
  {
    throw InputError(path, "cannot read the image: " + lost + " (incomplete data): get the file again");
  }
  std::istringstream in(other);
  for (std::string line; std::getline(in, line);)
  {
    line = OneLineMessage(line);
    if (!line.empty())
    {
      std::cerr << "tubevote: warning: " << path << ": " << line << std::endl;
    }
  }
}
} // namespace tubevote
