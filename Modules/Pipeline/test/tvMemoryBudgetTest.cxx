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
// the vote allocates its maps.

#include "tvAddressSanitizer.h"
#include "tvMemoryBudget.h"
#include "tvPipeline.h"
#include "tvUsageError.h"

#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>

namespace
{
using namespace tubevote;
using Point = itk::Point<double, 3>;

/** A volume input given as its mask (MakeMaskVolumeInput's form): `size`
 * voxels of 0.5 mm, 1 where inside(p), background on the border. */
PipelineInput
MakeMaskInput(const itk::Size<3> & size, const std::function<bool(const Point &)> & inside)
{
  auto mask = ForegroundMaskImageType::New();
  mask->SetRegions(size);
  ForegroundMaskImageType::SpacingType spacing;
  spacing.Fill(0.5);
  mask->SetSpacing(spacing);
  mask->Allocate(true);
  for (itk::ImageRegionIteratorWithIndex<ForegroundMaskImageType> it(mask, mask->GetBufferedRegion()); !it.IsAtEnd();
       ++it)
  {
    const auto & idx = it.GetIndex();
    bool         border = false;
    for (int k = 0; k < 3; ++k)
      border = border || idx[k] == 0 || idx[k] + 1 == static_cast<itk::IndexValueType>(size[k]);
    Point p;
    mask->TransformIndexToPhysicalPoint(idx, p);
    it.Set(!border && inside(p) ? 1 : 0);
  }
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
  ExpectEstimateBoundsThePeak("dense", DenseInput); // measured: 1.37-1.38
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
