/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Pipeline benchmarks on a synthetic branching tube (three-level binary tree).
//
// The phantom is scaled so that, at grid step h = 1 mm, the largest radius is
// 16.7 h; hence d_acc = 1.2 r_max = 20 voxels. The surface sampling spacing
// is chosen so that the point count is about the requested size (first
// argument: 100k or 1M points). The second argument is the number of work
// units given to the filters: 0 = the filters' default (all cores), 1 = one.
//
// Counters (per benchmark):
//   points, voxels     input size and grid size
//   visits             ray-voxel visits per iteration (all ray walks timed)
//   visits_per_second  visits / wall time (benchmark::Counter::kIsRate)
//   peak_rss_MB        VmHWM during the benchmark (reset on entry through
//                      /proc/self/clear_refs), i.e. everything resident:
//                      the cached point set and input maps plus the outputs
//   start_rss_MB       VmRSS on entry (cached inputs + libraries)
//   model_MB           what the stage should need: its images (4 B per voxel
//                      per image) + 16 B per point (ray maxima); the 24 B per
//                      point of the input point set is separate, input_MB
//   visits_per_cpu_second  visits / CPU time of all threads: what one core
//                      does, robust to other load on a shared machine
//   work_units         the filter's number of work units
// Time: wall time (UseRealTime); the CPU column is the process CPU time of all
// threads (MeasureProcessCPUTime), so CPU / Time is the parallelism reached.
// BM_RayTraversal times the bare DDA kernel (one thread, no allocation) to
// separate ray-walk arithmetic, memory access and atomics from ITK overhead.
// See Documentation/Performance.md.

#include "itkAccumulationConfidenceImageFilter.h"
#include "itkCenterlineGraphCleanupFilter.h"
#include "itkConfidenceToCenterlineGraphFilter.h"
#include "itkDigitalRayTraversal.h"
#include "itkNormalAccumulationImageFilter.h"
#include "itkNormalOrientationVoteFilter.h"
#include "itkOrientedPointSetNormalSmoothingFilter.h"
#include "itkNormalRayGeometry.h"
#include "itkOrientedPointSet.h"
#include "itkTriangleMeshToBinaryImageFilter.h"
#include "itkTriangleMeshToInsideMaskImageFilter.h"
#include "tvMaskTools.h"
#include "tvMurrayTree.h"
#include "tvTriangleMesh.h"
#include "tvVoxelize.h"
#include "tvSurfaceSampler.h"
#include "tvTubeTree.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <ctime>

namespace
{
using namespace tubevote::testing;
using PointSetType = itk::OrientedPointSet3;
using AccumulationImageType = itk::Image<uint32_t, 3>;
using FloatImageType = itk::Image<float, 3>;
using AccumulationFilterType = itk::NormalAccumulationImageFilter<PointSetType, AccumulationImageType>;
using ConfidenceFilterType = itk::AccumulationConfidenceImageFilter<PointSetType, AccumulationImageType, FloatImageType>;
using GraphFilterType = itk::ConfidenceToCenterlineGraphFilter<FloatImageType, AccumulationImageType, FloatImageType>;
using CleanupFilterType = itk::CenterlineGraphCleanupFilter;

constexpr double GridStep = 1.0;              // h, mm
constexpr double LargestRadiusInSteps = 16.7; // r_max / h: d_acc = 1.2 r_max = 20 h

// ---------------------------------------------------------------- memory --
double
ReadStatusMB(const char * key)
{
  std::ifstream status("/proc/self/status");
  std::string   line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(status, line))
  {
    if (line.compare(0, prefix.size(), prefix) == 0)
    {
      std::istringstream is(line.substr(prefix.size()));
      double             kB = 0.0;
      is >> kB;
      return kB / 1024.0;
    }
  }
  return -1.0;
}

