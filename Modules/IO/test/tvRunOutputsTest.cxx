/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *
 *  MakeRunMetadata / WriteRunFiles / WriteRunMaps (the output folder of a
 *  run, shared by the CLI and the Python package) and BuildPointCloud.
 *  The CLI's files are compared byte for byte with the Python package's in
 *  Python/tests (test_same_graph_and_files_as_cli_*).
 *=========================================================================*/
#include "tvCenterlineGraphIO.h"
#include "tvIOTestUtilities.h"
#include "tvPointCloudIO.h"
#include "tvRunOutputs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace
{
/** A cylinder of radius 3 mm along z, 20 mm long, with outward normals. */
void
CylinderCloud(std::vector<std::array<double, 3>> & points, std::vector<std::array<double, 3>> & normals)
{
  for (int k = 0; k < 50; ++k)
  {
    for (int j = 0; j < 40; ++j)
    {
      const double t = 2.0 * M_PI * j / 40.0;
      points.push_back({ 3.0 * std::cos(t), 3.0 * std::sin(t), 0.4 * k });
      normals.push_back({ std::cos(t), std::sin(t), 0.0 });
    }
  }
}
} // namespace

TEST(RunOutputs, WritesTheOutputFolderOfARun)
{
  std::vector<std::array<double, 3>> points, normals;
  CylinderCloud(points, normals);
  const auto                     cloud = tubevote::BuildPointCloud(points, normals, "cloud");
  tubevote::PipelineParameters   parameters;
  parameters.rmax = 5.0;
  parameters.cleanup = false;
  parameters.minLength = 7.0;
  parameters.startRule = tubevote::GraphStartRule::MaximumRadius;
  const auto input = tubevote::MakePointCloudInput(cloud.GetPointer(), true, "cloud");
  const auto run = tubevote::RunPipeline(input, parameters);
  ASSERT_GT(run.graph->GetNumberOfVertices(), 2u);

  const auto meta = tubevote::MakeRunMetadata(run, parameters, "cloud.xyz");
  EXPECT_EQ(meta.textParameters[0].second, "cloud.xyz");
  EXPECT_EQ(meta.textParameters[1].second, "auto");
  EXPECT_EQ(meta.textParameters[2].second, "radius");
  EXPECT_EQ(meta.textParameters[3].second, "off");
  EXPECT_EQ(meta.numericParameters[0].second, run.summary.rmax);
  EXPECT_EQ(meta.extraction[5].first, "minimumComponentLength");
  EXPECT_EQ(meta.extraction[5].second, 0.0); // no clean-up: no length limit

  tubevote::testing::TempDir dir;
  const std::string          folder = dir.Path().string();
  tubevote::RunOutputPaths   paths;
  paths.thickness = folder + "/thickness.vtp";
  paths.graphVTP = { folder + "/centerline.vtp", folder + "/model.vtp" };
  paths.json = folder + "/centerline.json";
  paths.markups = { folder + "/centerline.mrk.json" };
  paths.swc = folder + "/centerline.swc";
  paths.branches = folder + "/branches.csv";
  paths.components = folder + "/components.csv";
  tubevote::WriteRunFiles(input, run, meta, paths);
  for (const char * name : { "thickness.vtp", "centerline.vtp", "model.vtp", "centerline.json", "centerline.mrk.json",
                             "centerline.swc", "branches.csv", "components.csv" })
  {
    EXPECT_TRUE(std::filesystem::exists(folder + "/" + name)) << name;
  }
  const auto back = tubevote::ReadCenterlineGraphJSON(paths.json);
  EXPECT_EQ(back->GetNumberOfVertices(), run.graph->GetNumberOfVertices());
  EXPECT_EQ(back->GetNumberOfEdges(), run.graph->GetNumberOfEdges());

  tubevote::WriteRunMaps(run.maps, nullptr, folder + "/accumulation.nrrd", "", folder + "/radius.nrrd");
  EXPECT_TRUE(std::filesystem::exists(folder + "/accumulation.nrrd"));
  EXPECT_FALSE(std::filesystem::exists(folder + "/confidence.nrrd")); // empty path: skipped
  EXPECT_TRUE(std::filesystem::exists(folder + "/radius.nrrd"));
}

TEST(RunOutputs, BuildPointCloudChecksLikeTheReader)
{
  std::vector<std::array<double, 3>> points, normals;
  CylinderCloud(points, normals);
  const auto cloud = tubevote::BuildPointCloud(points, {}, "cloud");
  EXPECT_EQ(cloud->GetNumberOfPoints(), points.size());
  normals.pop_back();
  EXPECT_THROW(tubevote::BuildPointCloud(points, normals, "cloud"), tubevote::InputError);
  EXPECT_THROW(tubevote::BuildPointCloud({}, {}, "cloud"), tubevote::InputError);
  points[3][1] = std::nan("");
  EXPECT_THROW(tubevote::BuildPointCloud(points, {}, "cloud"), tubevote::InputError);
}
