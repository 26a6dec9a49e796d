/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  Issue 22, point 6 (i): RunPipeline run 1,000 times in one process holds
 *  its resident memory flat. A short cylinder mesh (a few ms a run); the
 *  resident set (/proc/self/statm) after 50 warm-up runs and after 1,000
 *  may differ by at most 5 %, and every run gives the first run's graph.
 *=========================================================================*/
#include "tvAddressSanitizer.h"
#include "tvPipeline.h"

#include "tvTriangleMesh.h"
#include "tvTubeTree.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iomanip>
#include <iostream>

#include <unistd.h>

namespace
{
using namespace tubevote;

double
ResidentBytes()
{
  std::ifstream statm("/proc/self/statm");
  double        size = 0.0, resident = 0.0;
  statm >> size >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE));
}
} // namespace

// AddressSanitizer keeps freed blocks in its quarantine and never returns
// them, so the resident set grows until the quarantine is full whatever the
// program does: 126 -> 443 MB over these runs (tvAddressSanitizer.h).
TEST(PipelineSoak, ThousandRunsHoldResidentMemoryFlat)
{
#ifdef TUBEVOTE_ASAN
  GTEST_SKIP() << "AddressSanitizer's quarantine holds freed memory; LSan checks the leaks in this build";
#endif
  tubevote::testing::MeshOptions options;
  options.EdgeLength = 0.5;
  const auto mesh = tubevote::testing::ToITKMesh(
    tubevote::testing::MakeTubeMesh(tubevote::testing::TubeTree::MakeCylinder(8.0, 1.0), options));
  PipelineParameters p;
  p.rmax = 1.5;
  const PipelineInput input = MakeMeshInput(mesh, "cylinder.off");
  const auto          first = RunPipeline(input, p);
  ASSERT_GT(first.graph->GetNumberOfVertices(), 2u);
  const auto vertices = first.graph->GetNumberOfVertices();
  double     afterWarmUp = 0.0;
  for (int run = 1; run < 1000; ++run)
  {
    const auto result = RunPipeline(input, p);
    ASSERT_EQ(result.graph->GetNumberOfVertices(), vertices) << "run " << run;
    if (run == 50)
      afterWarmUp = ResidentBytes();
  }
  const double atEnd = ResidentBytes();
  std::cout << std::fixed << std::setprecision(2) << "resident after 50 runs: " << afterWarmUp / 1e6
            << " MB, after 1000: " << atEnd / 1e6 << " MB ("
            << 100.0 * (atEnd - afterWarmUp) / afterWarmUp << " %)\n";
  EXPECT_LE(atEnd, 1.05 * afterWarmUp);
}
