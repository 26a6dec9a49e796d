/*=========================================================================
 *  The segmented-volume path of `tubevote centerline` (issue 5), end to end
 *  on the real binary: voxelized phantoms on anisotropic (0.4, 0.5, 0.7 mm),
 *  rotated, shifted grids in .nrrd / .nii.gz / .mha, no --rmax (automatic
 *  estimate). The graph is checked in physical space against the phantom
 *  moved to where the image puts it; every map must cover the input (on its
 *  isotropic counterpart: an anisotropic volume votes at its finest spacing).
 *  Also --label on a two-label map, --threshold/--inside on a float level
 *  set, and --labelmap-out.
 *=========================================================================*/
#include "itkCenterlineGraph.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "tvCenterlineGraphIO.h"
#include "tvGraphMetrics.h"
#include "tvSlicerTestUtilities.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace tvtest;
using tubevote::testing::MaskImageType;
using tubevote::testing::Point3;
using tubevote::testing::TubeTree;
using tubevote::testing::Vector3;
using FloatImage = itk::Image<float, 3>;
using LabelImage = itk::Image<unsigned short, 3>;

namespace
{
itk::Vector<double, 3>
Anisotropic()
{
  itk::Vector<double, 3> s;
  s[0] = 0.4;
  s[1] = 0.5;
  s[2] = 0.7;
  return s;
}

/** Rz(30) Ry(-20) Rx(15): a proper rotation, no axis left aligned. */
itk::Matrix<double, 3, 3>
Rotation()
{
  const double a = 30.0 * M_PI / 180.0, b = -20.0 * M_PI / 180.0, c = 15.0 * M_PI / 180.0;
  itk::Matrix<double, 3, 3> z, y, x;
  z.SetIdentity();
  y.SetIdentity();
  x.SetIdentity();
  z[0][0] = std::cos(a); z[0][1] = -std::sin(a); z[1][0] = std::sin(a); z[1][1] = std::cos(a);
  y[0][0] = std::cos(b); y[0][2] = std::sin(b); y[2][0] = -std::sin(b); y[2][2] = std::cos(b);
  x[1][1] = std::cos(c); x[1][2] = -std::sin(c); x[2][1] = std::sin(c); x[2][2] = std::cos(c);
  return z * y * x;
}

Vector3
Offset()
{
  Vector3 o;
  o[0] = -37.5;
  o[1] = 12.25;
  o[2] = 104.0;
  return o;
}

TubeTree
Shifted(const TubeTree & tree, const Vector3 & offset)
{
  TubeTree moved;
  for (const auto & b : tree.GetBranches())
  {
    std::vector<Point3> points = b.Points;
    for (auto & p : points)
      p += offset;
    moved.AddBranch(points, b.Radii, b.Closed);
  }
  moved.SetExpectedTopology(tree.GetExpectedTopology());
  return moved;
}

/** The phantoms are scaled so the thinnest tube is >= ~4 voxels of the
 * coarsest spacing (0.7 mm) in radius: at 2-3 voxels per radius the method
 * itself (not the grid handling) drops to ~0.85 precision/recall at the
 * 0.5 r tolerance, with or without rotation. */
constexpr double YScale = 2.0;

TubeTree
ScaledY()
{
  TubeTree::YBranchParameters p;
  p.TrunkLength *= YScale;
  p.TrunkRadius *= YScale;
  p.DaughterLength *= YScale;
  p.DaughterRadius1 *= YScale;
  p.DaughterRadius2 *= YScale;
  return TubeTree::MakeYBranch(p);
}

TubeTree
ScaledTree(double s)
{
  TubeTree::BinaryTreeParameters p;
  for (auto & r : p.LevelRadii)
    r *= s;
  for (auto & l : p.LevelLengths)
    l *= s;
  return TubeTree::MakeBinaryTree(p);
}

/** The phantom's mask on the test grid, moved by Offset(); `truth` gets the
 * phantom where the image puts it (physical space). */
MaskImageType::Pointer
MakeMask(const TubeTree & tree, TubeTree & truth)
{
  auto mask = tubevote::testing::Voxelize(tree, Anisotropic(), Rotation(), 3.0);
  auto origin = mask->GetOrigin();
  origin += Offset();
  mask->SetOrigin(origin);
  truth = Shifted(tree, Offset());
  return mask;
}

double
Parameter(const tubevote::GraphFileMetadata & meta, const std::string & name)
{
  for (const auto & p : meta.numericParameters)
    if (p.first == name)
      return p.second;
  return std::nan("");
}

struct RunResult
{
  CommandResult                    command;
  itk::CenterlineGraph::Pointer    graph;
  tubevote::GraphFileMetadata      meta;
  fs::path                         out;
};

/** Runs `tubevote centerline INPUT -o DIR/out OPTIONS`; reads the graph
 * when it succeeded. */
RunResult
Centerline(const fs::path & input, const std::vector<std::string> & options, const fs::path & dir)
{
  RunResult r;
  r.out = dir / "out";
  std::vector<std::string> command = { TUBEVOTE_EXECUTABLE, "centerline", input.string(), "-o", r.out.string() };
  command.insert(command.end(), options.begin(), options.end());
  r.command = RunProgram(command);
  if (r.command.exitCode == 0)
    r.graph = tubevote::ReadCenterlineGraphJSON((r.out / "centerline.json").string(), &r.meta);
  return r;
}

/** Precision, recall (tolerance 0.5 r, free ends within one radius left
 * out) and the topology, against the truth in physical space. */
void
ExpectMatches(const itk::CenterlineGraph & graph, const TubeTree & truth, const std::string & what)
{
  tubevote::testing::MetricOptions options;
  options.EndMargin = truth.GetMaximumRadius();
  const auto m = tubevote::testing::EvaluateGraph(graph, truth, options);
  const auto topology = truth.GetExpectedTopology();
  EXPECT_GE(m.Precision, 0.95) << what << ": " << m;
  EXPECT_GE(m.Recall, 0.95) << what << ": " << m;
  EXPECT_EQ(m.NumberOfJunctions, topology.Junctions) << what << ": " << m;
  EXPECT_EQ(m.NumberOfEndpoints, topology.Endpoints) << what << ": " << m;
  EXPECT_EQ(m.NumberOfComponents, topology.Components) << what << ": " << m;
}

/** The grid the maps of an anisotropic input lie on: its origin and
 * direction, its finest spacing, as many of those voxels as fit in its
 * extent (tvIsotropicResampling.h). Never allocated. */
template <typename TImage>
FloatImage::Pointer
IsotropicCounterpart(const TImage * input)
{
  const auto & s = input->GetSpacing();
  const double h = std::min({ s[0], s[1], s[2] });
  auto         grid = FloatImage::New();
  grid->CopyInformation(input);
  FloatImage::SpacingType spacing;
  spacing.Fill(h);
  grid->SetSpacing(spacing);
  itk::Size<3> size;
  for (unsigned k = 0; k < 3; ++k)
    size[k] = static_cast<itk::SizeValueType>(
                std::floor(static_cast<double>(input->GetLargestPossibleRegion().GetSize()[k] - 1) * s[k] / h + 1e-6)) +
              1;
  grid->SetRegions(itk::ImageRegion<3>(input->GetLargestPossibleRegion().GetIndex(), size));
  return grid;
}

/** The maps cover the input: its extent, origin and direction, on its
 * isotropic counterpart (an anisotropic volume votes there). */
void
ExpectMapsOverlayInput(const fs::path & input, const fs::path & out)
{
  const auto reference = IsotropicCounterpart(ReadImage<FloatImage>(input).GetPointer());
  for (const char * map : { "accumulation.nrrd", "confidence.nrrd", "radius.nrrd" })
  {
    ASSERT_TRUE(fs::exists(out / map)) << map;
    const auto image = ReadImage<FloatImage>(out / map);
    EXPECT_TRUE(SameGrid(image.GetPointer(), reference.GetPointer())) << map << " vs " << input;
  }
}
} // namespace

