/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkNanoflannPointAdaptor_h
#define itkNanoflannPointAdaptor_h

#include <nanoflann.hpp>

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** \brief nanoflann dataset adaptor over a flat array of 3D points
 * (x0 y0 z0 x1 y1 z1 ...), in physical space (mm), doubles.
 *
 * The adaptor only references the array, which must outlive the tree.
 * Used by MeshToOrientedPointsFilter, PointCloudNormalEstimationFilter and
 * CenterlineGraphRayRefinementFilter for fixed-radius and
 * k-nearest-neighbour queries.
 *
 * \ingroup TubeVoteCore
 */
struct FlatPointArrayAdaptor
{
  const std::vector<double> * m_Coordinates{ nullptr };

  std::size_t
  kdtree_get_point_count() const
  {
    return m_Coordinates->size() / 3;
  }

  double
  kdtree_get_pt(const std::size_t idx, const std::size_t dim) const
  {
    return (*m_Coordinates)[3 * idx + dim];
  }

  template <class TBoundingBox>
  bool
  kdtree_get_bbox(TBoundingBox &) const
  {
    return false;
  }
};

/** KD-tree over FlatPointArrayAdaptor: squared Euclidean metric, 3D. */
using FlatPointKdTree =
  nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, FlatPointArrayAdaptor>,
                                      FlatPointArrayAdaptor,
                                      3,
                                      std::size_t>;

/** Sort a nanoflann result list by point index, so that sums over the
 * neighbours do not depend on the order in which the tree returns them. */
inline void
SortByIndex(std::vector<std::pair<std::size_t, double>> & matches)
{
  std::sort(matches.begin(), matches.end(), [](const std::pair<std::size_t, double> & a,
                                                const std::pair<std::size_t, double> & b) { return a.first < b.first; });
}

} // namespace TubeVoteDetail
} // namespace itk

#endif
