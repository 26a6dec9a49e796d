/*=========================================================================
 *  TubeVote: end-to-end tests of issue 8 through the tubevote binary.
 *  - a two-label map (labels 3 and 7) with --label all: one component per
 *    label, labels in centerline.json, branches.csv and components.csv;
 *  - the wood-knots mask (binary, 12 objects): 12 components, the tables,
 *    the summary, --reference-axis and --min-length.
 *=========================================================================*/
#include "itkImageFileWriter.h"
#include "itkImageRegionIterator.h"
#include "tvBranchTableIO.h"
#include "tvCommandRunner.h"
#include "tvVoxelize.h"
#include "tvWoodKnots.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
namespace fs = std::filesystem;
using namespace tubevote::testing;
using LabelImage = itk::Image<unsigned char, 3>;

fs::path
Work(const std::string & name)
{
  const fs::path dir = fs::path(TUBEVOTE_LABELS_WORK_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string
Slurp(const fs::path & path)
{
  std::ifstream     in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/** Runs `tubevote centerline ARGUMENTS` (killed after 240 s); returns the
 * exit code (-1: killed), stdout then stderr in `output`. */
int
RunTubeVote(const std::vector<std::string> & arguments, std::string & output)
{
  std::vector<std::string> command = { TUBEVOTE_EXECUTABLE, "centerline" };
  command.insert(command.end(), arguments.begin(), arguments.end());
  const CommandResult r = RunCommand(command, CommandOptions{ 240.0 });
  output = r.out + r.err + (r.timedOut ? "\n(timed out)\n" : "");
  return r.exitCode;
}

void
Write(const LabelImage * image, const fs::path & path)
{
  auto writer = itk::ImageFileWriter<LabelImage>::New();
  writer->SetInput(image);
  writer->SetFileName(path.string());
  writer->Update();
}

nlohmann::json
ReadJSON(const fs::path & path)
{
  return nlohmann::json::parse(Slurp(path));
}
} // namespace

TEST(LabelsCLI, LabelAllGivesOneComponentPerLabel)
{
  const auto dir = Work("two-labels");
  // Two straight tubes side by side, 12 mm apart: label 3 along z, label 7
  // along x; one explicit grid for both.
  const TubeTree a = TubeTree::MakeCylinder(30.0, 2.5, TubeTree::MakeVector(0, 0, 1), Point3(0.0));
  Point3         c;
  c[0] = 0.0;
  c[1] = 12.0;
  c[2] = 0.0;
  const TubeTree  b = TubeTree::MakeCylinder(24.0, 2.0, TubeTree::MakeVector(1, 0, 0), c);
  VoxelizeOptions options;
  options.Spacing.Fill(0.5);
  options.ExplicitGeometry = true;
  options.Origin[0] = -18.0;
  options.Origin[1] = -8.0;
  options.Origin[2] = -20.0;
  options.Size[0] = 73;
  options.Size[1] = 57;
  options.Size[2] = 81;
  const auto ma = Voxelize(a, options);
  const auto mb = Voxelize(b, options);
  auto       map = LabelImage::New();
  map->CopyInformation(ma);
  map->SetRegions(ma->GetLargestPossibleRegion());
  map->Allocate(true);
  itk::ImageRegionIterator<LabelImage> it(map, map->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const auto & idx = it.GetIndex();
    it.Set(ma->GetPixel(idx) ? 3 : (mb->GetPixel(idx) ? 7 : 0));
  }
  Write(map, dir / "labels.nrrd");

  std::string output;
  ASSERT_EQ(RunTubeVote({ (dir / "labels.nrrd").string(), "--label", "all", "-o", (dir / "out").string() }, output), 0)
    << output;
  EXPECT_NE(output.find("label 3:"), std::string::npos) << output;
  EXPECT_NE(output.find("label 7:"), std::string::npos) << output;
  EXPECT_NE(output.find("branches"), std::string::npos) << output;
  EXPECT_NE(output.find("length:"), std::string::npos) << output;

  const auto json = ReadJSON(dir / "out" / "centerline.json");
  ASSERT_EQ(json["components"].size(), 2u) << json["components"].dump();
  std::set<int> labels;
  for (const auto & comp : json["components"])
    labels.insert(comp["label"].get<int>());
  EXPECT_EQ(labels, (std::set<int>{ 3, 7 }));
  for (const auto & v : json["vertices"])
    EXPECT_TRUE(v["label"] == 3 || v["label"] == 7);
  EXPECT_EQ(json["extraction"]["labels"], 2.0);

  const auto branches = tubevote::ReadBranchTableCSV((dir / "out" / "branches.csv").string());
  ASSERT_EQ(branches.size(), json["branchMeasurements"].size());
  ASSERT_GE(branches.size(), 2u);
  for (const auto & row : branches)
  {
    const double expectedAngle = row.Label == 3 ? 0.0 : 90.0; // label 3 along z, 7 along x
    EXPECT_NEAR(row.AngleToReferenceAxis, expectedAngle, 5.0) << "label " << row.Label;
  }
  const auto components = tubevote::ReadComponentTableCSV((dir / "out" / "components.csv").string());
  ASSERT_EQ(components.size(), 2u);
  for (const auto & comp : components)
  {
    const double truth = comp.Label == 3 ? 30.0 : 24.0;
    EXPECT_GT(comp.TotalLength, 0.7 * truth);
    EXPECT_LT(comp.TotalLength, 1.05 * truth);
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "label-3" / "centerline.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "label-7" / "centerline.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "centerline.vtp"));
}

TEST(LabelsCLI, WoodKnotsMaskGivesOneComponentPerKnot)
{
  const auto            dir = Work("knots");
  std::vector<WoodKnot> knots;
  const TubeTree        tree = MakeWoodKnots(WoodKnotsParameters(), knots);
  itk::Vector<double, 3> spacing;
  spacing.Fill(1.25);
  Write(Voxelize(tree, spacing, itk::Matrix<double, 3, 3>::GetIdentity(), 4.0), dir / "knots.nrrd");

  std::string output;
  ASSERT_EQ(
    RunTubeVote({ (dir / "knots.nrrd").string(), "-o", (dir / "out").string(), "--reference-axis", "0,0,2" }, output), 0)
    << output;
  EXPECT_NE(output.find("components:  12 out"), std::string::npos) << output;
  const auto json = ReadJSON(dir / "out" / "centerline.json");
  EXPECT_EQ(json["components"].size(), 12u);
  EXPECT_EQ(json["extraction"]["outputComponents"], 12.0);
  EXPECT_EQ(json["extraction"]["gapsBridged"], 0.0);
  const auto rows = tubevote::ReadBranchTableCSV((dir / "out" / "branches.csv").string());
  ASSERT_EQ(rows.size(), json["branchMeasurements"].size());
  // Every knot's longest branch has an insertion angle in the phantom's range.
  std::vector<const itk::BranchMeasurement *> longest(12, nullptr);
  for (const auto & r : rows)
    if (r.ComponentId < 12 && (!longest[r.ComponentId] || r.Length > longest[r.ComponentId]->Length))
      longest[r.ComponentId] = &r;
  for (const auto * r : longest)
  {
    ASSERT_NE(r, nullptr);
    EXPECT_GT(r->AngleToReferenceAxis, 45.0); // 50..80 in the phantom, +-5 (the 3-degree check is Sources.WoodKnots)
    EXPECT_LT(r->AngleToReferenceAxis, 85.0);
  }

  // --min-length 70: the knots shorter than 70 mm are dropped and reported.
  ASSERT_EQ(
    RunTubeVote({ (dir / "knots.nrrd").string(), "-o", (dir / "short").string(), "--min-length", "70" }, output), 0)
    << output;
  const auto pruned = ReadJSON(dir / "short" / "centerline.json");
  const double dropped = pruned["extraction"]["componentsDroppedByLength"].get<double>();
  EXPECT_GT(dropped, 0.0);
  EXPECT_EQ(pruned["components"].size() + static_cast<std::size_t>(dropped), 12u);
  for (const auto & comp : pruned["components"])
    EXPECT_GE(comp["totalLength"].get<double>(), 70.0);
  EXPECT_NE(output.find("shorter than 70.000 mm"), std::string::npos) << output;
}
