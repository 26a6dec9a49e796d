/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvForegroundRule_h
#define tvForegroundRule_h

#include "itkImage.h"
#include "itkImageScanlineConstIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkRegionOfInterestImageFilter.h"
#include "tvInputError.h"

#include <algorithm>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <cstdint>

namespace tubevote
{
/** Which voxels of a volume are the object, as `tubevote centerline` reads
 * them: every non-zero voxel (default), one label value (--label), or a
 * threshold (--threshold X --inside below|above, strict). */
struct ForegroundRule
{
  enum class Mode
  {
    NonZero,
    Label,
    Threshold
  };
  Mode   mode{ Mode::NonZero };
  float  label{ 0.0f };
  double threshold{ 0.0 };
  bool   insideBelow{ true };

  bool
  Inside(float v) const
  {
    switch (mode)
    {
      case Mode::Label:
        return v == label;
      case Mode::Threshold:
        return insideBelow ? v < threshold : v > threshold;
      case Mode::NonZero:
      default:
        return v != 0.0f;
    }
  }
};


using VolumeImageType = itk::Image<float, 3>;
using ForegroundMaskImageType = itk::Image<uint8_t, 3>;


/** Smallest index region holding every foreground voxel of the buffered
 * region; an empty region (size 0) when there is none. One parallel pass
 * over the rows (ParallelizeImageRegion), no allocation; the box is a
 * min/max, so it does not depend on the split. Any scalar pixel type
 * (compared as float, as the rule). */
template <typename TImage>
itk::ImageRegion<3>
ForegroundBoundingRegion(const TImage * volume, const ForegroundRule & rule)
{
  const auto    region = volume->GetBufferedRegion();
  itk::Index<3> lo, hi;
  lo.Fill(std::numeric_limits<itk::IndexValueType>::max());
  hi.Fill(std::numeric_limits<itk::IndexValueType>::min());
  std::mutex merge;
  itk::MultiThreaderBase::New()->ParallelizeImageRegion<3>(
    region,
    [&](const itk::ImageRegion<3> & part) {
      itk::Index<3> partLo = lo, partHi = hi;
      for (itk::ImageScanlineConstIterator<TImage> it(volume, part); !it.IsAtEnd(); it.NextLine())
      {
        // The first and last foreground voxels of the row.
        const itk::Index<3> row = it.GetIndex();
        itk::IndexValueType first = 0, last = 0;
        bool                any = false;
        for (itk::IndexValueType x = row[0]; !it.IsAtEndOfLine(); ++it, ++x)
        {
          if (rule.Inside(static_cast<float>(it.Get())))
          {
            first = any ? first : x;
            last = x;
            any = true;
          }
        }
        if (any)
        {
          partLo[0] = std::min(partLo[0], first);
          partHi[0] = std::max(partHi[0], last);
          for (int k = 1; k < 3; ++k)
          {
            partLo[k] = std::min(partLo[k], row[k]);
            partHi[k] = std::max(partHi[k], row[k]);
          }
        }
      }
      std::lock_guard<std::mutex> lock(merge);
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], partLo[k]);
        hi[k] = std::max(hi[k], partHi[k]);
      }
    },
    nullptr);
  itk::ImageRegion<3> box;
  if (lo[0] > hi[0])
  {
    box.SetIndex(region.GetIndex());
    box.SetSize({ { 0, 0, 0 } });
    return box;
  }
  for (int k = 0; k < 3; ++k)
  {
    box.SetIndex(k, lo[k]);
    box.SetSize(k, static_cast<itk::SizeValueType>(hi[k] - lo[k] + 1));
  }
  return box;
}

/** A segmented volume as the pipeline takes it: the input's grid (its
 * geometry only, never allocated) and, as float, the foreground's bounding
 * box plus one voxel (clipped to the image), with its own origin. Outside
 * that box every voxel is background, which is also what the boundary
 * filter assumes outside its input, so the boundary points are the same; a
 * 512^3 uint8 mask costs its 128 MB instead of 128 MB plus a 512 MB float
 * copy whose background nobody reads. */
struct ForegroundBox
{
  VolumeImageType::Pointer grid;
  VolumeImageType::Pointer volume;
};

/** The ForegroundBox of `image` under `rule`. Any scalar pixel type. Throws
 * InputError("<name>: the foreground is empty: ...") when no voxel is
 * inside. */
template <typename TImage>
ForegroundBox
CropToForegroundBox(const TImage * image, const ForegroundRule & rule, const std::string & name)
{
  ForegroundBox result;
  result.grid = VolumeImageType::New();
  result.grid->CopyInformation(image);
  result.grid->SetRegions(image->GetLargestPossibleRegion()); // never allocated
  auto box = ForegroundBoundingRegion(image, rule);
  if (box.GetNumberOfPixels() == 0)
  {
    throw InputError(name, "the foreground is empty: no voxel matches the label or threshold");
  }
  box.PadByRadius(1);
  box.Crop(image->GetLargestPossibleRegion());
  auto roi = itk::RegionOfInterestImageFilter<TImage, VolumeImageType>::New();
  roi->SetInput(image);
  roi->SetRegionOfInterest(box);
  roi->Update();
  result.volume = roi->GetOutput();
  result.volume->DisconnectPipeline();
  return result;
}

/** The foreground (1) of `volume` under `rule` as a mask on the foreground's
 * bounding box plus one voxel of background (also outside the volume's
 * buffer): a 512^3 volume with a small object stays small. One parallel
 * pass. Throws InputError("<name>: the foreground is empty: ...") when no
 * voxel is inside. Any scalar pixel type (compared as float, as the rule):
 * a mask or label map read as uint8 needs no float copy on the way. */
template <typename TImage>
ForegroundMaskImageType::Pointer
MakeForegroundMask(const TImage * volume, const ForegroundRule & rule, const std::string & name)
{
  auto box = ForegroundBoundingRegion(volume, rule);
  if (box.GetNumberOfPixels() == 0)
  {
    throw InputError(name, "the foreground is empty: no voxel matches the label or threshold");
  }
  box.PadByRadius(1);
  auto mask = ForegroundMaskImageType::New();
  mask->CopyInformation(volume);
  mask->SetRegions(box);
  mask->Allocate(true);
  // The padding outside the volume stays 0; inside, one parallel pass.
  auto inside = box;
  inside.Crop(volume->GetBufferedRegion());
  itk::MultiThreaderBase::New()->ParallelizeImageRegion<3>(
    inside,
    [&](const itk::ImageRegion<3> & part) {
      for (itk::ImageScanlineConstIterator<TImage> vit(volume, part); !vit.IsAtEnd(); vit.NextLine())
      {
        uint8_t * out = mask->GetBufferPointer() + mask->ComputeOffset(vit.GetIndex());
        for (; !vit.IsAtEndOfLine(); ++vit, ++out)
        {
          *out = rule.Inside(static_cast<float>(vit.Get())) ? 1 : 0;
        }
      }
    },
    nullptr);
  return mask;
}

/** The distinct non-zero voxel values of a label map, increasing: the labels
 * `--label all` runs one by one. Throws UsageError when a value is not an
 * integer. */
std::vector<int>
FindLabels(const itk::Image<float, 3> * image);
} // namespace tubevote

#endif