/** CPU time of the whole process (all threads), seconds. */
double
ProcessCpuSeconds()
{
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/** Resets VmHWM to the current RSS (Linux >= 4.0), so that the peak read at
 * the end of a benchmark is the peak of that benchmark. */
void
ResetPeakRss()
{
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}

// --------------------------------------------------------------- phantom --
struct Phantom
{
  TubeTree               Tree;
  PointSetType::Pointer  Points;
  double                 SamplingSpacing{ 0.0 };
  double                 MaximumRadius{ 0.0 };
};

TubeTree
MakeScaledTree()
{
  TubeTree::BinaryTreeParameters p; // radii 2, 1.4, 1 and lengths 16, 12, 10 (mm)
  const double                   scale = LargestRadiusInSteps * GridStep / p.LevelRadii[0];
  for (auto & r : p.LevelRadii)
  {
    r *= scale;
  }
  for (auto & l : p.LevelLengths)
  {
    l *= scale;
  }
  return TubeTree::MakeBinaryTree(p);
}

/** The phantom with about `target` points, built once per size. The spacing
 * starts from the lateral surface area (N ~ A / s^2), is calibrated on a
 * sampling with ten times fewer points, then used once. */
const Phantom &
GetPhantom(std::size_t target)
{
  static std::map<std::size_t, std::unique_ptr<Phantom>> cache;
  auto &                                                   slot = cache[target];
  if (!slot)
  {
    slot = std::make_unique<Phantom>();
    slot->Tree = MakeScaledTree();
    const TubeTree & tree = slot->Tree;
    double           area = 0.0;
    for (std::size_t b = 0; b < tree.GetNumberOfBranches(); ++b)
    {
      area += 2.0 * 3.14159265358979 * tree.GetBranches()[b].Radii[0] * tree.GetBranchLength(b);
    }
    SamplingOptions options;
    options.Spacing = std::sqrt(area / static_cast<double>(target)) * std::sqrt(10.0);
    const double calibration = static_cast<double>(SampleSurface(tree, options).size());
    options.Spacing *= std::sqrt(calibration / static_cast<double>(target));
    slot->SamplingSpacing = options.Spacing;
    slot->Points = SampleOrientedPoints(tree, options);
    slot->MaximumRadius = tree.GetMaximumRadius();
  }
  return *slot;
}

// ------------------------------------------------- cached pipeline stages --
/** Accumulation (and, on demand, confidence) of one phantom size, made with
 * the default thread count. One size at a time, released by benchmarks that
 * do not need it so that their peak memory is their own. */
struct Maps
{
  std::size_t                     Target{ 0 };
  AccumulationImageType::Pointer  Accumulation;
  FloatImageType::Pointer         Confidence;
  FloatImageType::Pointer         Radius;
  itk::SizeValueType              Visits{ 0 };
};
Maps g_Maps;

void
ReleaseMaps()
{
  g_Maps = Maps();
}

AccumulationFilterType::Pointer
MakeAccumulationFilter(const Phantom & phantom, int workUnits)
{
  auto filter = AccumulationFilterType::New();
  filter->SetInput(phantom.Points);
  filter->SetMaximumRadius(phantom.MaximumRadius);
  AccumulationFilterType::SpacingType spacing;
  spacing.Fill(GridStep);
  filter->SetSpacing(spacing);
  if (workUnits > 0)
  {
    filter->SetNumberOfWorkUnits(workUnits);
  }
  return filter;
}

ConfidenceFilterType::Pointer
MakeConfidenceFilter(const Phantom & phantom, const AccumulationImageType * accumulation, int workUnits)
{
  auto filter = ConfidenceFilterType::New();
  filter->SetAccumulationImage(accumulation);
  filter->SetPointSet(phantom.Points);
  filter->SetMaximumRadius(phantom.MaximumRadius);
  if (workUnits > 0)
  {
    filter->SetNumberOfWorkUnits(workUnits);
  }
  return filter;
}

const Maps &
GetMaps(std::size_t target, bool withConfidence)
{
  const Phantom & phantom = GetPhantom(target);
  if (g_Maps.Target != target || !g_Maps.Accumulation)
  {
    ReleaseMaps();
    auto accumulation = MakeAccumulationFilter(phantom, 0);
    accumulation->Update();
    g_Maps.Target = target;
    g_Maps.Accumulation = accumulation->GetOutput();
    g_Maps.Accumulation->DisconnectPipeline();
    g_Maps.Visits = accumulation->GetNumberOfVisits();
  }
  if (withConfidence && !g_Maps.Confidence)
  {
    auto confidence = MakeConfidenceFilter(phantom, g_Maps.Accumulation, 0);
    confidence->Update();
    g_Maps.Confidence = confidence->GetConfidenceOutput();
    g_Maps.Radius = confidence->GetRadiusOutput();
    g_Maps.Confidence->DisconnectPipeline();
    g_Maps.Radius->DisconnectPipeline();
  }
  return g_Maps;
}

// --------------------------------------------------------------- counters --
struct StageMemory
{
  double Images{ 0 };          // number of 4-byte images of the stage (inputs and outputs)
  double BytesPerPoint{ 0 };   // per-point working memory (ray maxima: 16 B)
};

void
SetCommonCounters(benchmark::State &   state,
                  const Phantom &      phantom,
                  double               voxels,
                  double               visits,
                  double               startRss,
                  const StageMemory &  memory,
                  itk::ThreadIdType    workUnits,
                  double               cpuSeconds)
{
  const double points = static_cast<double>(phantom.Points->GetNumberOfPoints());
  state.counters["points"] = points;
  state.counters["voxels"] = voxels;
  if (visits > 0)
  {
    state.counters["visits"] = visits;
    state.counters["visits_per_second"] =
      benchmark::Counter(visits * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    // Robust to other processes on a shared machine: visits per second of
    // CPU time of all threads (the rate one core would reach if idle).
    state.counters["visits_per_cpu_second"] = visits * static_cast<double>(state.iterations()) / cpuSeconds;
  }
  state.counters["peak_rss_MB"] = ReadStatusMB("VmHWM");
  state.counters["start_rss_MB"] = startRss;
  state.counters["input_MB"] = 24.0 * points / (1024.0 * 1024.0);
  state.counters["model_MB"] = (4.0 * memory.Images * voxels + memory.BytesPerPoint * points) / (1024.0 * 1024.0);
  state.counters["work_units"] = static_cast<double>(workUnits);
  std::ostringstream label;
  label << "sampling " << phantom.SamplingSpacing << " mm, r_max " << phantom.MaximumRadius << " mm, h " << GridStep
        << " mm";
  state.SetLabel(label.str());
}

// ------------------------------------------------------------- benchmarks --
/** Accumulation map alone: one ray walk per point. */
void
BM_Accumulation(benchmark::State & state)
{
  const auto      target = static_cast<std::size_t>(state.range(0));
  const int       workUnits = static_cast<int>(state.range(1));
  const Phantom & phantom = GetPhantom(target);
  ReleaseMaps();
  ResetPeakRss();
  const double       startRss = ReadStatusMB("VmRSS");
  double             visits = 0;
  double             voxels = 0;
  itk::ThreadIdType  units = 0;
  AccumulationImageType::SizeType grid{ { 0, 0, 0 } };
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state)
  {
    auto filter = MakeAccumulationFilter(phantom, workUnits);
    filter->Update();
    benchmark::DoNotOptimize(filter->GetOutput()->GetBufferPointer());
    visits = static_cast<double>(filter->GetNumberOfVisits());
    voxels = static_cast<double>(filter->GetOutput()->GetLargestPossibleRegion().GetNumberOfPixels());
    units = filter->GetNumberOfWorkUnits();
    grid = filter->GetOutput()->GetLargestPossibleRegion().GetSize();
  }
  SetCommonCounters(state, phantom, voxels, visits, startRss, StageMemory{ 1, 0 }, units, ProcessCpuSeconds() - cpu0);
  std::ostringstream label;
  label << "grid " << grid[0] << "x" << grid[1] << "x" << grid[2] << ", sampling " << phantom.SamplingSpacing
        << " mm, r_max " << phantom.MaximumRadius << " mm, h " << GridStep << " mm";
  state.SetLabel(label.str());
}

/** Confidence, votes and radius from a cached accumulation map: a second ray
 * walk per point, then the per-point and per-voxel passes. */
void
BM_Confidence(benchmark::State & state)
{
  const auto      target = static_cast<std::size_t>(state.range(0));
  const int       workUnits = static_cast<int>(state.range(1));
  const Phantom & phantom = GetPhantom(target);
  const Maps &    maps = GetMaps(target, false);
  g_Maps.Confidence = nullptr;
  g_Maps.Radius = nullptr;
  ResetPeakRss();
  const double      startRss = ReadStatusMB("VmRSS");
  itk::ThreadIdType units = 0;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state)
  {
    auto filter = MakeConfidenceFilter(phantom, maps.Accumulation, workUnits);
    filter->Update();
    benchmark::DoNotOptimize(filter->GetConfidenceOutput()->GetBufferPointer());
    units = filter->GetNumberOfWorkUnits();
  }
  const double voxels = static_cast<double>(maps.Accumulation->GetLargestPossibleRegion().GetNumberOfPixels());
  SetCommonCounters(state,
                    phantom,
                    voxels,
                    static_cast<double>(maps.Visits),
                    startRss,
                    StageMemory{ 4, 16 },
                    units,
                    ProcessCpuSeconds() - cpu0);
}

