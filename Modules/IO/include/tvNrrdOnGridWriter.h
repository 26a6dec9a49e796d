/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvNrrdOnGridWriter_h
#define tvNrrdOnGridWriter_h

#include "itkImage.h"

#include <array>
#include <cstdint>
#include <string>
#include <type_traits>

namespace tubevote
{
/** Geometry and pixels of a gzip NRRD written by WriteNrrdOnGrid(): the
 * full grid (size, spacing, origin, direction, as in itk::ImageBase) and the
 * box of it that holds data (start and size in grid indices), zero outside.
 * Pixels: the box, x fastest, BytesPerPixel each, little-endian; rows
 * BoxPitch[0] bytes apart and slices BoxPitch[1] bytes apart (0: packed). */
struct NrrdOnGrid
{
  std::array<std::size_t, 3>           GridSize{};
  std::array<double, 3>                Spacing{ { 1.0, 1.0, 1.0 } };
  std::array<double, 3>                Origin{};
  std::array<std::array<double, 3>, 3> Direction{ { { { 1.0, 0.0, 0.0 } }, { { 0.0, 1.0, 0.0 } }, { { 0.0, 0.0, 1.0 } } } };
  std::array<std::size_t, 3>           BoxStart{};
  std::array<std::size_t, 3>           BoxSize{};
  std::array<double, 3>                BoxSpacing{ { 1.0, 1.0, 1.0 } }; // must equal Spacing
  const void *                         BoxPixels{ nullptr };
  std::array<std::size_t, 2>           BoxPitch{}; // bytes between rows, between slices; 0: packed
  std::size_t                          BytesPerPixel{ 0 };
  std::string                          TypeName; // NRRD "type:", e.g. "float"
  std::string                          RunId;    // the key/value "tubevote_run_id:=" when not empty
};

/** Writes \a image to \a path as the gzip NRRD file ITK's NrrdImageIO would
 * write (the same header fields; itk::ImageFileReader reads it back), in the
 * physical space "left-posterior-superior". Throws InputError (one line) if
 * the box does not fit in the grid or the file cannot be written.
 *
 * Hand-written rather than itk::ImageFileWriter for two reasons:
 * - NrrdImageIO cannot stream: a map computed on a crop of a large volume
 *   would first be pasted into a zero image of the whole input grid. For a
 *   512^3 float map that is 512 MB of fresh memory, and faulting it in
 *   costs about 1 s on the machines we measure on. Here the zeros around
 *   the box are never in memory: a zero run is written as copies of one
 *   compressed block of zeros.
 * - zlib is single-threaded. The box's part of each z slice is compressed
 *   as an independent deflate segment ended by a sync flush (the technique
 *   of pigz), on the threads of itk::MultiThreaderBase, and the segments
 *   are concatenated in order; the CRC-32 is combined with crc32_combine.
 *   The bytes do not depend on the number of threads.
 * The box is first shrunk to the bounding box of its nonzero pixels (one
 * parallel pass), so that the zeros around the data are written as copies
 * too: a mesh's maps span the points' box plus twice the ray length, and
 * their votes lie near the centerline (100k-face tree: the three maps took
 * 0.11 s of a 0.57 s run to compress). */
void
WriteNrrdOnGrid(const NrrdOnGrid & nrrd, const std::string & path);

/** True if \a path ends in ".nrrd" (any case): the files WriteNrrdOnGrid()
 * writes. A detached ".nhdr" header is not one of them. */
bool
IsNrrdPath(const std::string & path);

/** NRRD type name of an ITK scalar pixel type ("unsigned int", ...). */
template <typename TPixel>
constexpr const char *
NrrdTypeName()
{
  static_assert(std::is_arithmetic<TPixel>::value, "NRRD maps are scalar images");
  if constexpr (std::is_floating_point<TPixel>::value)
  {
    return sizeof(TPixel) == 4 ? "float" : "double";
  }
  else if constexpr (std::is_signed<TPixel>::value)
  {
    return sizeof(TPixel) == 1 ? "signed char" : sizeof(TPixel) == 2 ? "short" : sizeof(TPixel) == 4 ? "int" : "long long";
  }
  else
  {
    return sizeof(TPixel) == 1   ? "unsigned char"
           : sizeof(TPixel) == 2 ? "unsigned short"
           : sizeof(TPixel) == 4 ? "unsigned int"
                                 : "unsigned long long";
  }
}

/** Writes \a box, a 3D scalar image lying on \a grid (same spacing and
 * direction, origin on a grid voxel: a crop of it, or the grid itself), as
 * a gzip NRRD of the whole grid, zero outside the box.
 *
 * \a nonzero, when given and not empty: a region of \a box (its index
 * space) outside which every pixel is zero, e.g. the voted region of
 * itk::AccumulationConfidenceImageFilter. Only that part of the buffer is
 * read, which for a sparse map of lazily mapped pages saves faulting in the
 * zero pages elsewhere; the file is the same. \a runId, when not empty,
 * is written as the key/value pair "tubevote_run_id" (tvRunRecord.h). */
template <typename TPixel>
void
WriteNrrdOnGrid(const itk::Image<TPixel, 3> * box,
                const itk::ImageBase<3> *     grid,
                const std::string &           path,
                const itk::ImageRegion<3> *   nonzero = nullptr,
                const std::string &           runId = std::string())
{
  NrrdOnGrid nrrd;
  itk::Index<3> start;
  grid->TransformPhysicalPointToIndex(box->GetOrigin(), start);
  const auto &        gridRegion = grid->GetLargestPossibleRegion();
  const auto &        buffered = box->GetBufferedRegion();
  itk::ImageRegion<3> boxRegion = buffered;
  if (nonzero != nullptr && nonzero->GetNumberOfPixels() > 0)
  {
    boxRegion = *nonzero;
    if (!boxRegion.Crop(buffered))
    {
      boxRegion = buffered; // outside the buffer: no hint
    }
  }
  for (unsigned int i = 0; i < 3; ++i)
  {
    nrrd.GridSize[i] = gridRegion.GetSize(i);
    nrrd.Spacing[i] = grid->GetSpacing()[i];
    nrrd.Origin[i] = grid->GetOrigin()[i];
    for (unsigned int j = 0; j < 3; ++j)
    {
      nrrd.Direction[i][j] = grid->GetDirection()(i, j);
    }
    // The origin is the physical point of index 0 of either image. A box
    // outside the grid becomes a huge start and fails the writer's check.
    const auto offset = start[i] + boxRegion.GetIndex(i) - gridRegion.GetIndex(i);
    nrrd.BoxStart[i] = static_cast<std::size_t>(offset);
    nrrd.BoxSpacing[i] = box->GetSpacing()[i];
    nrrd.BoxSize[i] = boxRegion.GetSize(i);
  }
  const std::size_t rowPitch = buffered.GetSize(0) * sizeof(TPixel);
  const std::size_t slicePitch = rowPitch * buffered.GetSize(1);
  nrrd.BoxPixels = reinterpret_cast<const unsigned char *>(box->GetBufferPointer()) +
                   static_cast<std::size_t>(boxRegion.GetIndex(2) - buffered.GetIndex(2)) * slicePitch +
                   static_cast<std::size_t>(boxRegion.GetIndex(1) - buffered.GetIndex(1)) * rowPitch +
                   static_cast<std::size_t>(boxRegion.GetIndex(0) - buffered.GetIndex(0)) * sizeof(TPixel);
  nrrd.BoxPitch = { { rowPitch, slicePitch } };
  nrrd.BytesPerPixel = sizeof(TPixel);
  nrrd.TypeName = NrrdTypeName<TPixel>();
  nrrd.RunId = runId;
  WriteNrrdOnGrid(nrrd, path);
}
} // namespace tubevote

#endif
