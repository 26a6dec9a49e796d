/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSparseFastMarching_h
#define itkSparseFastMarching_h

#include "itkIntTypes.h"
#include "itkMath.h"
#include "itkNumericTraits.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** \brief Unit-speed fast marching over a set of voxels given as a sorted
 * list of raster offsets in a 3D grid (first order, physical spacing).
 *
 * `voxels` holds offsets x + size[0] (y + size[1] z), strictly increasing;
 * `seeds` are positions in that list, where the front starts at time 0.
 * On return arrival[i] is the arrival time (mm) at voxels[i], or
 * SparseFastMarchingUnreached() when no face-connected path from a seed
 * reaches it. The front never leaves the set.
 *
 * This is FastMarchingImageFilter<Image<float,3>, Image<float,3>> with a
 * speed image of 1 on the set and 0 elsewhere and the seeds as trial
 * points, step for step: the same upwind update in double stored as float,
 * the same heap, the same order of the neighbours (including ITK 5.2's
 * second visit of the lower neighbour of a voxel on the grid's upper face).
 * The test checks it against ITK value for value.
 *
 * Hand-written rather than ITK's filter because that filter needs dense
 * speed, level-set and label images over the whole grid: 9 bytes per voxel
 * of the graph's crop, whose set is a thin shell around the centerline
 * (about 1e-3 of the crop). On the hemibrain neuron at a 10-unit grid the
 * crop is 8e9 voxels (72 GB) for a set of a few million; on the 100k-face
 * benchmark allocating and filling the crop was most of the graph step
 * (Documentation/Performance.md, seventh round). Here the cost is about
 * 40 bytes per voxel of the set. Serial, as ITK's, so the times do not
 * depend on threads.
 *
 * \ingroup TubeVoteGraph
 */
inline float
SparseFastMarchingUnreached()
{
  return static_cast<float>(NumericTraits<float>::max() / 2.0);
}

inline void
SparseFastMarching(const std::vector<SizeValueType> & voxels,
                   const SizeValueType                size[3],
                   const double                       spacing[3],
                   const std::vector<std::size_t> &   seeds,
                   std::vector<float> &               arrival)
{
  const std::size_t n = voxels.size();
  if (n >= std::numeric_limits<uint32_t>::max())
  {
    throw std::length_error("SparseFastMarching: more than 2^32 - 2 voxels");
  }
  constexpr uint32_t  None = std::numeric_limits<uint32_t>::max();
  const SizeValueType strides[3] = { 1, size[0], size[0] * size[1] };

  // Face neighbours: neighbour[6 i + 2 k] below voxels[i] along axis k,
  // neighbour[6 i + 2 k + 1] above it, or None. The targets v -/+ stride
  // grow with i, so each is found by a pointer that only moves forward.
  std::vector<uint32_t> neighbour(6 * n, None);
  for (unsigned int k = 0; k < 3; ++k)
  {
    std::size_t below = 0;
    std::size_t above = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const SizeValueType v = voxels[i];
      const SizeValueType c = (v / strides[k]) % size[k];
      if (c > 0)
      {
        const SizeValueType target = v - strides[k];
        while (voxels[below] < target)
        {
          ++below;
        }
        if (voxels[below] == target)
        {
          neighbour[6 * i + 2 * k] = static_cast<uint32_t>(below);
        }
      }
      if (c + 1 < size[k])
      {
        const SizeValueType target = v + strides[k];
        while (above < n && voxels[above] < target)
        {
          ++above;
        }
        if (above < n && voxels[above] == target)
        {
          neighbour[6 * i + 2 * k + 1] = static_cast<uint32_t>(above);
        }
      }
    }
  }

  enum : uint8_t
  {
    Far,
    Alive,
    Trial,
    InitialTrial
  };
  struct Node
  {
    float    value;
    uint32_t index;
  };
  struct Greater
  {
    bool
    operator()(const Node & a, const Node & b) const
    {
      return a.value > b.value;
    }
  };
  const float                                           large = SparseFastMarchingUnreached();
  std::vector<uint8_t>                                  label(n, Far);
  std::priority_queue<Node, std::vector<Node>, Greater> heap;
  arrival.assign(n, large);
  double spaceFactor[3];
  for (unsigned int k = 0; k < 3; ++k)
  {
    spaceFactor[k] = Math::sqr(1.0 / spacing[k]);
  }

  // FastMarchingImageFilter::UpdateValue with speed 1: the upwind solution
  // from the smallest alive neighbour along each axis, axes taken by
  // increasing value.
  auto update = [&](uint32_t i) {
    struct Used
    {
      float        value;
      unsigned int axis;
    };
    Used used[3];
    for (unsigned int k = 0; k < 3; ++k)
    {
      used[k] = { large, k };
      for (unsigned int s = 0; s < 2; ++s)
      {
        const uint32_t j = neighbour[6 * i + 2 * k + s];
        if (j != None && label[j] == Alive && used[k].value > arrival[j])
        {
          used[k].value = arrival[j];
        }
      }
    }
    std::sort(used, used + 3, [](const Used & a, const Used & b) { return a.value < b.value; });
    double solution = static_cast<double>(large);
    double aa = 0.0;
    double bb = 0.0;
    double cc = -1.0;
    for (const Used & u : used)
    {
      const auto value = static_cast<double>(u.value);
      if (!(solution >= value))
      {
        break;
      }
      aa += spaceFactor[u.axis];
      bb += value * spaceFactor[u.axis];
      cc += Math::sqr(value) * spaceFactor[u.axis];
      solution = (std::sqrt(std::max(0.0, Math::sqr(bb) - aa * cc)) + bb) / aa;
    }
    if (solution < static_cast<double>(large))
    {
      arrival[i] = static_cast<float>(solution);
      label[i] = Trial;
      heap.push({ arrival[i], i });
    }
  };
  auto visit = [&](uint32_t j) {
    if (j != None && label[j] != Alive && label[j] != InitialTrial)
    {
      update(j);
    }
  };

  for (const std::size_t s : seeds)
  {
    label[s] = InitialTrial;
    arrival[s] = 0.0f;
    heap.push({ 0.0f, static_cast<uint32_t>(s) });
  }
  while (!heap.empty())
  {
    const Node node = heap.top();
    heap.pop();
    if (node.value != arrival[node.index] || label[node.index] == Alive)
    {
      continue;
    }
    label[node.index] = Alive;
    const uint32_t i = node.index;
    for (unsigned int k = 0; k < 3; ++k)
    {
      visit(neighbour[6 * i + 2 * k]);
      // ITK 5.2 (UpdateNeighbors) visits the lower neighbour again when the
      // voxel lies on the grid's upper face along k: the second update is a
      // no-op apart from a second heap entry, kept for the same heap order.
      const SizeValueType c = (voxels[i] / strides[k]) % size[k];
      visit(c + 1 < size[k] ? neighbour[6 * i + 2 * k + 1] : neighbour[6 * i + 2 * k]);
    }
  }
}
} // namespace TubeVoteDetail
} // namespace itk

#endif
