/*=========================================================================
 *  TubeVote command line: the foreground of a segmented volume, and the
 *  branch label map (`tubevote centerline --labelmap-out FILE`).
 *=========================================================================*/
#ifndef tvBranchLabelMap_h
#define tvBranchLabelMap_h

#include "itkCenterlineGraph.h"
#include "itkImage.h"
#include "itkImageScanlineConstIterator.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <limits>
#include <mutex>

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

struct CenterlineOptions;
/** The rule of --label / --threshold / --inside (--label must be a number). */
ForegroundRule
ForegroundRuleFromOptions(const CenterlineOptions & options);

using VolumeImageType = itk::Image<float, 3>;
using BranchLabelImageType = itk::Image<uint16_t, 3>;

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

/** \brief The branch label map: an image on the volume's grid (same size,
 * spacing, origin, direction) where each foreground voxel holds 1 + the id of
 * the branch it belongs to (ids in CenterlineGraph::GetBranches() order, as in
 * centerline.json "branches"), and 0 elsewhere.
 *
 * "Belongs to": each branch is its polyline of graph vertices, a chain of
 * segments whose radius goes linearly from one vertex radius to the next. A
 * voxel centre p goes to the segment minimising d(p) - r(t), its distance to
 * the segment minus the interpolated radius there (its distance to that
 * segment's canal surface, so at a junction a voxel of a thick trunk stays
 * with the trunk), among the segments with d(p) <= reachFactor x r(t) + one
 * voxel diagonal. Foreground voxels out of reach of every branch (e.g. parts
 * the graph missed) stay 0. Work: every segment visits the voxels of its
 * reach box only.
 *
 * \param unlabelled when given, receives the number of foreground voxels left 0.
 * Throws std::length_error over 65535 branches. */
BranchLabelImageType::Pointer
MakeBranchLabelMap(const VolumeImageType *      volume,
                   const ForegroundRule &       rule,
                   const itk::CenterlineGraph & graph,
                   double                       reachFactor = 2.0,
                   std::size_t *                unlabelled = nullptr);
} // namespace tubevote

#endif
