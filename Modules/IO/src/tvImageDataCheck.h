/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvImageDataCheck_h
#define tvImageDataCheck_h

// Private to TubeVoteIO (not installed): the checks of an image file's
// header against its data, behind ReadImageHeader (tvImageIO.h).

#include "itkImageIOBase.h"

#include <string>

namespace tubevote
{
namespace detail
{
/** Throws InputError unless the spacing of every axis is finite and
 * non-zero (a negative one is folded into the direction by
 * itk::ImageFileReader), the direction is finite and not singular, and the
 * origin finite and within 1e9 mm. */
void
CheckImageGeometry(const std::string & path, const itk::ImageIOBase & io);

/** Throws InputError unless the image data of `path` is all there: the
 * header's byte count (overflow-checked) against the data file's size for
 * raw data, the inflated length of gzip / zlib data (read once, through a
 * small buffer), and no stream error. MetaImage, NIfTI and NRRD, with
 * attached or detached data; other formats, multi-file data (lists,
 * patterns), text and bzip2 encodings are left to their ITK reader. */
void
CheckImageData(const std::string & path, const itk::ImageIOBase & io);
/** For a MetaImage file (.mha, .mhd), before MetaIO reads it: throws
 * InputError when a header line's key (the text before '=' or ':') is 255
 * characters or longer, which ITK 5.2's MetaIO copies into a 255-byte field
 * unchecked (a buffer overflow found by tvFuzzVolumeReader), or when no
 * ElementDataFile line ends the header within its first MiB. Other files:
 * nothing. */
void
CheckMetaImageHeaderText(const std::string & path);

/** For a file that ITK cannot read (no ImageIO, or a header it refuses):
 * throws InputError with the cause when it can be named, a cut or damaged
 * gzip stream, a MetaImage number field holding nan, inf or no number,
 * a missing NRRD data file; returns otherwise. */
void
DescribeUnreadableImage(const std::string & path);
} // namespace detail
} // namespace tubevote

#endif