/** Accumulation then confidence, as the pipeline runs them: two ray walks per
 * point. Its peak memory is the pipeline's peak before graph extraction. */
void
BM_AccumulationConfidence(benchmark::State & state)
{
  const auto      target = static_cast<std::size_t>(state.range(0));
  const int       workUnits = static_cast<int>(state.range(1));
  const Phantom & phantom = GetPhantom(target);
  ReleaseMaps();
  ResetPeakRss();
  const double      startRss = ReadStatusMB("VmRSS");
  double            visits = 0;
  double            voxels = 0;
  itk::ThreadIdType units = 0;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state)
  {
    auto accumulation = MakeAccumulationFilter(phantom, workUnits);
    auto confidence = MakeConfidenceFilter(phantom, accumulation->GetOutput(), workUnits);
    confidence->Update();
    benchmark::DoNotOptimize(confidence->GetConfidenceOutput()->GetBufferPointer());
    visits = 2.0 * static_cast<double>(accumulation->GetNumberOfVisits());
    voxels = static_cast<double>(accumulation->GetOutput()->GetLargestPossibleRegion().GetNumberOfPixels());
    units = confidence->GetNumberOfWorkUnits();
  }
  SetCommonCounters(state, phantom, voxels, visits, startRss, StageMemory{ 4, 16 }, units, ProcessCpuSeconds() - cpu0);
}

