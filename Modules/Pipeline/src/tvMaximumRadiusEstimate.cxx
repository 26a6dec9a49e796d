/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvMaximumRadiusEstimate.h"

#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

namespace tubevote
{
namespace
{
using MaskType = itk::Image<uint8_t, 3>;
constexpr itk::IndexValueType TileEdge = 8; // voxels

/** The contour and the tiles of the mask, as the scan finds them. */
struct ContourScan
{
  std::vector<double>      contour;   // x y z (index times spacing) of each contour voxel
  std::vector<std::size_t> tiles;     // tiles holding foreground voxels, in z, y, x order
};

/** Contour voxels (foreground with a background voxel among its 26
 * neighbours, the contour of SignedMaurerDistanceMapImageFilter; outside the
 * buffer counts as background) and the tiles that hold foreground, one tile
 * slab (TileEdge slices) per work item, concatenated in slab order. */
ContourScan
ScanContour(const MaskType * mask, const std::array<itk::IndexValueType, 3> & tileCount)
{
  const auto           size = mask->GetBufferedRegion().GetSize();
  const auto &         spacing = mask->GetSpacing();
  const uint8_t *      buffer = mask->GetBufferPointer();
  const itk::IndexValueType n[3] = { static_cast<itk::IndexValueType>(size[0]),
                                     static_cast<itk::IndexValueType>(size[1]),
                                     static_cast<itk::IndexValueType>(size[2]) };
  const auto at = [&](itk::IndexValueType x, itk::IndexValueType y, itk::IndexValueType z) -> uint8_t {
    if (x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2])
      return 0;
    return buffer[(z * n[1] + y) * n[0] + x];
  };
  std::vector<ContourScan> slabs(static_cast<std::size_t>(tileCount[2]));
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0,
    static_cast<itk::SizeValueType>(tileCount[2]),
    [&](itk::SizeValueType tz) {
      ContourScan &     slab = slabs[tz];
      std::vector<bool> used(static_cast<std::size_t>(tileCount[0] * tileCount[1]), false);
      const auto        z1 = std::min(n[2], static_cast<itk::IndexValueType>(tz + 1) * TileEdge);
      for (auto z = static_cast<itk::IndexValueType>(tz) * TileEdge; z < z1; ++z)
        for (itk::IndexValueType y = 0; y < n[1]; ++y)
        {
          const uint8_t * row = buffer + (z * n[1] + y) * n[0];
          for (itk::IndexValueType x = 0; x < n[0]; ++x)
          {
            if (row[x] == 0)
              continue;
            used[static_cast<std::size_t>((y / TileEdge) * tileCount[0] + x / TileEdge)] = true;
            bool contour = false;
            for (int dz = -1; dz <= 1 && !contour; ++dz)
              for (int dy = -1; dy <= 1 && !contour; ++dy)
                for (int dx = -1; dx <= 1 && !contour; ++dx)
                  contour = at(x + dx, y + dy, z + dz) == 0;
            if (contour)
            {
              slab.contour.push_back(static_cast<double>(x) * spacing[0]);
              slab.contour.push_back(static_cast<double>(y) * spacing[1]);
              slab.contour.push_back(static_cast<double>(z) * spacing[2]);
            }
          }
        }
      for (std::size_t t = 0; t < used.size(); ++t)
        if (used[t])
          slab.tiles.push_back((static_cast<std::size_t>(tz) * tileCount[1] * tileCount[0]) + t);
    },
    nullptr);
  ContourScan scan;
  for (ContourScan & slab : slabs)
  {
    scan.contour.insert(scan.contour.end(), slab.contour.begin(), slab.contour.end());
    scan.tiles.insert(scan.tiles.end(), slab.tiles.begin(), slab.tiles.end());
    slab = ContourScan();
  }
  return scan;
}

/** Squared distance from q to the nearest contour voxel. */
double
NearestSquared(const itk::TubeVoteDetail::FlatPointKdTree & tree, const double q[3])
{
  std::size_t index = 0;
  double      squared = 0.0;
  tree.knnSearch(q, 1, &index, &squared);
  return squared;
}
} // namespace

