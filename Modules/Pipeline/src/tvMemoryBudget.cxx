/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvMemoryBudget.h"

#include "itkConfidenceToCenterlineGraphFilter.h"
#include "itkDigitalRayTraversal.h"
#include "itkMultiThreaderBase.h"
#include "itkNormalRayGeometry.h"
#include "itkLazyZeroImageContainer.h"
#include "itkMath.h"
#include "tvUsageError.h"

#include "itksys/SystemInformation.hxx"

#include <algorithm>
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

double
TouchedMapBytes(const itk::OrientedPointSet3 * points, const itk::ImageBase<3> & grid, double accumulationDistance,
                bool bidirectional)
{
  constexpr std::size_t SmallPage = 4096;
  constexpr std::size_t HugePage = std::size_t{ 2 } << 20;
  constexpr std::size_t VoxelBytes = 4; // the accumulation's uint32, as the three other maps
  const auto            size = grid.GetLargestPossibleRegion().GetSize();
  const double          voxels = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  const std::size_t     pages = static_cast<std::size_t>(std::ceil(voxels * VoxelBytes / SmallPage));
  // One bit per 4 KiB page of a map (the buffers are 2 MiB aligned).
  std::vector<std::uint64_t>           bits((pages + 63) / 64, 0);
  const itk::NormalRayGeometry<3>      geometry(&grid, accumulationDistance);
  const itk::DigitalRayTraversal<3>    traversal(size);
  const auto *                         coords = points->GetPoints();
  const auto *                         normals = points->GetPointData();
  const itk::SizeValueType             n = coords->Size();
  constexpr itk::SizeValueType         ChunkSize = 4096;
  std::vector<double>                  rayVoxels((n + ChunkSize - 1) / ChunkSize, 0.0);
  itk::MultiThreaderBase::New()->ParallelizeArray(
    0,
    rayVoxels.size(),
    [&](itk::SizeValueType chunk) {
      itk::ContinuousIndex<double, 3> a, b;
      std::size_t                     lastPage = std::numeric_limits<std::size_t>::max();
      double                          visited = 0.0;
      const auto mark = [&](itk::OffsetValueType offset, double) {
        const std::size_t page = static_cast<std::size_t>(offset) * VoxelBytes / SmallPage;
        if (page != lastPage)
        {
          __atomic_fetch_or(&bits[page / 64], std::uint64_t{ 1 } << (page % 64), __ATOMIC_RELAXED);
          lastPage = page;
        }
      };
      for (itk::SizeValueType i = chunk * ChunkSize; i < std::min(n, (chunk + 1) * ChunkSize); ++i)
      {
        auto normal = normals->ElementAt(i);
        for (int way = 0; way < (bidirectional ? 2 : 1); ++way)
        {
          if (way == 1)
            normal = -normal;
          if (geometry.GetRay(coords->ElementAt(i), normal, a, b))
            visited += static_cast<double>(traversal.Traverse(a, b, mark));
        }
      }
      rayVoxels[chunk] = visited;
    },
    nullptr);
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
  // NormalAccumulationImageFilter's rule for huge pages.
  const double totalRayVoxels = std::accumulate(rayVoxels.begin(), rayVoxels.end(), 0.0);
  const bool   hugePages = 8.0 * totalRayVoxels >= voxels;
  const double accumulationBytes = std::min(hugePages ? huge * HugePage : small * SmallPage, voxels * VoxelBytes + HugePage);
  const double maximaBytes = std::min(small, static_cast<double>(n)) * SmallPage;
  return accumulationBytes + 3.0 * maximaBytes;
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