class VolumeFormats : public ::testing::TestWithParam<std::string>
{};

TEST_P(VolumeFormats, YBranchAnisotropicRotatedShifted)
{
  const auto dir = TestFolder();
  TubeTree   truth;
  const auto mask = MakeMask(ScaledY(), truth);
  const fs::path input = dir / ("y" + GetParam());
  WriteImageFile(mask.GetPointer(), input);

  const auto r = Centerline(input, {}, dir);
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  // The automatic r_max is printed, and is 1.2 x the largest inscribed ball.
  EXPECT_NE(r.command.out.find("estimated"), std::string::npos) << r.command.out;
  const double rmax = Parameter(r.meta, "rmax");
  EXPECT_NEAR(rmax, 1.2 * truth.GetMaximumRadius(), 1.2 * 0.7) << r.command.out;
  ExpectMatches(*r.graph, truth, input.filename().string());
  ExpectMapsOverlayInput(input, r.out);
}

INSTANTIATE_TEST_SUITE_P(Formats, VolumeFormats, ::testing::Values(".nrrd", ".nii.gz", ".mha"),
                         [](const ::testing::TestParamInfo<std::string> & info) {
                           return info.param == ".nrrd" ? std::string("nrrd")
                                                        : info.param == ".mha" ? std::string("mha") : std::string("niigz");
                         });

