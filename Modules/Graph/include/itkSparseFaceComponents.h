/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSparseFaceComponents_h
#define itkSparseFaceComponents_h

#include "itkDisjointSets.h"
#include "itkIntTypes.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** \brief Face-connected components of a set of voxels given as a sorted
 * list of raster offsets in a 3D grid.
 *
 * `voxels` holds offsets x + size[0] (y + size[1] z), strictly increasing;
 * `inSet(i)` says whether voxels[i] belongs to the set (so one list serves
 * several subsets). On return labels[i] is the component of voxels[i], 1..N
 * in the raster order of each component's first voxel (the numbering of
 * ConnectedComponentImageFilter), or 0 outside the set. Returns N.
 *
 * Hand-written rather than ConnectedComponentImageFilter: the sets of the
 * graph extraction are thin shells around the centerline (thousands of
 * voxels in a crop of millions), and the ITK filter scans, allocates and
 * labels the whole crop; it ran three times per extraction, about half of
 * the step on the 100k-face benchmark (Documentation/Performance.md, sixth
 * round). Here the cost is the set's size times a binary search. Serial,
 * so the labels do not depend on threads.
 *
 * \ingroup TubeVoteGraph
 */
template <typename TInSet>
uint32_t
SparseFaceComponents(const std::vector<SizeValueType> & voxels,
                     const SizeValueType                size[3],
                     TInSet &&                          inSet,
                     std::vector<uint32_t> &            labels)
{
  const std::size_t   n = voxels.size();
  const SizeValueType strides[3] = { 1, size[0], size[0] * size[1] };
  DisjointSets<std::size_t> sets(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!inSet(i))
    {
      continue;
    }
    const SizeValueType v = voxels[i];
    const SizeValueType index[3] = { v % size[0], (v / size[0]) % size[1], v / strides[2] };
    // The backward face neighbours, earlier in the list: x - 1 is the
    // previous entry when present, y - 1 and z - 1 are searched.
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (index[k] == 0)
      {
        continue;
      }
      const SizeValueType target = v - strides[k];
      std::size_t         j = n;
      if (k == 0)
      {
        j = (i > 0 && voxels[i - 1] == target) ? i - 1 : n;
      }
      else
      {
        const auto it = std::lower_bound(voxels.begin(), voxels.begin() + static_cast<std::ptrdiff_t>(i), target);
        j = (it != voxels.begin() + static_cast<std::ptrdiff_t>(i) && *it == target)
              ? static_cast<std::size_t>(it - voxels.begin())
              : n;
      }
      if (j < n && inSet(j))
      {
        sets.Union(i, j);
      }
    }
  }
  // The root of a set is its smallest index (DisjointSets), i.e. its first
  // voxel in raster order: numbering the roots as they come gives labels in
  // the order of the components' first voxels.
  labels.assign(n, 0);
  uint32_t count = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!inSet(i))
    {
      continue;
    }
    const std::size_t root = sets.Find(i);
    labels[i] = root == i ? ++count : labels[root];
  }
  return count;
}
} // namespace TubeVoteDetail
} // namespace itk

#endif
