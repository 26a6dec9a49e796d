/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCellNeighbourhood_h
#define itkCellNeighbourhood_h

#include "itkIntTypes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** \brief Fixed-radius neighbours of points, bucketed in cubic cells of the
 * radius' size (physical space).
 *
 * The points are kept in cell order (by cell, then by id): their "rank".
 * A query visits the 3^D cells around the point's own in a fixed order, and
 * each cell is a contiguous run of ranks, so the results come in a fixed
 * order whatever the threads, and callers that keep their per-point data in
 * rank order (GetPointAtRank) scan contiguous memory.
 *
 * Hand-written rather than nanoflann's radiusSearch: the queries here are
 * all the points themselves, at one radius of about two point spacings, on
 * a surface of even density. Walked in rank order, the neighbour cells are
 * looked up once per cell, and the scans hit the cache; on the 100k-face
 * benchmark the normal smoothing step took about half the time it took with
 * the k-d tree (Documentation/Performance.md, sixth round). The neighbour
 * cells are searched among the occupied cells only (a few thousand, which
 * stay in cache), and SumNeighbours adds without a branch per candidate:
 * together they halved it again (eighth round).
 *
 * Used by NormalOrientationVoteFilter (the consensus) and
 * OrientedPointSetNormalSmoothingFilter / MeshToOrientedPointsFilter (the
 * normal smoothing).
 *
 * \ingroup TubeVoteCore
 */
template <unsigned int VDimension>
class CellNeighbourhood
{
public:
  static_assert(VDimension >= 1 && VDimension <= 3, "CellNeighbourhood handles 1 to 3 dimensions.");
  using RangeType = std::pair<SizeValueType, SizeValueType>;
  /** A cell and its two neighbours along x are one run of ranks, so a point
   * has 3^(D-1) ranges to scan. */
  static constexpr unsigned int NumberOfRanges = VDimension == 1 ? 1 : (VDimension == 2 ? 3 : 9);
  using RangesType = std::array<RangeType, NumberOfRanges>;

  /** n points; coordinate(i, k) gives coordinate k of point i (mm), finite.
   * The radius must be positive and finite. Neighbours lie within the
   * closed ball of the radius, or the open one when `closed` is false. */
  template <typename TCoordinate>
  CellNeighbourhood(SizeValueType n, double radius, TCoordinate && coordinate, bool closed = true)
    : m_SquaredRadius(radius * radius)
    , m_Closed(closed)
  {
    // Cells of the radius' size, or larger when the extent would need more
    // than 2^21 - 4 of them along an axis (the key packs 21 bits per axis,
    // with a free cell at each end, so that the neighbours of a border cell
    // never wrap around). Larger cells only mean more candidates.
    double lo[VDimension];
    double hi[VDimension];
    for (unsigned int k = 0; k < VDimension; ++k)
    {
      lo[k] = std::numeric_limits<double>::infinity();
      hi[k] = -std::numeric_limits<double>::infinity();
    }
    for (SizeValueType i = 0; i < n; ++i)
    {
      for (unsigned int k = 0; k < VDimension; ++k)
      {
        const double c = static_cast<double>(coordinate(i, k));
        lo[k] = std::min(lo[k], c);
        hi[k] = std::max(hi[k], c);
      }
    }
    constexpr double maximumCells = static_cast<double>((std::uint64_t{ 1 } << BitsPerAxis) - 4);
    double           cell = radius;
    for (unsigned int k = 0; k < VDimension && n > 0; ++k)
    {
      cell = std::max(cell, (hi[k] - lo[k]) / maximumCells);
    }
    std::vector<std::pair<std::uint64_t, SizeValueType>> keyed(n);
    for (SizeValueType i = 0; i < n; ++i)
    {
      std::uint64_t key = 0;
      for (unsigned int k = 0; k < VDimension; ++k)
      {
        const double c = std::floor((static_cast<double>(coordinate(i, k)) - lo[k]) / cell);
        const auto   field = static_cast<std::uint64_t>(std::min(maximumCells, std::max(0.0, c))) + 1;
        key |= field << (BitsPerAxis * k);
      }
      keyed[i] = { key, i };
    }
    std::sort(keyed.begin(), keyed.end());
    m_Order.resize(n);
    m_SortedKeys.resize(n);
    m_SortedCoordinates.resize(n * VDimension);
    m_CellKeys.clear();
    m_CellStarts.clear();
    for (SizeValueType r = 0; r < n; ++r)
    {
      m_SortedKeys[r] = keyed[r].first;
      m_Order[r] = keyed[r].second;
      if (r == 0 || keyed[r].first != keyed[r - 1].first)
      {
        m_CellKeys.push_back(keyed[r].first);
        m_CellStarts.push_back(r);
      }
      for (unsigned int k = 0; k < VDimension; ++k)
      {
        m_SortedCoordinates[r * VDimension + k] = static_cast<double>(coordinate(m_Order[r], k));
      }
    }
    m_CellStarts.push_back(n);
  }

