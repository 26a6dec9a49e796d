/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// The memory estimate of a volume run against its measured peak (issue 20):
// on a sparse mask (a thin tube across a large box, whose rays cross a small
// part of the lazily mapped maps) and a dense one (parallel tubes filling
// their box), RunPipeline runs in a child process that reports the estimate
// and its own peak resident size (VmHWM); the estimate is at least the peak
// and at most 1.5 x the peak. A budget below the estimate is refused before
// the vote allocates its maps. The same on a sparse closed mesh, whose vote
// derives its own grid. The estimate's page counts equal the pages the vote
// touches.

#include "tvAddressSanitizer.h"
#include "tvMemoryBudget.h"
#include "tvPredicateMask.h"
#include "tvPipeline.h"
#include "tvTriangleMesh.h"
#include "tvTubeTree.h"
#include "tvUsageError.h"

#include "itkAccumulationConfidenceImageFilter.h"
#include "itkMultiThreaderBase.h"
#include "itkNormalAccumulationImageFilter.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <set>

namespace
{
using namespace tubevote;
using Point = itk::Point<double, 3>;

/** A volume input given as its mask (MakeMaskVolumeInput's form): `size`
 * voxels of 0.5 mm, 1 where inside(p), background on the border. */
PipelineInput
MakeMaskInput(const itk::Size<3> & size, const std::function<bool(const Point &)> & inside)
{
  ForegroundMaskImageType::SpacingType spacing;
  spacing.Fill(0.5);
  const auto mask = tubevote::testing::MakePredicateMask(size, spacing, inside);
  PipelineInput input;
  input.kind = PipelineInputKind::Volume;
  input.name = "mask";
  input.grid = VolumeImageType::New();
  input.grid->CopyInformation(mask);
  input.grid->SetRegions(mask->GetLargestPossibleRegion());
  input.mask = mask;
  return input;
}

struct Measured
{
  double estimate{ 0.0 };
  double peak{ 0.0 };
  int    refused{ 0 };
};

/** Builds the input and runs the pipeline in a child process (a fresh
 * VmHWM); returns its estimate and peak, or refused = 1 when the budget
 * refused the run (then peak is the peak at the refusal). */
Measured
MeasureInChild(const std::function<PipelineInput()> & makeInput, double budget)
{
  int fds[2];
  if (pipe(fds) != 0)
    return {};
  const pid_t child = fork();
  if (child == 0)
  {
    close(fds[0]);
    Measured m;
    try
    {
      const PipelineInput input = makeInput();
      PipelineParameters  p;
      p.keepMaps = false;
      p.memoryBudget = budget;
      if (input.kind == PipelineInputKind::Mesh)
      {
        p.rmax = 2.5;
        p.gridStep = 0.2;
      }
      const PipelineResult result = RunPipeline(input, p);
      m.estimate = result.summary.estimatedPeakBytes;
    }
    catch (const UsageError &)
    {
      m.refused = 1;
    }
    double current = 0.0;
    ResidentBytes(current, m.peak);
    (void)!write(fds[1], &m, sizeof(m));
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  Measured m;
  const bool complete = read(fds[0], &m, sizeof(m)) == static_cast<ssize_t>(sizeof(m));
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(complete && WIFEXITED(status) && WEXITSTATUS(status) == 0);
  return m;
}

/** A tube of radius 2 mm along the diagonal of a 320 x 320 x 320 box:
 * the rays cross a few percent of the maps' pages. */
PipelineInput
SparseInput()
{
  return MakeMaskInput({ { 320, 320, 320 } }, [](const Point & p) {
    const double t = (p[0] + p[1] + p[2]) / 3.0;
    return std::hypot(std::hypot(p[0] - t, p[1] - t), p[2] - t) < 2.0;
  });
}

/** Nine parallel tubes of radius 4 mm, 12 mm apart, filling an 80 x 80 x
 * 100 box: the rays cross nearly every page of the maps. */
PipelineInput
DenseInput()
{
  return MakeMaskInput({ { 80, 80, 100 } }, [](const Point & p) {
    bool inside = false;
    for (const double x : { 8.0, 20.0, 32.0 })
      for (const double y : { 8.0, 20.0, 32.0 })
        inside = inside || std::hypot(p[0] - x, p[1] - y) < 4.0;
    return inside;
  });
}

/** A tube of radius 2 mm and 120 mm along the diagonal of its box, as a
 * closed mesh (edges 0.5 mm), voted on a 0.2 mm grid of 350^3 voxels: the
 * full maps would be 0.7 GB, the rays cross under 2 % of their pages. */
PipelineInput
SparseMeshInput()
{
  using namespace tubevote::testing;
  const double      d = 1.0 / std::sqrt(3.0);
  MeshOptions       options;
  options.EdgeLength = 0.5;
  return MakeMeshInput(ToITKMesh(MakeTubeMesh(TubeTree::MakeCylinder(120.0, 2.0, TubeTree::MakeVector(d, d, d)), options)),
                       "tube.off");
}

/** The estimate of a run against its measured peak: at least, and within 1.5 x. */
void
ExpectEstimateBoundsThePeak(const char * name, const std::function<PipelineInput()> & makeInput)
{
#ifdef TUBEVOTE_ASAN
  // The estimate is of the program; under ASan the peak is the sanitizer's
  // (121.5 MB against an estimate of 89.7 MB on the dense mask).
  GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine inflate the peak; the Release build measures it";
#endif
  const Measured m = MeasureInChild(makeInput, 0.0);
  ASSERT_EQ(m.refused, 0);
  std::printf("%s: estimate %.1f MB, peak %.1f MB, ratio %.3f\n", name, m.estimate / 1048576.0, m.peak / 1048576.0,
              m.estimate / m.peak);
  EXPECT_GE(m.estimate, m.peak) << name;
  EXPECT_LE(m.estimate, 1.5 * m.peak) << name;
}

TEST(MemoryBudget, EstimateBoundsThePeakOfASparseMask)
{
  ExpectEstimateBoundsThePeak("sparse", SparseInput); // measured: 1.00
}

TEST(MemoryBudget, EstimateBoundsThePeakOfADenseMask)
{
  ExpectEstimateBoundsThePeak("dense", DenseInput); // measured: 1.22-1.24
}

TEST(MemoryBudget, EstimateBoundsThePeakOfASparseMesh)
{
  ExpectEstimateBoundsThePeak("sparse mesh", SparseMeshInput);
}

/** The helix's grid: 120 x 110 x 140 voxels of 0.5 mm (geometry only). */
itk::ImageBase<3>::Pointer
HelixGrid()
{
  auto grid = itk::ImageBase<3>::New();
  grid->SetRegions(itk::Size<3>{ { 120, 110, 140 } });
  itk::ImageBase<3>::SpacingType spacing;
  spacing.Fill(0.5);
  grid->SetSpacing(spacing);
  return grid;
}

/** Points on a helix of radius 3 mm about a tilted axis, normals towards
 * the axis: rays on a 0.5 mm grid of 120 x 110 x 140 voxels. */
itk::OrientedPointSet3::Pointer
HelixPoints(std::size_t n)
{
  auto points = itk::OrientedPointSet3::New();
  for (std::size_t i = 0; i < n; ++i)
  {
    const double t = 0.37 * static_cast<double>(i);
    const double z = 5.0 + 50.0 * static_cast<double>(i) / static_cast<double>(n);
    const double cx = 30.0 + 0.2 * z, cy = 27.0 - 0.1 * z;
    itk::OrientedPointSet3::PointType             p;
    itk::OrientedPointSet3::PixelType             normal;
    p[0] = static_cast<float>(cx + 3.0 * std::cos(t));
    p[1] = static_cast<float>(cy + 3.0 * std::sin(t));
    p[2] = static_cast<float>(z);
    normal[0] = static_cast<float>(-std::cos(t));
    normal[1] = static_cast<float>(-std::sin(t));
    normal[2] = 0.0f;
    points->SetPoint(i, p);
    points->SetPointData(i, normal);
  }
  return points;
}

TEST(MemoryBudget, TouchedMapBytesCountsThePagesTheVoteTouches)
{
  // The accumulation's pages and the pages of the rays' maxima, counted by
  // the vote itself, against the estimate: equal.
  const auto points = HelixPoints(3000);
  const auto grid = HelixGrid();
  const double rmax = 4.0;
  using Accumulation = itk::NormalAccumulationImageFilter<itk::OrientedPointSet3>;
  auto accumulation = Accumulation::New();
  accumulation->SetInput(points);
  accumulation->SetMaximumRadius(rmax);
  accumulation->SetOutputParametersFromImage(grid);
  using Confidence = itk::AccumulationConfidenceImageFilter<itk::OrientedPointSet3>;
  auto confidence = Confidence::New();
  confidence->SetPointSet(points);
  confidence->SetAccumulationImage(accumulation->GetOutput());
  confidence->SetMaximumRadius(rmax);
  confidence->Update();
  const double dacc = accumulation->GetEffectiveAccumulationDistance();
  ASSERT_FALSE(Accumulation::MapsHugePages(3000.0, false, dacc, 0.5, 120.0 * 110.0 * 140.0)); // 4 KiB pages

  const auto *          acc = accumulation->GetOutput()->GetBufferPointer();
  const std::size_t     voxels = accumulation->GetOutput()->GetLargestPossibleRegion().GetNumberOfPixels();
  std::set<std::size_t> accumulationPages, maximaPages;
  for (std::size_t v = 0; v < voxels; ++v)
    if (acc[v] != 0)
      accumulationPages.insert(v / 1024);
  std::size_t found = 0;
  for (const auto & m : confidence->GetRayMaxima())
    if (m.Offset >= 0)
    {
      maximaPages.insert(static_cast<std::size_t>(m.Offset) / 1024);
      ++found;
    }
  ASSERT_GT(found, 2900u);
  ASSERT_LT(maximaPages.size(), accumulationPages.size() / 2); // the maxima gather near the axis (101 of 242)
  const double expected = 4096.0 * (static_cast<double>(accumulationPages.size()) + 3.0 * maximaPages.size());
  EXPECT_EQ(TouchedMapBytes(points, *grid, dacc, false), expected);
  // One walk before the vote: the accumulation exactly, the maxima bounded;
  // the vote's own maxima then complete the same figure.
  const TouchedMapBound bound = BoundTouchedMapBytes(points, *grid, dacc);
  EXPECT_EQ(bound.accumulationBytes, 4096.0 * static_cast<double>(accumulationPages.size()));
  EXPECT_GE(bound.Bytes(), expected);
  EXPECT_LE(bound.Bytes(), 4.0 * bound.accumulationBytes);
  const auto & maxima = confidence->GetRayMaxima();
  EXPECT_EQ(bound.accumulationBytes + RayMaximaMapBytes(maxima.data(), maxima.size(), *grid), expected);
  // Bidirectional (the orientation vote): the accumulation only.
  auto both = Accumulation::New();
  both->SetInput(points);
  both->SetMaximumRadius(rmax);
  both->SetOutputParametersFromImage(grid);
  both->SetBidirectional(true);
  both->Update();
  std::size_t bothPages = 0;
  const auto * b = both->GetOutput()->GetBufferPointer();
  for (std::size_t page = 0; page * 1024 < voxels; ++page)
    bothPages += std::any_of(b + page * 1024, b + std::min(voxels, (page + 1) * 1024), [](uint32_t c) { return c != 0; });
  EXPECT_EQ(TouchedMapBytes(points, *grid, dacc, true), 4096.0 * static_cast<double>(bothPages));
}

TEST(MemoryBudget, TouchedMapBytesDoesNotDependOnTheThreadCount)
{
  const auto points = HelixPoints(20000);
  const auto grid = HelixGrid();
  const auto threads = itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
  const double one = TouchedMapBytes(points, *grid, 4.8, false);
  for (const unsigned t : { 2u, 5u })
  {
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(t);
    EXPECT_EQ(TouchedMapBytes(points, *grid, 4.8, false), one) << t << " threads";
  }
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
}

TEST(MemoryBudget, ABudgetJustAboveTheEstimateRuns)
{
  // The check first takes a bound of the maxima maps (up to 3 pages per
  // accumulation page); where that does not fit, the exact count decides,
  // so a budget 5 % above the estimate still runs, with the same estimate
  // (up to the resident size the child starts with). On the dense mask the
  // bound is 8 % above the estimate: the exact count decides there.
  for (const auto & makeInput : { std::function<PipelineInput()>(SparseInput), std::function<PipelineInput()>(DenseInput) })
  {
    const Measured full = MeasureInChild(makeInput, 0.0);
    ASSERT_EQ(full.refused, 0);
    const Measured tight = MeasureInChild(makeInput, 1.05 * full.estimate);
    EXPECT_EQ(tight.refused, 0);
    EXPECT_NEAR(tight.estimate, full.estimate, 0.1 * full.estimate);
  }
}

TEST(MemoryBudget, RefusedRunNeverAllocatesTheMaps)
{
  // The dense run's estimate, less 10 %: refused, and the peak at the
  // refusal stays below the run's, which the maps raise.
  const Measured full = MeasureInChild(DenseInput, 0.0);
  ASSERT_EQ(full.refused, 0);
  const Measured refused = MeasureInChild(DenseInput, 0.9 * full.estimate);
  EXPECT_EQ(refused.refused, 1);
  EXPECT_LT(refused.peak, full.peak);
}
} // namespace