double
EstimateMaximumRadius(const itk::Image<uint8_t, 3> * mask)
{
  // The largest distance from a foreground voxel to the nearest contour
  // voxel, without a distance map of the box: a k-d tree over the contour
  // and a branch and bound over 8^3 tiles. A tile's voxels lie within its
  // half diagonal of its centre, so the distance at the centre plus the half
  // diagonal bounds them all; the tiles are evaluated voxel by voxel in
  // decreasing order of that bound until the bound falls to the largest
  // distance found. The result is the exact maximum, for any split.
  const auto   size = mask->GetBufferedRegion().GetSize();
  const auto & spacing = mask->GetSpacing();
  const double voxelPad = std::max({ spacing[0], spacing[1], spacing[2] });
  std::array<itk::IndexValueType, 3> tileCount;
  for (int k = 0; k < 3; ++k)
    tileCount[k] = (static_cast<itk::IndexValueType>(size[k]) + TileEdge - 1) / TileEdge;
  ContourScan scan = ScanContour(mask, tileCount);
  if (scan.contour.empty())
    return 1.2 * voxelPad;
  itk::TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &scan.contour };
  itk::TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  const uint8_t *           buffer = mask->GetBufferPointer();
  const itk::IndexValueType n[3] = { static_cast<itk::IndexValueType>(size[0]),
                                     static_cast<itk::IndexValueType>(size[1]),
                                     static_cast<itk::IndexValueType>(size[2]) };
  const auto tileOrigin = [&](std::size_t t, itk::IndexValueType origin[3]) {
    origin[0] = static_cast<itk::IndexValueType>(t % static_cast<std::size_t>(tileCount[0])) * TileEdge;
    origin[1] = static_cast<itk::IndexValueType>((t / static_cast<std::size_t>(tileCount[0])) %
                                                 static_cast<std::size_t>(tileCount[1])) * TileEdge;
    origin[2] = static_cast<itk::IndexValueType>(t / static_cast<std::size_t>(tileCount[0] * tileCount[1])) * TileEdge;
  };
  // The bound of every tile.
  std::vector<double> bound(scan.tiles.size());
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0,
    scan.tiles.size(),
    [&](itk::SizeValueType i) {
      itk::IndexValueType origin[3];
      tileOrigin(scan.tiles[i], origin);
      double centre[3], halfDiagonal = 0.0;
      for (int k = 0; k < 3; ++k)
      {
        const auto   last = std::min(n[k], origin[k] + TileEdge) - 1;
        const double half = 0.5 * static_cast<double>(last - origin[k]) * spacing[k];
        centre[k] = static_cast<double>(origin[k]) * spacing[k] + half;
        halfDiagonal += half * half;
      }
      bound[i] = std::sqrt(NearestSquared(tree, centre)) + std::sqrt(halfDiagonal);
    },
    nullptr);
  std::vector<std::size_t> order(scan.tiles.size());
  std::iota(order.begin(), order.end(), std::size_t{ 0 });
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return bound[a] > bound[b] || (bound[a] == bound[b] && a < b);
  });
  // Batches of tiles in bound order; the maximum does not depend on the
  // batch size, only how many tiles are evaluated does.
  constexpr std::size_t Batch = 64;
  double                largestSquared = 0.0;
  std::vector<double>   tileLargest(Batch);
  for (std::size_t first = 0; first < order.size(); first += Batch)
  {
    const double b = bound[order[first]];
    if (b * b <= largestSquared)
      break;
    const std::size_t count = std::min(Batch, order.size() - first);
    itk::MultiThreaderBase::New()->ParallelizeArray(
      0,
      count,
      [&](itk::SizeValueType j) {
        itk::IndexValueType origin[3];
        tileOrigin(scan.tiles[order[first + j]], origin);
        double largest = 0.0;
        for (auto z = origin[2]; z < std::min(n[2], origin[2] + TileEdge); ++z)
          for (auto y = origin[1]; y < std::min(n[1], origin[1] + TileEdge); ++y)
            for (auto x = origin[0]; x < std::min(n[0], origin[0] + TileEdge); ++x)
            {
              if (buffer[(z * n[1] + y) * n[0] + x] == 0)
                continue;
              const double q[3] = { static_cast<double>(x) * spacing[0], static_cast<double>(y) * spacing[1],
                                    static_cast<double>(z) * spacing[2] };
              largest = std::max(largest, NearestSquared(tree, q));
            }
        tileLargest[j] = largest;
      },
      nullptr);
    for (std::size_t j = 0; j < count; ++j)
      largestSquared = std::max(largestSquared, tileLargest[j]);
  }
  // As the distance map stored it: a float squared distance.
  const double largest = std::sqrt(static_cast<double>(static_cast<float>(largestSquared)));
  return 1.2 * (largest + voxelPad);
}
} // namespace tubevote