  SizeValueType
  GetNumberOfPoints() const
  {
    return m_Order.size();
  }

  /** The id of the point at position `rank` of the cell order. */
  SizeValueType
  GetPointAtRank(SizeValueType rank) const
  {
    return m_Order[rank];
  }

  /** Whether the points at two ranks fall in the same cell. */
  bool
  SameCell(SizeValueType rankA, SizeValueType rankB) const
  {
    return m_SortedKeys[rankA] == m_SortedKeys[rankB];
  }

  /** The 3^D cells around the cell of the point at `rank`, as ranges of
   * ranks in a fixed order (x fastest, then y, then z). Points of one cell
   * share them: a walk in rank order looks them up once per cell
   * (SameCell). */
  void
  NeighbourCells(SizeValueType rank, RangesType & ranges) const
  {
    const std::uint64_t key = m_SortedKeys[rank];
    constexpr std::uint64_t xOne = 1;
    // Searched among the occupied cells (a few per cent of the points on a
    // surface, so the searches stay in cache), each run from where the
    // previous one started: the runs come in increasing key order.
    auto from = m_CellKeys.begin();
    for (unsigned int c = 0; c < NumberOfRanges; ++c)
    {
      // The other axes' offsets of this run: each of y and z in -1, 0, 1.
      std::uint64_t shifted = key;
      unsigned int  code = c;
      for (unsigned int k = 1; k < VDimension; ++k, code /= 3)
      {
        const std::uint64_t unit = std::uint64_t{ 1 } << (BitsPerAxis * k);
        shifted = code % 3 == 0 ? shifted - unit : (code % 3 == 2 ? shifted + unit : shifted);
      }
      const auto first = std::lower_bound(from, m_CellKeys.end(), shifted - xOne);
      auto       last = first;
      while (last != m_CellKeys.end() && *last <= shifted + xOne)
      {
        ++last;
      }
      from = first;
      ranges[c] = RangeType(m_CellStarts[static_cast<std::size_t>(first - m_CellKeys.begin())],
                            m_CellStarts[static_cast<std::size_t>(last - m_CellKeys.begin())]);
    }
  }

  /** The mean number of candidates that a query scans (the points of the
   * 3^D cells around its own), over all the points: SumNeighbours' cost
   * per point. It grows with the density of the points per radius. */
  double
  MeanCandidates() const
  {
    double     total = 0.0;
    RangesType ranges;
    for (std::size_t c = 0; c + 1 < m_CellStarts.size(); ++c)
    {
      this->NeighbourCells(m_CellStarts[c], ranges);
      double candidates = 0.0;
      for (const RangeType & range : ranges)
      {
        candidates += static_cast<double>(range.second - range.first);
      }
      total += candidates * static_cast<double>(m_CellStarts[c + 1] - m_CellStarts[c]);
    }
    return m_Order.empty() ? 0.0 : total / static_cast<double>(m_Order.size());
  }

  /** Most candidates a query scans on average before the sums sample them
   * (SampleStride). The surfaces of our validation data scan 80-370 per
   * point; a mesh of 1.77 M faces on a 0.565 mm grid about 900-1,200, since
   * the radii are in mm and the points per radius grow with the density. */
  static constexpr double MaximumMeanCandidates = 512.0;

  /** The stride of SumNeighbours that keeps a query's scan within
   * MaximumMeanCandidates on average: ceil(MeanCandidates() / it), 1 (every
   * point) on meshes up to a few hundred points per neighbourhood. This
   * bounds the cost per point, so that the sums take time linear in the
   * number of points at any density. */
  SizeValueType
  SampleStride() const
  {
    return std::max<SizeValueType>(1, static_cast<SizeValueType>(std::ceil(MeanCandidates() / MaximumMeanCandidates)));
  }