/** Geodesic graph (ConfidenceToCenterlineGraphFilter) and its default
 * clean-up (CenterlineGraphCleanupFilter) from cached maps. Also times one
 * accumulation with the same work units just before, as accumulation_ms, so
 * that the ratio graph / accumulation comes from one run. */
void
BM_GraphExtraction(benchmark::State & state)
{
  const auto      target = static_cast<std::size_t>(state.range(0));
  const int       workUnits = static_cast<int>(state.range(1));
  const Phantom & phantom = GetPhantom(target);
  const Maps &    maps = GetMaps(target, true);

  double accumulationSeconds = 0.0;
  {
    auto       filter = MakeAccumulationFilter(phantom, workUnits);
    const auto start = std::chrono::steady_clock::now();
    filter->Update();
    accumulationSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  ResetPeakRss();
  const double      startRss = ReadStatusMB("VmRSS");
  itk::ThreadIdType units = 0;
  double            vertices = 0;
  double            edges = 0;
  double            rawVertices = 0;
  double            centerlineVoxels = 0;
  double            components = 0;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state)
  {
    auto graph = GraphFilterType::New();
    graph->SetConfidenceImage(maps.Confidence);
    graph->SetAccumulationImage(maps.Accumulation);
    graph->SetRadiusImage(maps.Radius);
    if (workUnits > 0)
    {
      graph->SetNumberOfWorkUnits(workUnits);
    }
    auto cleanup = CleanupFilterType::New();
    cleanup->SetInput(graph->GetOutput());
    cleanup->Update();
    units = graph->GetNumberOfWorkUnits();
    rawVertices = static_cast<double>(graph->GetOutput()->GetNumberOfVertices());
    vertices = static_cast<double>(cleanup->GetOutput()->GetNumberOfVertices());
    edges = static_cast<double>(cleanup->GetOutput()->GetNumberOfEdges());
    components = static_cast<double>(cleanup->GetOutput()->GetNumberOfComponents());
    centerlineVoxels = static_cast<double>(graph->GetNumberOfCenterlineVoxels());
  }
  const double voxels = static_cast<double>(maps.Accumulation->GetLargestPossibleRegion().GetNumberOfPixels());
  SetCommonCounters(state, phantom, voxels, 0.0, startRss, StageMemory{ 3, 0 }, units, ProcessCpuSeconds() - cpu0);
  state.counters["accumulation_ms"] = 1000.0 * accumulationSeconds;
  state.counters["raw_vertices"] = rawVertices;
  state.counters["vertices"] = vertices;
  state.counters["edges"] = edges;
  state.counters["components"] = components;
  state.counters["centerline_voxels"] = centerlineVoxels;
}