TEST(VolumePath, ThreeLevelTreeAnisotropicRotatedShifted)
{
  const auto dir = TestFolder();
  TubeTree   truth;
  const auto mask = MakeMask(ScaledTree(2.5), truth);
  const fs::path input = dir / "tree.nii.gz";
  WriteImageFile(mask.GetPointer(), input);
  const auto r = Centerline(input, {}, dir);
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  ExpectMatches(*r.graph, truth, "three-level tree");
  ExpectMapsOverlayInput(input, r.out);
}

TEST(VolumePath, LabelSelectsOneObjectOfATwoLabelMap)
{
  const auto dir = TestFolder();
  const TubeTree y = ScaledY();
  TubeTree       cylinder;
  Point3         a, b;
  a[0] = 28.0; a[1] = 0.0; a[2] = -28.0;
  b[0] = 28.0; b[1] = 0.0; b[2] = 20.0;
  cylinder.AddBranch({ a, b }, { 3.6, 3.6 });
  cylinder.SetExpectedTopology(cylinder.ComputeTopology());
  TubeTree both;
  for (const TubeTree * t : { &y, static_cast<const TubeTree *>(&cylinder) })
    for (const auto & br : t->GetBranches())
      both.AddBranch(br.Points, br.Radii, br.Closed);

  // One grid for both; label 1 = the Y, label 2 = the cylinder.
  const auto union_ = tubevote::testing::Voxelize(both, Anisotropic(), Rotation(), 3.0);
  tubevote::testing::VoxelizeOptions grid;
  grid.Spacing = Anisotropic();
  grid.Direction = Rotation();
  grid.ExplicitGeometry = true;
  grid.Origin = union_->GetOrigin();
  grid.Size = union_->GetLargestPossibleRegion().GetSize();
  const auto yMask = tubevote::testing::Voxelize(y, grid);
  itk::ImageRegionIteratorWithIndex<MaskImageType> it(union_, union_->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
    it.Set(yMask->GetPixel(it.GetIndex()) ? 1 : (it.Get() ? 2 : 0));
  const fs::path input = dir / "two-labels.nrrd";
  WriteImageFile(union_.GetPointer(), input);

  {
    const auto r = Centerline(input, { "--label", "2" }, dir);
    ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
    ExpectMatches(*r.graph, cylinder, "--label 2 (cylinder)");
    EXPECT_NEAR(Parameter(r.meta, "rmax"), 1.2 * 3.6, 1.2 * 0.7);
  }
  {
    fs::remove_all(dir / "out");
    const auto r = Centerline(input, { "--label", "1" }, dir);
    ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
    ExpectMatches(*r.graph, y, "--label 1 (Y-branch)");
  }
}

TEST(VolumePath, ThresholdOnAFloatLevelSet)
{
  const auto dir = TestFolder();
  TubeTree   truth;
  const auto mask = MakeMask(ScaledY(), truth);
  // The signed distance to the phantom's canal surface (negative inside).
  auto level = FloatImage::New();
  level->CopyInformation(mask);
  level->SetRegions(mask->GetLargestPossibleRegion());
  level->Allocate();
  itk::ImageRegionIteratorWithIndex<FloatImage> it(level, level->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    Point3 p;
    level->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(static_cast<float>(truth.CanalDistance(p)));
  }
  const fs::path below = dir / "levelset.nrrd";
  WriteImageFile(level.GetPointer(), below);
  {
    const auto r = Centerline(below, { "--threshold", "0", "--inside", "below" }, dir);
    ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
    ExpectMatches(*r.graph, truth, "level set, inside below 0");
    ExpectMapsOverlayInput(below, r.out);
  }
  // The same object as "inside above": 5 - distance > 5.
  for (it.GoToBegin(); !it.IsAtEnd(); ++it)
    it.Set(5.0f - it.Get());
  const fs::path above = dir / "levelset-above.mha";
  WriteImageFile(level.GetPointer(), above);
  {
    fs::remove_all(dir / "out");
    const auto r = Centerline(above, { "--threshold", "5", "--inside", "above" }, dir);
    ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
    ExpectMatches(*r.graph, truth, "level set, inside above 5");
  }
  // A float image without --threshold is a usage error (exit 2).
  const auto r = RunProgram({ TUBEVOTE_EXECUTABLE, "centerline", below.string(), "-q", "-o", (dir / "x").string() });
  EXPECT_EQ(r.exitCode, 2) << r.err;
}

// Maps asked for in other formats (pasted into the input grid and written
// by ITK) hold the same values on the same grid as the NRRD maps (written
// straight from the crop by WriteNrrdOnGrid), for the rotated, anisotropic,
// shifted Y; and the NRRD maps are not all zero.
TEST(VolumePath, MapsInOtherFormatsMatchTheNrrdMaps)
{
  const auto dir = TestFolder();
  TubeTree   truth;
  const auto mask = MakeMask(ScaledY(), truth);
  const fs::path input = dir / "y.nrrd";
  WriteImageFile(mask.GetPointer(), input);
  const fs::path confidence = dir / "confidence.mha", radius = dir / "radius.nii.gz", labels = dir / "labels.nii.gz";
  const auto     r = Centerline(input,
                            { "--output-confidence", confidence.string(), "--output-radius", radius.string(),
                              "--labelmap-out", labels.string() },
                            dir);
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  // The vote maps lie on the input's isotropic counterpart, the branch
  // labels on the input's own voxels.
  const auto isotropic = IsotropicCounterpart(mask.GetPointer());
  auto       expectSame = [&](const fs::path & nrrd, const fs::path & other, const itk::ImageBase<3> * grid) {
    const auto a = ReadImage<FloatImage>(nrrd), b = ReadImage<FloatImage>(other);
    ASSERT_TRUE(SameGrid(a.GetPointer(), b.GetPointer())) << nrrd << " vs " << other;
    ASSERT_TRUE(SameGrid(a.GetPointer(), grid)) << nrrd;
    std::size_t differ = 0, nonzero = 0;
    itk::ImageRegionConstIterator<FloatImage> ia(a, a->GetLargestPossibleRegion()), ib(b, b->GetLargestPossibleRegion());
    for (; !ia.IsAtEnd(); ++ia, ++ib)
    {
      differ += ia.Get() != ib.Get();
      nonzero += ia.Get() != 0.0f;
    }
    EXPECT_EQ(differ, 0u) << nrrd << " vs " << other;
    EXPECT_GT(nonzero, 20u) << nrrd;
  };
  expectSame(r.out / "confidence.nrrd", confidence, isotropic.GetPointer());
  expectSame(r.out / "radius.nrrd", radius, isotropic.GetPointer());
  // The label map in NRRD: the same labels as the NIfTI one.
  const fs::path labelsNrrd = dir / "labels.nrrd";
  const auto     again = Centerline(input, { "--labelmap-out", labelsNrrd.string() }, dir);
  ASSERT_EQ(again.command.exitCode, 0) << again.command.err;
  expectSame(labelsNrrd, labels, mask.GetPointer());
}

TEST(VolumePath, BranchLabelMapOnTheYBranch)
{
  const auto dir = TestFolder();
  TubeTree   truth;
  const auto mask = MakeMask(ScaledY(), truth);
  const fs::path input = dir / "y.nrrd";
  WriteImageFile(mask.GetPointer(), input);
  const fs::path labelsPath = dir / "branches.nrrd";
  const auto     r = Centerline(input, { "--labelmap-out", labelsPath.string() }, dir);
  ASSERT_EQ(r.command.exitCode, 0) << r.command.err;
  ASSERT_TRUE(fs::exists(labelsPath));
  const auto labels = ReadImage<LabelImage>(labelsPath);
  EXPECT_TRUE(SameGrid(labels.GetPointer(), mask.GetPointer()));
  // The label map carries the run's id, as the other maps do.
  const auto json = nlohmann::json::parse(ReadText(r.out / "centerline.json"));
  const std::string id = json["run"]["id"].get<std::string>();
  EXPECT_NE(ReadText(labelsPath).substr(0, 2048).find("\ntubevote_run_id:=" + id + "\n"), std::string::npos);
  const auto branches = r.graph->GetBranches();
  ASSERT_EQ(branches.size(), 3u);

  // Per truth branch, away from the junction (> 2 trunk radii): the labels.
  Point3 junction;
  junction.Fill(0.0);
  junction += Offset();
  std::map<std::size_t, std::map<unsigned, std::size_t>> histogram;
  std::set<unsigned>                                     present;
  std::size_t                                            foreground = 0, unlabelled = 0;
  itk::ImageRegionConstIteratorWithIndex<MaskImageType>  it(mask, mask->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    const unsigned label = labels->GetPixel(it.GetIndex());
    if (!it.Get())
    {
      EXPECT_EQ(label, 0u) << "background voxel labelled at " << it.GetIndex();
      continue;
    }
    ++foreground;
    present.insert(label);
    if (label == 0)
      ++unlabelled;
    Point3 p;
    mask->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    if (p.EuclideanDistanceTo(junction) < 2.0 * 2.0 * YScale)
      continue;
    ++histogram[truth.FindClosestAxisPoint(p).Point.Branch][label];
  }
  EXPECT_LT(static_cast<double>(unlabelled), 0.05 * static_cast<double>(foreground));
  present.erase(0u);
  EXPECT_EQ(present.size(), 3u);
  for (unsigned v : present)
    EXPECT_TRUE(v >= 1 && v <= branches.size()) << v;
  std::set<unsigned> majority;
  ASSERT_EQ(histogram.size(), 3u);
  for (const auto & h : histogram)
  {
    std::size_t total = 0, best = 0;
    unsigned    bestLabel = 0;
    for (const auto & c : h.second)
    {
      total += c.second;
      if (c.second > best)
      {
        best = c.second;
        bestLabel = c.first;
      }
    }
    EXPECT_NE(bestLabel, 0u) << "truth branch " << h.first;
    EXPECT_GE(static_cast<double>(best), 0.9 * static_cast<double>(total))
      << "truth branch " << h.first << ": " << best << " of " << total << " voxels carry label " << bestLabel;
    majority.insert(bestLabel);
  }
  EXPECT_EQ(majority.size(), 3u) << "each truth branch has its own label";

  // Not for meshes: a usage error before any work.
  const auto bad = RunProgram({ TUBEVOTE_EXECUTABLE, "centerline", (dir / "out" / "centerline.vtp").string(), "--rmax",
                                "2", "-q", "--labelmap-out", (dir / "x.nrrd").string(), "-o", (dir / "y").string() });
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
}