  /** Calls visit(s) for the rank s of every point (itself included) within
   * the radius (closed or open ball) of the point at `rank`, among `ranges` (its NeighbourCells),
   * in their fixed order. */
  template <typename TVisitor>
  void
  ForEachNeighbour(SizeValueType rank, const RangesType & ranges, TVisitor && visit) const
  {
    this->ForEachCandidate(rank, ranges, [&](SizeValueType s, double d2) {
      if (d2 < m_SquaredRadius || (m_Closed && d2 == m_SquaredRadius))
      {
        visit(s);
      }
    });
  }

  /** Adds to sum[c], for every point within the radius (itself included)
   * of the point at `rank`, among `ranges` (its NeighbourCells),
   * payload[C s + c] for its rank s: the payload is per rank, C finite
   * values each. The same sums as ForEachNeighbour with an adding visitor,
   * in the same order, but without a branch per candidate: about a third of
   * the candidates are inside (37 of 110 on the 100k-face benchmark), so a
   * branch would often be mispredicted; an outside candidate adds 0. */
  /** With `stride` s > 1, only the points whose rank is a multiple of s
   * add, s times their payload: the same sample of the points for every
   * query (ranks are in cell order, by id within a cell), an estimate of
   * the full sum at 1/s of its cost (SampleStride). The query point adds
   * its own payload once when it is not in the sample, so that a point of
   * a sparse part of the surface is never left with an empty sum. */
  template <unsigned int C>
  void
  SumNeighbours(SizeValueType rank, const RangesType & ranges, const double * payload, double (&sum)[C],
                SizeValueType stride = 1) const
  {
    if (stride > 1)
    {
      double sampled[C] = {};
      if (m_Closed)
        this->SumNeighboursWithin<C, true>(rank, ranges, payload, sampled, stride);
      else
        this->SumNeighboursWithin<C, false>(rank, ranges, payload, sampled, stride);
      const bool own = rank % stride != 0;
      for (unsigned int c = 0; c < C; ++c)
      {
        sum[c] += static_cast<double>(stride) * sampled[c] + (own ? payload[C * rank + c] : 0.0);
      }
    }
    else if (m_Closed)
    {
      this->SumNeighboursWithin<C, true>(rank, ranges, payload, sum, 1);
    }
    else
    {
      this->SumNeighboursWithin<C, false>(rank, ranges, payload, sum, 1);
    }
  }

private:
  /** Calls visit(s, d2) for the rank s of every point of `ranges`, with its
   * squared distance d2 to the point at `rank`, in the ranges' order. */
  template <typename TVisitor>
  void
  ForEachCandidate(SizeValueType rank, const RangesType & ranges, TVisitor && visit, SizeValueType stride = 1) const
  {
    const double * p = &m_SortedCoordinates[rank * VDimension];
    for (const RangeType & range : ranges)
    {
      // The first multiple of the stride in the range (range.first when 1).
      for (SizeValueType s = (range.first + stride - 1) / stride * stride; s < range.second; s += stride)
      {
        const double * q = &m_SortedCoordinates[s * VDimension];
        double         d2 = 0.0;
        for (unsigned int k = 0; k < VDimension; ++k)
        {
          const double d = q[k] - p[k];
          d2 += d * d;
        }
        visit(s, d2);
      }
    }
  }

  template <unsigned int C, bool VClosed>
  void
  SumNeighboursWithin(SizeValueType rank, const RangesType & ranges, const double * payload, double (&sum)[C],
                      SizeValueType stride) const
  {
    const double r2 = m_SquaredRadius;
    this->ForEachCandidate(
      rank,
      ranges,
      [&](SizeValueType s, double d2) {
        const double inside = (VClosed ? d2 <= r2 : d2 < r2) ? 1.0 : 0.0;
        for (unsigned int c = 0; c < C; ++c)
        {
          sum[c] += inside * payload[C * s + c];
        }
      },
      stride);
  }

  static constexpr unsigned int BitsPerAxis = 21;
  double                        m_SquaredRadius;
  bool                          m_Closed;
  std::vector<SizeValueType>    m_Order;             // rank -> point id
  std::vector<std::uint64_t>    m_SortedKeys;        // per rank: the packed cell
  std::vector<double>           m_SortedCoordinates; // per rank, VDimension each
  std::vector<std::uint64_t>    m_CellKeys;          // the occupied cells' keys, increasing
  std::vector<SizeValueType>    m_CellStarts;        // per occupied cell: its first rank; then n
};
} // namespace TubeVoteDetail
} // namespace itk

#endif