/** The ray-walk kernel alone, one thread, on the grid of the cached
 * accumulation map and a preallocated buffer: no allocation, no ITK pipeline.
 * Second argument: the visitor. 0 = count only (pure DDA arithmetic, no
 * memory access), 1 = plain increment (the one-work-unit path), 2 = relaxed
 * atomic increment (the multi-threaded path), 3 = read the accumulation and
 * keep the first strict maximum (the confidence walk). */
void
BM_RayTraversal(benchmark::State & state)
{
  const auto      target = static_cast<std::size_t>(state.range(0));
  const int       visitor = static_cast<int>(state.range(1));
  const Phantom & phantom = GetPhantom(target);
  const Maps &    maps = GetMaps(target, false);
  const auto *    image = maps.Accumulation.GetPointer();
  const auto      size = image->GetLargestPossibleRegion().GetSize();
  const double    voxels = static_cast<double>(image->GetLargestPossibleRegion().GetNumberOfPixels());
  const itk::NormalRayGeometry<3>   geometry(image, 1.2 * phantom.MaximumRadius);
  const itk::DigitalRayTraversal<3> traversal(size);
  std::vector<uint32_t>             buffer(static_cast<std::size_t>(voxels), 0);
  uint32_t *                        data = buffer.data();
  const uint32_t *                  acc = image->GetBufferPointer();
  const auto *                      coords = phantom.Points->GetPoints();
  const auto *                      normals = phantom.Points->GetPointData();
  const itk::SizeValueType          n = coords->Size();
  ResetPeakRss();
  const double startRss = ReadStatusMB("VmRSS");
  double       visits = 0;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state)
  {
    itk::SizeValueType                        count = 0;
    itk::DigitalRayTraversal<3>::ContinuousIndexType a;
    itk::DigitalRayTraversal<3>::ContinuousIndexType b;
    uint64_t                                  sink = 0;
    for (itk::SizeValueType i = 0; i < n; ++i)
    {
      if (!geometry.GetRay(coords->ElementAt(i), normals->ElementAt(i), a, b))
      {
        continue;
      }
      switch (visitor)
      {
        case 0:
          count += traversal.Traverse(a, b, [&sink](itk::OffsetValueType offset, double) { sink += offset; });
          break;
        case 1:
          count += traversal.Traverse(a, b, [data](itk::OffsetValueType offset, double) { ++data[offset]; });
          break;
        case 2:
          count += traversal.Traverse(a, b, [data](itk::OffsetValueType offset, double) {
            __atomic_fetch_add(data + offset, uint32_t{ 1 }, __ATOMIC_RELAXED);
          });
          break;
        default:
        {
          itk::OffsetValueType best = -1;
          uint32_t             bestValue = 0;
          count += traversal.Traverse(a, b, [&](itk::OffsetValueType offset, double) {
            if (acc[offset] > bestValue)
            {
              bestValue = acc[offset];
              best = offset;
            }
          });
          sink += static_cast<uint64_t>(best);
        }
      }
    }
    benchmark::DoNotOptimize(sink);
    benchmark::DoNotOptimize(data);
    benchmark::ClobberMemory();
    visits = static_cast<double>(count);
  }
  SetCommonCounters(state, phantom, voxels, visits, startRss, StageMemory{ 2, 0 }, 1, ProcessCpuSeconds() - cpu0);
}

