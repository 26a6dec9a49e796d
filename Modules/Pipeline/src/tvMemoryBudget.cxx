/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvMemoryBudget.h"

#include "itkConfidenceToCenterlineGraphFilter.h"
#include "itkDigitalRayTraversal.h"
#include "itkMultiThreaderBase.h"
#include "itkNormalAccumulationImageFilter.h"
#include "itkNormalRayGeometry.h"
#include "itkLazyZeroImageContainer.h"
#include "itkMath.h"
#include "tvUsageError.h"

#include "itksys/SystemInformation.hxx"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace tubevote
{
double
DefaultMemoryBudget()
{
  itksys::SystemInformation info;
  info.RunMemoryCheck();
  const double mib = static_cast<double>(info.GetTotalPhysicalMemory());
  return mib > 0 ? 0.75 * mib * 1024.0 * 1024.0 : 8.0 * 1024.0 * 1024.0 * 1024.0;
}

void
ResidentBytes(double & current, double & peak)
{
  current = peak = 0.0;
  std::ifstream status("/proc/self/status");
  std::string   line;
  while (std::getline(status, line))
  {
    double kib = 0.0;
    if (line.rfind("VmRSS:", 0) == 0 && std::istringstream(line.substr(6)) >> kib)
      current = 1024.0 * kib;
    else if (line.rfind("VmHWM:", 0) == 0 && std::istringstream(line.substr(6)) >> kib)
      peak = 1024.0 * kib;
  }
  // Released image buffers kept for reuse are resident but free.
  current = std::max(0.0, current - static_cast<double>(itk::TubeVoteDetail::LazyZeroCache::Instance().GetCachedBytes()));
}

double
BallVoxels(const double spacing[3], double distance)
{
  using GraphFilterType = itk::ConfidenceToCenterlineGraphFilter<>;
  GraphFilterType::SpacingType s;
  for (int k = 0; k < 3; ++k)
  {
    if (!(std::floor(distance / spacing[k]) <= 64.0))
      return 4.0 / 3.0 * itk::Math::pi * distance * distance * distance / (spacing[0] * spacing[1] * spacing[2]);
    s[k] = spacing[k];
  }
  return std::max(1.0, static_cast<double>(GraphFilterType::GetDilationOffsets(s, distance).size()));
}

namespace
{
constexpr std::size_t SmallPage = 4096;
constexpr std::size_t VoxelBytes = 4; // the accumulation's uint32, as the three other maps
constexpr std::size_t PageVoxels = SmallPage / VoxelBytes;

/** Rank of the set bits of a page bitmap: the number of set bits before a page. */
class PageRank
{
public:
  explicit PageRank(const std::vector<std::uint64_t> & bits)
    : m_Bits(bits)
    , m_Before(bits.size() + 1, 0)
  {
    for (std::size_t w = 0; w < bits.size(); ++w)
      m_Before[w + 1] = m_Before[w] + static_cast<std::size_t>(__builtin_popcountll(bits[w]));
  }
  std::size_t
  Pages() const
  {
    return m_Before.back();
  }
  std::size_t
  operator()(std::size_t page) const
  {
    const std::uint64_t below = (std::uint64_t{ 1 } << (page % 64)) - 1;
    return m_Before[page / 64] + static_cast<std::size_t>(__builtin_popcountll(m_Bits[page / 64] & below));
  }

private:
  const std::vector<std::uint64_t> & m_Bits;
  std::vector<std::size_t>           m_Before;
};

/** The first walk of TouchedMapBytes: one bit per 4 KiB page of a map
 * that a ray crosses (the buffers are 2 MiB aligned), and the
 * accumulation's bytes on those pages. */
struct AccumulationPages
{
  std::vector<std::uint64_t> bits;
  double                     smallPages{ 0.0 };
  double                     bytes{ 0.0 };
};

/** Walks every point's ray(s) as the vote does, in chunks of points in
 * parallel: visit(chunk, offset) for each voxel, rayEnd(i) after each point. */
class RayWalk
{
public:
  static constexpr itk::SizeValueType ChunkSize = 4096;

  RayWalk(const itk::OrientedPointSet3 * points, const itk::ImageBase<3> & grid, double accumulationDistance,
          bool bidirectional)
    : m_Geometry(&grid, accumulationDistance)
    , m_Traversal(grid.GetLargestPossibleRegion().GetSize())
    , m_Coords(points->GetPoints())
    , m_Normals(points->GetPointData())
    , m_N(m_Coords->Size())
    , m_Bidirectional(bidirectional)
  {}

  itk::SizeValueType
  Points() const
  {
    return m_N;
  }
  itk::SizeValueType
  Chunks() const
  {
    return (m_N + ChunkSize - 1) / ChunkSize;
  }

  template <typename Visit, typename RayEnd>
  void
  operator()(Visit && visit, RayEnd && rayEnd) const
  {
    itk::MultiThreaderBase::New()->ParallelizeArray(
      0,
      Chunks(),
      [&](itk::SizeValueType chunk) {
        itk::ContinuousIndex<double, 3> a, b;
        for (itk::SizeValueType i = chunk * ChunkSize; i < std::min(m_N, (chunk + 1) * ChunkSize); ++i)
        {
          auto normal = m_Normals->ElementAt(i);
          for (int way = 0; way < (m_Bidirectional ? 2 : 1); ++way)
          {
            if (way == 1)
              normal = -normal;
            // As NormalAccumulationImageFilter: a ray that misses ends the point.
            if (!m_Geometry.GetRay(m_Coords->ElementAt(i), normal, a, b))
              break;
            m_Traversal.Traverse(a, b, [&](itk::OffsetValueType offset, double) { visit(chunk, offset); });
          }
          rayEnd(i);
        }
      },
      nullptr);
  }

private:
  const itk::NormalRayGeometry<3>              m_Geometry;
  const itk::DigitalRayTraversal<3>            m_Traversal;
  const itk::OrientedPointSet3::PointsContainer * m_Coords;
  const itk::OrientedPointSet3::PointDataContainer * m_Normals;
  const itk::SizeValueType                     m_N;
  const bool                                   m_Bidirectional;
};

AccumulationPages
CountAccumulationPages(const RayWalk & walk, const itk::ImageBase<3> & grid, double accumulationDistance,
                       bool bidirectional)
{
  constexpr std::size_t HugePage = std::size_t{ 2 } << 20;
  const auto            size = grid.GetLargestPossibleRegion().GetSize();
  const double          voxels = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  const std::size_t     pages = static_cast<std::size_t>(std::ceil(voxels * VoxelBytes / SmallPage));
  AccumulationPages     out;
  out.bits.assign((pages + 63) / 64, 0);
  auto &                   bits = out.bits;
  std::vector<std::size_t> lastPage(walk.Chunks(), std::numeric_limits<std::size_t>::max());
  walk(
    [&](itk::SizeValueType chunk, itk::OffsetValueType offset) {
      const std::size_t page = static_cast<std::size_t>(offset) / PageVoxels;
      if (page != lastPage[chunk])
      {
        __atomic_fetch_or(&bits[page / 64], std::uint64_t{ 1 } << (page % 64), __ATOMIC_RELAXED);
        lastPage[chunk] = page;
      }
    },
    [](itk::SizeValueType) {});
  double huge = 0.0;
  for (std::size_t w = 0; w < bits.size(); ++w)
    out.smallPages += static_cast<double>(__builtin_popcountll(bits[w]));
  constexpr std::size_t PagesPerHuge = HugePage / SmallPage; // 512 bits: 8 words
  for (std::size_t w = 0; w < bits.size(); w += PagesPerHuge / 64)
  {
    std::uint64_t any = 0;
    for (std::size_t k = w; k < std::min(bits.size(), w + PagesPerHuge / 64); ++k)
      any |= bits[k];
    huge += any ? 1.0 : 0.0;
  }
  const auto & spacing = grid.GetSpacing();
  const bool   hugePages = itk::NormalAccumulationImageFilter<itk::OrientedPointSet3>::MapsHugePages(
    static_cast<double>(walk.Points()), bidirectional, accumulationDistance,
    std::min({ spacing[0], spacing[1], spacing[2] }), voxels);
  out.bytes = std::min(hugePages ? huge * HugePage : out.smallPages * SmallPage, voxels * VoxelBytes + HugePage);
  return out;
}

} // namespace

TouchedMapBound
BoundTouchedMapBytes(const itk::OrientedPointSet3 * points, const itk::ImageBase<3> & grid,
                     double accumulationDistance)
{
  const RayWalk           walk(points, grid, accumulationDistance, false);
  const AccumulationPages acc = CountAccumulationPages(walk, grid, accumulationDistance, false);
  TouchedMapBound         bound;
  bound.accumulationBytes = acc.bytes;
  bound.maximaBytesBound = 3.0 * std::min(acc.smallPages, static_cast<double>(walk.Points())) * SmallPage;
  return bound;
}

double
RayMaximaMapBytes(const itk::RayMaximum * maxima, std::size_t count, const itk::ImageBase<3> & grid)
{
  const auto   size = grid.GetLargestPossibleRegion().GetSize();
  const double voxels = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  std::vector<std::uint64_t> bits(static_cast<std::size_t>(std::ceil(voxels / PageVoxels / 64.0)) + 1, 0);
  double                     pages = 0.0;
  for (std::size_t i = 0; i < count; ++i)
  {
    if (maxima[i].Offset < 0)
      continue;
    const std::size_t   page = static_cast<std::size_t>(maxima[i].Offset) / PageVoxels;
    const std::uint64_t bit = std::uint64_t{ 1 } << (page % 64);
    if (page / 64 < bits.size() && !(bits[page / 64] & bit))
    {
      bits[page / 64] |= bit;
      pages += 1.0;
    }
  }
  return 3.0 * pages * SmallPage;
}

double
TouchedMapBytes(const itk::OrientedPointSet3 * points, const itk::ImageBase<3> & grid, double accumulationDistance,
                bool bidirectional)
{
  const RayWalk              walk(points, grid, accumulationDistance, bidirectional);
  const itk::SizeValueType   n = walk.Points();
  constexpr itk::SizeValueType ChunkSize = RayWalk::ChunkSize;
  const itk::SizeValueType   chunks = walk.Chunks();
  const AccumulationPages    acc = CountAccumulationPages(walk, grid, accumulationDistance, bidirectional);
  const auto &               bits = acc.bits;
  const double               small = acc.smallPages;
  const double               accumulationBytes = acc.bytes;
  if (bidirectional)
    return accumulationBytes; // the orientation vote: no maps but the accumulation

  // A one-way vote also writes the votes, confidence and radius maps at the
  // rays' maxima, which are counted exactly: the rays are walked again into
  // a count table of the touched pages only (the accumulation without its
  // untouched pages: page rank x 1024 + voxel in page), then once more for
  // each ray's first strict maximum of those counts, as
  // AccumulationConfidenceImageFilter finds it. The table takes the
  // accumulation's own small-page bytes, no more than the accumulation will
  // take, and is freed before the return. (Storing the visits and sorting
  // them by page took longer: 16 B a visit to fault in.)
  const PageRank rank(bits);
  if (rank.Pages() * PageVoxels >= std::numeric_limits<std::size_t>::max() / sizeof(std::uint32_t))
    return accumulationBytes + 3.0 * std::min(small, static_cast<double>(n)) * SmallPage;
  const std::size_t tableBytes = rank.Pages() * SmallPage;
  std::size_t     mapped = 0;
  void *          mapping = itk::TubeVoteDetail::MapLazyZero(tableBytes, mapped, true);
  std::unique_ptr<std::uint32_t[]> heap;
  if (mapping == nullptr)
  {
    heap.reset(new std::uint32_t[rank.Pages() * PageVoxels]());
    mapping = heap.get();
  }
  auto * table = static_cast<std::uint32_t *>(mapping);
  const auto slot = [&](itk::OffsetValueType offset) {
    const std::size_t voxel = static_cast<std::size_t>(offset);
    return rank(voxel / PageVoxels) * PageVoxels + voxel % PageVoxels;
  };
  walk([&](itk::SizeValueType, itk::OffsetValueType offset) { __atomic_fetch_add(table + slot(offset), 1u, __ATOMIC_RELAXED); },
       [](itk::SizeValueType) {});
  std::vector<std::uint64_t> maximaBits(bits.size(), 0);
  {
    std::vector<itk::OffsetValueType> best(chunks, -1);
    std::vector<std::uint32_t>        bestValue(chunks, 0);
    walk(
      [&](itk::SizeValueType chunk, itk::OffsetValueType offset) {
        const std::uint32_t value = table[slot(offset)];
        if (value > bestValue[chunk])
        {
          bestValue[chunk] = value;
          best[chunk] = offset;
        }
      },
      [&](itk::SizeValueType i) {
        const itk::SizeValueType chunk = i / ChunkSize;
        if (best[chunk] >= 0)
        {
          const std::size_t page = static_cast<std::size_t>(best[chunk]) / PageVoxels;
          __atomic_fetch_or(&maximaBits[page / 64], std::uint64_t{ 1 } << (page % 64), __ATOMIC_RELAXED);
        }
        best[chunk] = -1;
        bestValue[chunk] = 0;
      });
  }
#if ITK_TUBEVOTE_LAZY_ZERO
  if (!heap)
    munmap(mapping, mapped); // not into LazyZeroCache, which would keep it resident
#endif
  double maximaPages = 0.0;
  for (const auto word : maximaBits)
    maximaPages += static_cast<double>(__builtin_popcountll(word));
  const double scratch = static_cast<double>(std::max(tableBytes, mapped));
  return std::max(accumulationBytes + 3.0 * maximaPages * SmallPage, scratch);
}

PeakEstimate
EstimatePeak(const double grid[3], const double crop[3], double ballVoxels, double rmax, std::size_t numberOfPoints,
             double extraBytes, double step)
{
  constexpr double GraphBytesPerSetVoxel = 64.0;
  constexpr double BytesPerPoint = 96.0;
  const double     voxels = grid[0] * grid[1] * grid[2];
  const double     cropVoxels = std::min(voxels, crop[0] * crop[1] * crop[2]);
  const double     points = static_cast<double>(numberOfPoints);
  const double     centreVoxels = std::min(points, 4.0 * points * step / (itk::Math::pi * rmax));
  const double     setVoxels = std::min(cropVoxels, ballVoxels * centreVoxels);
  double           current = 0.0;
  PeakEstimate     e;
  ResidentBytes(current, e.m_PeakSoFar);
  e.m_Rest = current + GraphBytesPerSetVoxel * setVoxels + BytesPerPoint * points + extraBytes;
  for (int k = 0; k < 3; ++k)
    e.m_Grid[k] = grid[k];
  e.m_Step = step;
  return e;
}

double
PeakEstimate::Check(double mapBytes, double budget) const
{
  const double needed = Bytes(mapBytes);
  if (!(needed <= budget))
  {
    auto bytes = [](double b) {
      std::ostringstream t;
      if (b < 1e18)
        t << std::fixed << std::setprecision(0) << b;
      else
        t << std::setprecision(3) << b;
      return t.str();
    };
    std::ostringstream s;
    s << std::setprecision(4) << "not enough memory: the run needs an estimated " << bytes(needed) << " bytes ("
      << needed / (1024.0 * 1024.0 * 1024.0) << " GiB; grid " << m_Grid[0] << " x " << m_Grid[1] << " x "
      << m_Grid[2] << " voxels at " << m_Step << " mm), over the memory budget of " << bytes(budget) << " bytes ("
      << budget / (1024.0 * 1024.0 * 1024.0)
      << " GiB, --max-memory): use a coarser --grid-step, a smaller --rmax or a larger --max-memory";
    throw UsageError(s.str());
  }
  return needed;
}

double
CheckMemoryBudget(const double grid[3], const double crop[3], double ballVoxels, double rmax,
                  std::size_t numberOfPoints, double extraBytes, double budget, double step, double mapBytes)
{
  constexpr double MapBytesPerVoxel = 16.0;
  const PeakEstimate e = EstimatePeak(grid, crop, ballVoxels, rmax, numberOfPoints, extraBytes, step);
  return e.Check(mapBytes >= 0.0 ? mapBytes : MapBytesPerVoxel * grid[0] * grid[1] * grid[2], budget);
}
} // namespace tubevote
