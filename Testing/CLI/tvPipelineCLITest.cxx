/*=========================================================================
 *  Issue 21: `tubevote centerline` is a front end of tubevote::RunPipeline.
 *  The graph of centerline.json (vertices, radii, labels, edges) equals the
 *  one RunPipeline returns on the same input, read the same way, bit for
 *  bit (the JSON keeps doubles exactly): a mesh (the bundled sample), a
 *  point cloud with normals, a binary mask and a label of a label map.
 *=========================================================================*/
#include "tvCenterlineGraphIO.h"
#include "tvCommandRunner.h"
#include "tvMeshIO.h"
#include "tvPipeline.h"
#include "tvPointCloudIO.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include "itkImageFileWriter.h"
#include "itkImageRegionIterator.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using tubevote::testing::TubeTree;

namespace
{
fs::path
Work(const std::string & name)
{
  const fs::path dir = fs::path(TUBEVOTE_PIPELINE_CLI_WORK_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/** Runs `tubevote centerline INPUT ARGS -o DIR/out --quiet`; returns its graph. */
itk::CenterlineGraph::Pointer
RunCLI(const std::string & input, const std::vector<std::string> & args, const fs::path & dir)
{
  std::vector<std::string> command = { TUBEVOTE_EXECUTABLE, "centerline", input };
  command.insert(command.end(), args.begin(), args.end());
  command.insert(command.end(), { "-o", (dir / "out").string(), "--quiet" });
  const auto r = tubevote::testing::RunCommand(command, tubevote::testing::CommandOptions{ 240.0 });
  EXPECT_EQ(r.exitCode, 0) << r;
  return tubevote::ReadCenterlineGraphJSON((dir / "out" / "centerline.json").string());
}

void
ExpectSameGraph(const itk::CenterlineGraph & cli, const itk::CenterlineGraph & pipeline)
{
  ASSERT_GT(cli.GetNumberOfVertices(), 0u);
  ASSERT_EQ(cli.GetNumberOfVertices(), pipeline.GetNumberOfVertices());
  ASSERT_EQ(cli.GetNumberOfEdges(), pipeline.GetNumberOfEdges());
  for (std::size_t i = 0; i < cli.GetNumberOfVertices(); ++i)
  {
    EXPECT_EQ(cli.GetVertex(i).Position, pipeline.GetVertex(i).Position) << "vertex " << i;
    EXPECT_EQ(cli.GetVertex(i).Radius, pipeline.GetVertex(i).Radius) << "vertex " << i;
    EXPECT_EQ(cli.GetVertex(i).Label, pipeline.GetVertex(i).Label) << "vertex " << i;
  }
  for (std::size_t e = 0; e < cli.GetNumberOfEdges(); ++e)
    EXPECT_EQ(cli.GetEdges()[e], pipeline.GetEdges()[e]) << "edge " << e;
}

using Mask = itk::Image<unsigned char, 3>;

void
WriteMask(const Mask * mask, const fs::path & path)
{
  auto writer = itk::ImageFileWriter<Mask>::New();
  writer->SetInput(mask);
  writer->SetFileName(path.string());
  writer->Update();
}

} // namespace

TEST(PipelineCLI, SampleMeshGraphEqualsRunPipeline)
{
  const fs::path          dir = Work("mesh");
  const std::string       sample = TUBEVOTE_SAMPLE_MESH;
  const auto mesh = tubevote::ReadTriangleMesh(sample);
  const auto input = tubevote::MakeMeshInput(mesh, sample);
  tubevote::PipelineParameters p;
  p.rmax = 4.8;
  ExpectSameGraph(*RunCLI(sample, { "--rmax", "4.8" }, dir), *tubevote::RunPipeline(input, p).graph);
}

TEST(PipelineCLI, PointCloudGraphEqualsRunPipeline)
{
  const fs::path dir = Work("cloud");
  const fs::path cloud = dir / "ybranch.xyz";
  const auto     make = tubevote::testing::RunCommand({ TVMAKEPHANTOM_EXECUTABLE, "ybranch", cloud.string() });
  ASSERT_EQ(make.exitCode, 0) << make;
  tubevote::PointCloudReadReport report;
  const auto                     points = tubevote::ReadPointCloud(cloud.string(), &report);
  const auto                     input = tubevote::MakePointCloudInput(points, report.hasNormals, cloud.string());
  ASSERT_TRUE(input.hasNormals);
  tubevote::PipelineParameters p;
  p.rmax = 3.0;
  ExpectSameGraph(*RunCLI(cloud.string(), { "--rmax", "3" }, dir), *tubevote::RunPipeline(input, p).graph);
}

TEST(PipelineCLI, MaskAndLabelGraphsEqualRunPipeline)
{
  const fs::path dir = Work("volume");
  itk::Vector<double, 3> spacing;
  spacing.Fill(0.4);
  const auto mask = tubevote::testing::Voxelize(TubeTree::MakeYBranch(), spacing);
  WriteMask(mask, dir / "ybranch.nrrd");
  tubevote::PipelineParameters p; // r_max estimated, as the CLI without --rmax
  ExpectSameGraph(*RunCLI((dir / "ybranch.nrrd").string(), {}, dir),
                  *tubevote::RunPipeline(tubevote::MakeVolumeInput(mask.GetPointer(), p, "ybranch.nrrd"), p).graph);

  // Label 4 of a label map: the same voxels, tagged.
  auto labels = Mask::New();
  labels->CopyInformation(mask);
  labels->SetRegions(mask->GetLargestPossibleRegion());
  labels->Allocate(true);
  itk::ImageRegionIterator<Mask> it(labels, labels->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
    it.Set(mask->GetPixel(it.GetIndex()) ? 4 : 0);
  WriteMask(labels, dir / "labels.nrrd");
  const fs::path labelDir = Work("label");
  p.label = 4.0;
  const auto cli = RunCLI((dir / "labels.nrrd").string(), { "--label", "4" }, labelDir);
  ExpectSameGraph(*cli, *tubevote::RunPipeline(tubevote::MakeVolumeInput(labels.GetPointer(), p, "labels.nrrd"), p).graph);
  EXPECT_EQ(cli->GetVertex(0).Label, 4);
}