/** The phantom's points with every third normal reversed (deterministic):
 * the input of the orientation vote. */
PointSetType::Pointer
MixedOrientation(const Phantom & phantom)
{
  auto mixed = PointSetType::New();
  auto points = PointSetType::PointsContainer::New();
  auto normals = PointSetType::PointDataContainer::New();
  points->CastToSTLContainer() = phantom.Points->GetPoints()->CastToSTLContainer();
  normals->CastToSTLContainer() = phantom.Points->GetPointData()->CastToSTLContainer();
  auto & n = normals->CastToSTLContainer();
  for (std::size_t i = 0; i < n.size(); i += 3)
  {
    n[i] = -n[i];
  }
  mixed->SetPoints(points);
  mixed->SetPointData(normals);
  return mixed;
}

/** Neighbours within the normal smoothing and consensus radius, about as
 * many as on a mesh at its default grid (radius 2 mean edges: 37 face
 * centroids on the 100k-face benchmark mesh): 3 sampling spacings here. */
double
NeighbourRadius(const Phantom & phantom)
{
  return 3.0 * phantom.SamplingSpacing;
}

/** Times a point-set filter: each iteration makes it with make(), gives it
 * the benchmark's work units and updates it. Returns the last filter (for
 * its counters); sets the common counters. */
template <typename TMakeFilter>
auto
TimePointSetFilter(benchmark::State & state, const Phantom & phantom, double voxels, const StageMemory & memory,
                   TMakeFilter && make)
{
  const int workUnits = static_cast<int>(state.range(1));
  ResetPeakRss();
  const double startRss = ReadStatusMB("VmRSS");
  const double cpu0 = ProcessCpuSeconds();
  decltype(make()) filter;
  for (auto _ : state)
  {
    filter = make();
    if (workUnits > 0)
    {
      filter->SetNumberOfWorkUnits(workUnits);
    }
    filter->Update();
    benchmark::DoNotOptimize(filter->GetOutput()->GetPointData()->CastToSTLContainer().data());
  }
  SetCommonCounters(state, phantom, voxels, 0, startRss, memory, filter->GetNumberOfWorkUnits(),
                    ProcessCpuSeconds() - cpu0);
  return filter;
}

/** Normal smoothing (OrientedPointSetNormalSmoothingFilter): one
 * fixed-radius neighbour sum per point. */
void
BM_NormalSmoothing(benchmark::State & state)
{
  const Phantom & phantom = GetPhantom(static_cast<std::size_t>(state.range(0)));
  ReleaseMaps();
  TimePointSetFilter(state, phantom, 0, StageMemory{ 0, 48 }, [&phantom]() {
    auto filter = itk::OrientedPointSetNormalSmoothingFilter<PointSetType>::New();
    filter->SetInput(phantom.Points);
    filter->SetNormalSmoothingRadius(NeighbourRadius(phantom));
    return filter;
  });
}

/** Orientation vote (NormalOrientationVoteFilter) from a cached
 * bidirectional accumulation: two ray walks per point, then the consensus,
 * a fixed-radius neighbour sum per point. */
void
BM_OrientationVote(benchmark::State & state)
{
  const Phantom & phantom = GetPhantom(static_cast<std::size_t>(state.range(0)));
  ReleaseMaps();
  const auto mixed = MixedOrientation(phantom);
  auto       both = MakeAccumulationFilter(phantom, 0);
  both->SetInput(mixed);
  both->BidirectionalOn();
  both->Update();
  const auto * accumulation = both->GetOutput();
  const double voxels = static_cast<double>(accumulation->GetLargestPossibleRegion().GetNumberOfPixels());
  const auto   last = TimePointSetFilter(state, phantom, voxels, StageMemory{ 1, 48 }, [&]() {
    auto filter = itk::NormalOrientationVoteFilter<PointSetType, AccumulationImageType>::New();
    filter->SetInput(mixed);
    filter->SetAccumulationImage(accumulation);
    filter->SetMaximumRadius(phantom.MaximumRadius);
    filter->SetConsensusRadius(NeighbourRadius(phantom));
    return filter;
  });
  state.counters["flipped"] = static_cast<double>(last->GetNumberOfFlippedNormals());
}

