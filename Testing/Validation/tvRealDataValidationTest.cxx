/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  Validation on real data (issues 4 and 5; Documentation/Validation.md).
 *  Each test runs the tubevote executable on a file of ../shared/data
 *  (env TUBEVOTE_SHARED_DATA, set by CTest) and compares its centerline.json
 *  with the reference centerline, or checks the expected topology. A test
 *  skips when the data folder or one of its files is absent. Thresholds are
 *  the floors of the issues; the measured figures are in Validation.md.
 *=========================================================================*/
#include "itkCenterlineGraphMeasurements.h"
#include "tvCenterlineGraphIO.h"
#include "tvCommandRunner.h"
#include "tvValidationCompare.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>
#include <unistd.h>

namespace
{
namespace fs = std::filesystem;
using tubevote::validation::Comparison;
using tubevote::validation::CompareOptions;
using tubevote::testing::CommandOptions;
using tubevote::testing::CommandResult;
using tubevote::testing::RunCommand;

/** The shared data folder, or "" when TUBEVOTE_SHARED_DATA is unset or absent. */
std::string
DataFolder()
{
  const char * env = std::getenv("TUBEVOTE_SHARED_DATA");
  if (env == nullptr || !fs::is_directory(env))
    return std::string();
  return env;
}

/** Path of <set>/<file> in the data folder, or "" when missing. */
std::string
DataFile(const std::string & set, const std::string & file)
{
  const std::string folder = DataFolder();
  if (folder.empty())
    return std::string();
  const fs::path p = fs::path(folder) / set / file;
  return fs::is_regular_file(p) ? p.string() : std::string();
}

#define REQUIRE_DATA(var, set, file)                                                                 \
  const std::string var = DataFile(set, file);                                                        \
  if (var.empty())                                                                                   \
  {                                                                                                  \
    GTEST_SKIP() << "validation data " << set << "/" << file << " not found (TUBEVOTE_SHARED_DATA=" \
                 << (std::getenv("TUBEVOTE_SHARED_DATA") ? std::getenv("TUBEVOTE_SHARED_DATA") : "unset") << ")"; \
  }

/** The arguments as one line, for messages. */
std::string
Join(const std::vector<std::string> & arguments)
{
  std::string line;
  for (const auto & a : arguments)
    line += (line.empty() ? "" : " ") + a;
  return line;
}

/** Runs `tubevote centerline <input> <arguments> -q -o <fresh folder>` and
 * returns the graph of its centerline.json (nullptr on failure). Killed
 * after 280 s, before CTest's 300 s, so that the failure says so. */
itk::CenterlineGraph::Pointer
RunTubeVote(const std::string & name, const std::string & input, const std::vector<std::string> & arguments,
            double * seconds)
{
  const fs::path dir = fs::path(TUBEVOTE_VALIDATION_WORK_DIR) / (name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  std::vector<std::string> command = { TUBEVOTE_EXECUTABLE, "centerline", input };
  command.insert(command.end(), arguments.begin(), arguments.end());
  command.insert(command.end(), { "-q", "-o", dir.string() });
  const CommandResult r = RunCommand(command, CommandOptions{ 280.0 });
  *seconds = r.seconds;
  if (r.exitCode != 0)
  {
    ADD_FAILURE() << "command failed: " << Join(command) << "\n" << r;
    return nullptr;
  }
  auto graph = tubevote::ReadCenterlineGraphJSON((dir / "centerline.json").string());
  fs::remove_all(dir);
  return graph;
}

Comparison
CompareWith(const itk::CenterlineGraph & graph, const std::string & reference, const CompareOptions & options,
            const tubevote::validation::P3 & scale = { 1.0, 1.0, 1.0 })
{
  auto ref = tubevote::validation::ReadReference(reference);
  tubevote::validation::TransformReference(ref, scale);
  return tubevote::validation::Compare(graph, ref, options);
}
} // namespace

// 1. VMTK abdominal aorta, open-ended surface (wound inward: auto orientation).
TEST(RealData, AortaSurfaceMatchesVMTKCenterline)
{
  REQUIRE_DATA(mesh, "vmtk-test-data", "aorta-surface-open-ends.stl");
  REQUIRE_DATA(reference, "vmtk-test-data", "aorta-centerline.vtp");
  double     seconds = 0.0;
  const auto graph = RunTubeVote("aorta-mesh", mesh, { "--rmax", "9" }, &seconds);
  ASSERT_TRUE(graph);
  const Comparison c = CompareWith(*graph, reference, CompareOptions());
  std::cout << "aorta surface (" << seconds << " s): " << c << std::endl;
  EXPECT_GE(c.Recall, 0.90);
  EXPECT_GE(c.Precision, 0.90);
  EXPECT_LE(c.RadiusError, 0.15);
  EXPECT_EQ(c.Components, 1u);
  EXPECT_EQ(c.Junctions, 1u);
  EXPECT_EQ(c.Cycles, 0u);
}

// 2. gmsh cerebral arterial tree vs VMTK centerlines (8 polylines sharing trunks).
TEST(RealData, CerebralTreeMatchesVMTKCenterlines)
{
  REQUIRE_DATA(mesh, "gmsh-centerline-benchmarks", "cerebral.stl");
  REQUIRE_DATA(reference, "gmsh-centerline-benchmarks", "centerlinesCEREBRAL.vtk");
  double     seconds = 0.0;
  const auto graph = RunTubeVote("cerebral", mesh, { "--rmax", "3.5" }, &seconds);
  ASSERT_TRUE(graph);
  const Comparison c = CompareWith(*graph, reference, CompareOptions());
  std::cout << "cerebral (" << seconds << " s): " << c << std::endl;
  // Measured 0.984 / 0.982 with the surface centring and the clean-up at
  // tight bends (bridges as vertex chains, an end preferred, widening spurs
  // measured by their widest radius); issue 19's floor is F1 0.98.
  EXPECT_GE(c.Recall, 0.978);
  EXPECT_GE(c.Precision, 0.978);
  EXPECT_GE(2.0 * c.Precision * c.Recall / (c.Precision + c.Recall), 0.98);
  EXPECT_LE(c.RadiusError, 0.15);
}

// 3. CDCVAM partial scan of a log, wound inward: one straight axis, at the
// defaults (grid step = mean edge, 0.21 mm; normal smoothing r_max / 10) and
// on a coarser grid. The fine default grid follows the scan's noise a little
// more (tortuosity 1.08 against 1.05).
TEST(RealData, PartialScanSectionIsOneStraightAxis)
{
  REQUIRE_DATA(mesh, "cdcvam-samples", "sectionS0.1.off");
  using Arguments = std::vector<std::string>;
  for (const auto & run : { std::make_pair(Arguments{ "--rmax", "8" }, 1.10),
                            std::make_pair(Arguments{ "--rmax", "8", "--grid-step", "0.4" }, 1.05) })
  {
    SCOPED_TRACE(Join(run.first));
    double     seconds = 0.0;
    const auto graph = RunTubeVote("section", mesh, run.first, &seconds);
    ASSERT_TRUE(graph);
    const auto branches = itk::MeasureBranches(graph.GetPointer());
    std::cout << "section, " << Join(run.first) << " (" << seconds << " s): " << graph->GetNumberOfVertices()
              << " vertices, " << branches.size() << " branches, length " << graph->GetTotalLength() << std::endl;
    EXPECT_EQ(graph->GetNumberOfComponents(), 1u);
    EXPECT_EQ(graph->GetJunctions().size(), 0u);
    EXPECT_EQ(graph->GetEndpoints().size(), 2u);
    ASSERT_EQ(branches.size(), 1u);
    std::cout << "  tortuosity " << branches[0].Tortuosity << ", mean radius " << branches[0].MeanRadius << std::endl;
    EXPECT_LE(branches[0].Tortuosity, run.second);
    EXPECT_GE(branches[0].Length, 10.0); // the scan is 16.5 mm long
  }
}

// 4. CGAL trefoil knot tube: one closed loop.
TEST(RealData, KnotIsOneClosedLoop)
{
  REQUIRE_DATA(mesh, "cgal-debian-data", "knot1.off");
  double     seconds = 0.0;
  const auto graph = RunTubeVote("knot", mesh, { "--rmax", "0.12" }, &seconds);
  ASSERT_TRUE(graph);
  std::cout << "knot (" << seconds << " s): " << graph->GetNumberOfVertices() << " vertices, length "
            << graph->GetTotalLength() << ", " << graph->GetNumberOfCycles() << " cycles" << std::endl;
  EXPECT_EQ(graph->GetNumberOfComponents(), 1u);
  EXPECT_EQ(graph->GetNumberOfCycles(), 1u);
  EXPECT_EQ(graph->GetEndpoints().size(), 0u);
  // A polyline through vertices every 3 grid steps cuts the curves: 4.4 for about 4.9.
  EXPECT_GT(graph->GetTotalLength(), 4.0);
  EXPECT_LT(graph->GetTotalLength(), 5.5);
}

// 5. Hemibrain neuron: holed mesh vs SWC skeleton (both in 8-nm voxel units,
// identity transform). The mesh is coarser than the neurites (median edge 66
// units, median radius 18), so the paper's mean-edge grid (71 units) cannot
// reach the floor (recall 0.28); a 10-unit grid does. Its box is 8e9 voxels,
// of which the rays and the graph touch a small part (2.4 GB peak): the run
// estimate, which counts the lazy maps in full, needs --max-memory, and the
// maps (100 GB of zeros to compress) are skipped. About 6 s in Release. See
// Documentation/Validation.md, case 5.
TEST(RealData, NeuronMeshMatchesSkeleton)
{
  REQUIRE_DATA(mesh, "navis-hemibrain", "754534424.ply");
  REQUIRE_DATA(reference, "navis-hemibrain", "754534424.swc");
  double     seconds = 0.0;
  const auto graph = RunTubeVote(
    "neuron", mesh, { "--rmax", "60", "--grid-step", "10", "--orientation", "winding", "--max-memory", "200G", "--no-maps" },
    &seconds);
  ASSERT_TRUE(graph);
  CompareOptions o;
  o.Tolerance = 1.0;
  o.PrecisionTolerance = 1.0;
  const Comparison c = CompareWith(*graph, reference, o);
  std::cout << "neuron (" << seconds << " s): " << c << std::endl;
  EXPECT_GE(c.Recall, 0.80);
  EXPECT_GE(c.Precision, 0.80);
  // One surface piece, one neuron: its fragments are joined (issue 19's
  // floor is 10; measured 4, 108 before CenterlineGraphSurfaceBridgingFilter).
  EXPECT_LE(c.Components, 10u);
}

// 6. Chaste airway tree: synthetic mask (volume path) vs the SWC tree.
TEST(RealData, AirwayMaskMatchesTree)
{
  REQUIRE_DATA(mask, "chaste-lung-airways", "airway_mask_0.5mm.nrrd");
  REQUIRE_DATA(reference, "chaste-lung-airways", "TestSubject002MajorAirways.swc");
  double     seconds = 0.0;
  const auto graph = RunTubeVote("airways", mask, { "--rmax", "10", "--min-length", "20" }, &seconds);
  ASSERT_TRUE(graph);
  CompareOptions o;
  o.Tolerance = 1.0;
  o.PrecisionTolerance = 1.0;
  o.MinimumRadius = 1.0;
  const Comparison c = CompareWith(*graph, reference, o);
  std::cout << "airways (" << seconds << " s): " << c << std::endl;
  EXPECT_GE(c.Recall, 0.85);
  EXPECT_LE(c.RadiusError, 0.20);
  EXPECT_EQ(c.Components, 1u);
}

// 7. VMTK aorta level set (volume path). The image grid has direction
// (-1,-1,1), so ITK's physical (LPS) frame is the RAS frame of the reference
// with x and y negated: the reference is mapped by (-1,-1,1).
TEST(RealData, AortaLevelSetMatchesVMTKCenterline)
{
  REQUIRE_DATA(volume, "vmtk-test-data", "aorta-final-levelset.mha");
  REQUIRE_DATA(reference, "vmtk-test-data", "aorta-centerline.vtp");
  double     seconds = 0.0;
  const auto graph =
    RunTubeVote("aorta-levelset", volume, { "--threshold", "0", "--inside", "below", "--rmax", "9" }, &seconds);
  ASSERT_TRUE(graph);
  const Comparison c = CompareWith(*graph, reference, CompareOptions(), { -1.0, -1.0, 1.0 });
  std::cout << "aorta level set (" << seconds << " s): " << c << std::endl;
  EXPECT_GE(c.Recall, 0.90);
  EXPECT_GE(c.Precision, 0.90);
  EXPECT_LE(c.RadiusError, 0.15);
  EXPECT_EQ(c.Components, 1u);
  EXPECT_EQ(c.Junctions, 1u);
}
