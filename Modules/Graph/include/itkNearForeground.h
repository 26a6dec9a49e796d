/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkNearForeground_h
#define itkNearForeground_h

#include "itkImage.h"

#include <algorithm>
#include <cmath>

namespace itk
{
namespace TubeVoteDetail
{
/** True if the voxel of physical point `p` or one of its 26 neighbours is
 * non-zero in `mask`: within about one voxel of the foreground, so that a
 * 1-voxel tube's axis point that falls just outside a noisy boundary still
 * counts. Used by CenterlineGraphJunctionPlacementFilter (where a junction
 * may move) and CenterlineGraphGapBridgingFilter (where a bridge may run). */
inline bool
NearForeground(const Image<unsigned char, 3> * mask, const Point<double, 3> & p)
{
  Image<unsigned char, 3>::IndexType centre;
  mask->TransformPhysicalPointToIndex(p, centre);
  const auto & region = mask->GetBufferedRegion();
  for (int dz = -1; dz <= 1; ++dz)
  {
    for (int dy = -1; dy <= 1; ++dy)
    {
      for (int dx = -1; dx <= 1; ++dx)
      {
        Image<unsigned char, 3>::IndexType index = centre;
        index[0] += dx;
        index[1] += dy;
        index[2] += dz;
        if (region.IsInside(index) && mask->GetPixel(index) != 0)
        {
          return true;
        }
      }
    }
  }
  return false;
}

/** True if every point of the segment [a, b], sampled every half of the
 * mask's smallest spacing, is NearForeground: the segment crosses no more
 * than about two voxels of background. */
inline bool
SegmentNearForeground(const Image<unsigned char, 3> * mask, const Point<double, 3> & a, const Point<double, 3> & b)
{
  const auto & spacing = mask->GetSpacing();
  const double step = 0.5 * std::min({ spacing[0], spacing[1], spacing[2] });
  const double length = a.EuclideanDistanceTo(b);
  const auto   samples = static_cast<long>(std::ceil(length / step));
  for (long k = 0; k <= samples; ++k)
  {
    const double     t = samples > 0 ? static_cast<double>(k) / static_cast<double>(samples) : 0.0;
    Point<double, 3> p;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = a[d] + t * (b[d] - a[d]);
    }
    if (!NearForeground(mask, p))
    {
      return false;
    }
  }
  return true;
}
} // namespace TubeVoteDetail
} // namespace itk

#endif
