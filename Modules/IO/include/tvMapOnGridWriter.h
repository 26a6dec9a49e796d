/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  Writing a map of a run on the grid of its input, the other half of
 *  the volume crop.
 *
 *  A volume's maps (accumulation, confidence, radius, branch labels) are
 *  computed on its ForegroundBox (CropToForegroundBox, tvForegroundRule.h),
 *  a crop of the input grid, and are written on the whole input grid, zero
 *  outside the box, so that they overlay the input. A NRRD is written
 *  straight from the box (WriteNrrdOnGrid); any other format ITK writes goes
 *  through a zero image of the whole grid (PasteIntoGrid) and
 *  WriteImageFile. The CLI and the Python binding call these.
 *=========================================================================*/
#ifndef tvMapOnGridWriter_h
#define tvMapOnGridWriter_h

#include "itkImage.h"
#include "itkImageAlgorithm.h"
#include "tvImageIO.h"
#include "tvNrrdOnGridWriter.h"

#include <string>
#include <vector>

namespace tubevote
{
/** Copies `crop`, a crop of `grid` (same spacing and direction, origin on a
 * grid voxel), into a new zero image of the whole of `grid` (its largest
 * possible region and geometry). */
template <typename TImage>
typename TImage::Pointer
PasteIntoGrid(const TImage * crop, const itk::ImageBase<3> * grid)
{
  auto full = TImage::New();
  full->CopyInformation(grid);
  full->SetRegions(grid->GetLargestPossibleRegion());
  full->Allocate(true);
  typename TImage::IndexType start;
  grid->TransformPhysicalPointToIndex(crop->GetOrigin(), start);
  typename TImage::RegionType target(start, crop->GetLargestPossibleRegion().GetSize());
  itk::ImageAlgorithm::Copy(crop, full.GetPointer(), crop->GetLargestPossibleRegion(), target);
  return full;
}

/** Writes `map` to `path` on `grid`:
 * - grid: the input grid the map is a crop of (a volume's), or nullptr for
 *   the map's own grid (meshes and point clouds);
 * - path: .nrrd (gzip, WriteNrrdOnGrid) or any other format ITK writes
 *   (WriteImageFile; with a grid, of PasteIntoGrid's image);
 * - nonzero: as WriteNrrdOnGrid's, where the map can be nonzero if known
 *   (the voted region); NRRD only, the file is the same without it;
 * - runId: NRRD only, the key "tubevote_run_id" when not empty.
 * Throws InputError (one line) when the file cannot be written. */
template <typename TPixel>
void
WriteMapOnGrid(const itk::Image<TPixel, 3> * map,
               const itk::ImageBase<3> *     grid,
               const std::string &           path,
               const itk::ImageRegion<3> *   nonzero = nullptr,
               const std::string &           runId = std::string())
{
  using ImageType = itk::Image<TPixel, 3>;
  if (IsNrrdPath(path))
  {
    WriteNrrdOnGrid(map, grid ? grid : map, path, nonzero, runId);
    return;
  }
  typename ImageType::Pointer full;
  if (grid)
  {
    full = PasteIntoGrid<ImageType>(map, grid);
  }
  else
  {
    // A view of the pixels without the map's pipeline (the writer would
    // otherwise update it).
    full = ImageType::New();
    full->Graft(map);
  }
  WriteImageFile(full.GetPointer(), path);
}

/** The bytes WriteMapOnGrid allocates at once for maps on `grid` written to
 * `paths` (empty ones skipped, written one after the other): one zero image
 * of the whole grid, counted at 4 bytes a voxel (a float map), when any path
 * is not NRRD; 0 otherwise, or without a grid. For
 * PipelineParameters::extraPeakBytes. */
inline double
MapOnGridPeakBytes(const itk::ImageBase<3> * grid, const std::vector<std::string> & paths)
{
  bool pasted = false;
  for (const auto & path : paths)
  {
    pasted = pasted || (!path.empty() && !IsNrrdPath(path));
  }
  return pasted && grid ? 4.0 * static_cast<double>(grid->GetLargestPossibleRegion().GetNumberOfPixels()) : 0.0;
}
} // namespace tubevote

#endif
