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

} // namespace

double
TouchedMapBytes(const itk::OrientedPointSet3 * points, const itk::ImageBase<3> & grid, double accumulationDistance,
                bool bidirectional)
{
  constexpr std::size_t HugePage = std::size_t{ 2 } << 20;
  const auto            size = grid.GetLargestPossibleRegion().GetSize();
  const double          voxels = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  const std::size_t     pages = static_cast<std::size_t>(std::ceil(voxels * VoxelBytes / SmallPage));
  // One bit per 4 KiB page of a map (the buffers are 2 MiB aligned).
  std::vector<std::uint64_t>        bits((pages + 63) / 64, 0);
  const itk::NormalRayGeometry<3>   geometry(&grid, accumulationDistance);
  const itk::DigitalRayTraversal<3> traversal(size);
  const auto *                      coords = points->GetPoints();
  const auto *                      normals = points->GetPointData();
  const itk::SizeValueType          n = coords->Size();
  constexpr itk::SizeValueType      ChunkSize = 4096;
  const itk::SizeValueType          chunks = (n + ChunkSize - 1) / ChunkSize;
  // Walks every point's ray(s) as the vote does, in chunks of points in
  // parallel: visit(chunk, offset) for each voxel, rayEnd(i, voxels) after
  // each point.
  const auto walk = [&](auto && visit, auto && rayEnd) {
    itk::MultiThreaderBase::New()->ParallelizeArray(
      0,
      chunks,
      [&](itk::SizeValueType chunk) {
        itk::ContinuousIndex<double, 3> a, b;
        for (itk::SizeValueType i = chunk * ChunkSize; i < std::min(n, (chunk + 1) * ChunkSize); ++i)
        {
          auto        normal = normals->ElementAt(i);
          std::size_t visited = 0;
          for (int way = 0; way < (bidirectional ? 2 : 1); ++way)
          {
            if (way == 1)
              normal = -normal;
            // As NormalAccumulationImageFilter: a ray that misses ends the point.
            if (!geometry.GetRay(coords->ElementAt(i), normal, a, b))
              break;
            visited += traversal.Traverse(a, b, [&](itk::OffsetValueType offset, double) { visit(chunk, offset); });
          }
          rayEnd(i, visited);
        }
      },
      nullptr);
  };
  {
    std::vector<std::size_t> lastPage(chunks, std::numeric_limits<std::size_t>::max());
    walk(
      [&](itk::SizeValueType chunk, itk::OffsetValueType offset) {
        const std::size_t page = static_cast<std::size_t>(offset) / PageVoxels;
        if (page != lastPage[chunk])
        {
          __atomic_fetch_or(&bits[page / 64], std::uint64_t{ 1 } << (page % 64), __ATOMIC_RELAXED);
          lastPage[chunk] = page;
        }
      },
      [](itk::SizeValueType, std::size_t) {});
  }
  double small = 0.0, huge = 0.0;
  for (std::size_t w = 0; w < bits.size(); ++w)
    small += static_cast<double>(__builtin_popcountll(bits[w]));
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
    static_cast<double>(n), bidirectional, accumulationDistance, std::min({ spacing[0], spacing[1], spacing[2] }),
    voxels);
  const double accumulationBytes = std::min(hugePages ? huge * HugePage : small * SmallPage, voxels * VoxelBytes + HugePage);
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
       [](itk::SizeValueType, std::size_t) {});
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
      [&](itk::SizeValueType i, std::size_t) {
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

double
CheckMemoryBudget(const double grid[3], const double crop[3], double ballVoxels, double rmax,
                  std::size_t numberOfPoints, double extraBytes, double budget, double step, double mapBytes)
{
  constexpr double MapBytesPerVoxel = 16.0;
  constexpr double GraphBytesPerSetVoxel = 64.0;
  constexpr double BytesPerPoint = 96.0;
  const double     voxels = grid[0] * grid[1] * grid[2];
  const double     cropVoxels = std::min(voxels, crop[0] * crop[1] * crop[2]);
  const double     points = static_cast<double>(numberOfPoints);
  const double     centreVoxels = std::min(points, 4.0 * points * step / (itk::Math::pi * rmax));
  const double     setVoxels = std::min(cropVoxels, ballVoxels * centreVoxels);
  double           current = 0.0, peakSoFar = 0.0;
  ResidentBytes(current, peakSoFar);
  const double maps = mapBytes >= 0.0 ? mapBytes : MapBytesPerVoxel * voxels;
  const double needed = std::max(peakSoFar, current + maps + GraphBytesPerSetVoxel * setVoxels +
                                              BytesPerPoint * static_cast<double>(numberOfPoints) + extraBytes);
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
      << needed / (1024.0 * 1024.0 * 1024.0) << " GiB; grid " << grid[0] << " x " << grid[1] << " x " << grid[2]
      << " voxels at " << step << " mm), over the memory budget of " << bytes(budget) << " bytes ("
      << budget / (1024.0 * 1024.0 * 1024.0)
      << " GiB, --max-memory): use a coarser --grid-step, a smaller --rmax or a larger --max-memory";
    throw UsageError(s.str());
  }
  return needed;
}
} // namespace tubevote

