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

#if defined(__GLIBC__)
#  include <malloc.h>
#endif

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numeric>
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

void
ReleaseFreeMemory()
{
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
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

/** The pages that hold a ray maximum, as AccumulationConfidenceImageFilter
 * finds them (the first strict maximum of the accumulation along the ray),
 * from the voxels each ray visits (`offsets`, ray after ray; ray i's are
 * [rayStart[i], rayStart[i + 1])) without the accumulation image: the
 * visits are bucketed by page (a counting sort over the touched pages'
 * ranks), each page counts its voxels' visits in a 1024-entry table, and
 * each ray then takes its first strict maximum of those counts. Scratch:
 * 8 B per visit besides the offsets (4 B each on a grid under 2^32 voxels,
 * else 8). Returns the number of such pages. */
template <typename TOffset>
double
MaximaPages(const std::vector<TOffset> & offsets, const std::vector<std::uint32_t> & rayStart,
            const std::vector<std::uint64_t> & pageBits)
{
  const PageRank            rank(pageBits);
  const std::size_t         visits = offsets.size();
  std::vector<std::uint32_t> bucketStart(rank.Pages() + 1, 0);
  for (const auto offset : offsets)
    ++bucketStart[rank(static_cast<std::size_t>(offset) / PageVoxels) + 1];
  std::partial_sum(bucketStart.begin(), bucketStart.end(), bucketStart.begin());
  std::vector<std::uint32_t> order(visits);
  {
    std::vector<std::uint32_t> next(bucketStart.begin(), bucketStart.end() - 1);
    for (std::size_t j = 0; j < visits; ++j)
      order[next[rank(static_cast<std::size_t>(offsets[j]) / PageVoxels)]++] = static_cast<std::uint32_t>(j);
  }
  // Visits of each voxel, at each visit (the accumulation the ray reads).
  std::vector<std::uint32_t> count(visits);
  constexpr std::size_t      BucketChunk = 256;
  const std::size_t          buckets = rank.Pages();
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0,
    (buckets + BucketChunk - 1) / BucketChunk,
    [&](itk::SizeValueType chunk) {
      std::vector<std::uint32_t> table(PageVoxels, 0);
      for (std::size_t b = chunk * BucketChunk; b < std::min(buckets, (chunk + 1) * BucketChunk); ++b)
      {
        for (std::uint32_t k = bucketStart[b]; k < bucketStart[b + 1]; ++k)
          ++table[static_cast<std::size_t>(offsets[order[k]]) % PageVoxels];
        for (std::uint32_t k = bucketStart[b]; k < bucketStart[b + 1]; ++k)
          count[order[k]] = table[static_cast<std::size_t>(offsets[order[k]]) % PageVoxels];
        for (std::uint32_t k = bucketStart[b]; k < bucketStart[b + 1]; ++k)
          table[static_cast<std::size_t>(offsets[order[k]]) % PageVoxels] = 0;
      }
    },
    nullptr);
  std::vector<std::uint64_t>   maximaBits(pageBits.size(), 0);
  const std::size_t            rays = rayStart.size() - 1;
  constexpr itk::SizeValueType RayChunk = 4096;
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0,
    (rays + RayChunk - 1) / RayChunk,
    [&](itk::SizeValueType chunk) {
      for (std::size_t i = chunk * RayChunk; i < std::min(rays, (chunk + 1) * RayChunk); ++i)
      {
        std::uint32_t best = rayStart[i];
        for (std::uint32_t j = rayStart[i]; j < rayStart[i + 1]; ++j)
          best = count[j] > count[best] ? j : best;
        if (rayStart[i + 1] > rayStart[i])
        {
          const std::size_t page = static_cast<std::size_t>(offsets[best]) / PageVoxels;
          __atomic_fetch_or(&maximaBits[page / 64], std::uint64_t{ 1 } << (page % 64), __ATOMIC_RELAXED);
        }
      }
    },
    nullptr);
  double pages = 0.0;
  for (const auto word : maximaBits)
    pages += static_cast<double>(__builtin_popcountll(word));
  return pages;
}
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
  std::vector<std::size_t>          chunkVisits(chunks, 0);
  // Walks every point's ray(s) as the vote does, in chunks of points in
  // parallel: visit(chunk, offset) for each voxel, rayEnd(i, voxels) after
  // each point.
  const auto walk = [&](auto && visit, auto && rayEnd) {
    itk::MultiThreaderBase::New()->ParallelizeArray(
      0,
      chunks,
      [&](itk::SizeValueType chunk) {
        itk::ContinuousIndex<double, 3> a, b;
        std::size_t                     chunkTotal = 0;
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
          chunkTotal += visited;
        }
        chunkVisits[chunk] = chunkTotal;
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
  // rays' maxima. Their pages are counted exactly (MaximaPages, from the
  // rays' voxels walked again) when that takes less scratch than the bound
  // (at most one page per point among the pages the rays cross), which is
  // used otherwise. The scratch is a step of the run too: the bytes returned
  // are at least it.
  const std::size_t visits = std::accumulate(chunkVisits.begin(), chunkVisits.end(), std::size_t{ 0 });
  const bool        narrow = voxels < 4294967296.0;
  const double      bound = std::min(small, static_cast<double>(n));
  const double      scratch = (narrow ? 12.0 : 16.0) * static_cast<double>(visits) + 4.0 * static_cast<double>(n) +
                         8.0 * small + 8.0 * static_cast<double>(bits.size());
  if (!(visits < std::numeric_limits<std::uint32_t>::max() && scratch <= accumulationBytes + 3.0 * bound * SmallPage))
    return accumulationBytes + 3.0 * bound * SmallPage;
  const auto exact = [&](auto zero) {
    using Offset = decltype(zero);
    std::vector<std::size_t> next(chunks, 0);
    for (itk::SizeValueType chunk = 1; chunk < chunks; ++chunk)
      next[chunk] = next[chunk - 1] + chunkVisits[chunk - 1];
    std::vector<Offset>        offsets(visits);
    std::vector<std::uint32_t> rayStart(n + 1, 0);
    walk([&](itk::SizeValueType chunk, itk::OffsetValueType offset) { offsets[next[chunk]++] = static_cast<Offset>(offset); },
         [&](itk::SizeValueType i, std::size_t voxels) { rayStart[i + 1] = static_cast<std::uint32_t>(voxels); });
    std::partial_sum(rayStart.begin(), rayStart.end(), rayStart.begin());
    return MaximaPages(offsets, rayStart, bits);
  };
  const double maximaPages = narrow ? exact(std::uint32_t{ 0 }) : exact(std::uint64_t{ 0 });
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