/** The marching-cubes surface of the default Murray tree (seed 1, 229
 * branches, 0.5 mm voxels: 173 k faces), made once. */
const tubevote::testing::ITKMeshType *
MurraySurface()
{
  static const auto mesh = [] {
    tubevote::testing::MurrayTreeParameters p;
    p.Seed = 1;
    const auto mask = tubevote::testing::Voxelize(tubevote::testing::MakeMurrayTree(p), itk::Vector<double, 3>(0.5));
    return tubevote::testing::ToITKMesh(tubevote::testing::MakeMarchingCubesMesh(mask));
  }();
  return mesh;
}

// The inside of a closed surface at the mesh path's grid step (its mean
// edge, 0.40 mm here): TriangleMeshToInsideMaskImageFilter (argument 0, with
// the closedness test it runs first) against ITK's
// TriangleMeshToBinaryImageFilter on the same grid (argument 1).
void
BM_InsideMask(benchmark::State & state)
{
  const auto * mesh = MurraySurface();
  const double h = 0.404;
  using MaskType = itk::Image<unsigned char, 3>;
  using Ours = itk::TriangleMeshToInsideMaskImageFilter<tubevote::testing::ITKMeshType, MaskType>;
  auto         ours = Ours::New();
  ours->SetInput(mesh);
  ours->SetSpacing(h);
  const auto size = ours->ComputeOutputSize();
  for (auto _ : state)
  {
    if (state.range(0) == 0)
    {
      benchmark::DoNotOptimize(Ours::IsClosed(mesh));
      ours->Modified();
      ours->Update();
    }
    else
    {
      using ITKFilter = itk::TriangleMeshToBinaryImageFilter<tubevote::testing::ITKMeshType, MaskType>;
      auto itkFilter = ITKFilter::New();
      itkFilter->SetInput(const_cast<tubevote::testing::ITKMeshType *>(mesh)); // ITK 5.2 takes a non-const mesh
      ITKFilter::SpacingType spacing;
      spacing.Fill(h);
      itkFilter->SetSpacing(spacing);
      itkFilter->SetOrigin(ours->GetOutput()->GetOrigin());
      itkFilter->SetSize(size);
      itkFilter->SetInsideValue(1);
      itkFilter->SetOutsideValue(0);
      itkFilter->Update();
    }
  }
  state.counters["faces"] = static_cast<double>(mesh->GetNumberOfCells());
  state.counters["voxels"] = static_cast<double>(size[0] * size[1] * size[2]);
}

void
PipelineArguments(benchmark::internal::Benchmark * b)
{
  b->ArgNames({ "points", "work_units" });
  for (const int64_t points : { 100000, 1000000 })
  {
    for (const int64_t units : { 0, 1 })
    {
      b->Args({ points, units });
    }
  }
  b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
}
} // namespace

BENCHMARK(BM_Accumulation)->Apply(PipelineArguments);
BENCHMARK(BM_Confidence)->Apply(PipelineArguments);
BENCHMARK(BM_AccumulationConfidence)->Apply(PipelineArguments);
BENCHMARK(BM_GraphExtraction)->Apply(PipelineArguments);
BENCHMARK(BM_NormalSmoothing)->Apply(PipelineArguments);
BENCHMARK(BM_OrientationVote)->Apply(PipelineArguments);
BENCHMARK(BM_InsideMask)->ArgName("itk")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
BENCHMARK(BM_RayTraversal)
  ->ArgNames({ "points", "visitor" })
  ->ArgsProduct({ { 1000000 }, { 0, 1, 2, 3 } })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime()
  ->MeasureProcessCPUTime();

BENCHMARK_MAIN();
