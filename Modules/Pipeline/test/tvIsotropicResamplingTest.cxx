/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// tubevote::VoteGrid and ResampleVolumeInput on an analytic cylinder in a
// label map on a rotated 0.5 x 0.5 x 1.0 mm grid: the isotropic grid keeps
// the origin, direction and extent; the resampled foreground (> 0.5) is the
// cylinder up to the old grid's resolution; voxels that touch along an edge
// stay connected through faces; the crop lies on the new lattice; another label stays out; a budget too small is refused before
// allocating; the whole run votes on the new grid and finds the axis.

#include "tvIsotropicResampling.h"
#include "tvUsageError.h"

#include "itkConnectedComponentImageFilter.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using namespace tubevote;
using Point = itk::Point<double, 3>;

constexpr double kRadius = 2.0;

/** The rotation of the test grid (about z by 0.4 rad, then x by 0.3). */
itk::Matrix<double, 3, 3>
Rotation()
{
  itk::Matrix<double, 3, 3> rz, rx;
  rz.SetIdentity();
  rx.SetIdentity();
  rz(0, 0) = std::cos(0.4), rz(0, 1) = -std::sin(0.4), rz(1, 0) = std::sin(0.4), rz(1, 1) = std::cos(0.4);
  rx(1, 1) = std::cos(0.3), rx(1, 2) = -std::sin(0.3), rx(2, 1) = std::sin(0.3), rx(2, 2) = std::cos(0.3);
  return rx * rz;
}

/** Distance of p to the cylinder's axis: the physical x axis through
 * (0, 1, 2). */
double
AxisDistance(const Point & p)
{
  return std::hypot(p[1] - 1.0, p[2] - 2.0);
}

/** A label map: 3 inside the cylinder (|x| < 8), 5 in a ball far from it. */
VolumeImageType::Pointer
MakeLabels(double zSpacing = 1.0)
{
  auto image = VolumeImageType::New();
  image->SetRegions(itk::ImageRegion<3>({ { 0, 0, 0 } }, { { 48, 48, 24 } }));
  VolumeImageType::SpacingType spacing;
  spacing[0] = 0.5;
  spacing[1] = 0.5;
  spacing[2] = zSpacing;
  image->SetSpacing(spacing);
  image->SetDirection(Rotation());
  // The grid's centre on the physical point (0, 1, 2).
  Point centre;
  centre[0] = 0.0;
  centre[1] = 1.0;
  centre[2] = 2.0;
  itk::Vector<double, 3> half;
  for (unsigned k = 0; k < 3; ++k)
    half[k] = 0.5 * (static_cast<double>(image->GetLargestPossibleRegion().GetSize()[k]) - 1.0) * spacing[k];
  image->SetOrigin(centre - Rotation() * half);
  image->Allocate(true);
  for (itk::ImageRegionIteratorWithIndex<VolumeImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    Point p;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    if (AxisDistance(p) < kRadius && std::abs(p[0]) < 8.0)
      it.Set(3.0f);
    else if (std::hypot(p[0] - 6.0, p[1] - 7.0, p[2] - 2.0) < 1.5)
      it.Set(5.0f);
  }
  return image;
}

PipelineInput
LabelInput(const VolumeImageType * image, double label)
{
  PipelineParameters p;
  p.label = label;
  return MakeVolumeInput(image, p, "labels.nrrd");
}
} // namespace

TEST(IsotropicResampling, VoteGridIsTheInputGridUnlessAnisotropic)
{
  const auto          iso = MakeLabels(0.5);
  const PipelineInput isoInput = LabelInput(iso, 3);
  EXPECT_FALSE(IsAnisotropic(*isoInput.grid));
  EXPECT_EQ(VoteGrid(isoInput, PipelineParameters()), isoInput.grid);

  const auto          aniso = MakeLabels(1.0);
  const PipelineInput input = LabelInput(aniso, 3);
  EXPECT_TRUE(IsAnisotropic(*input.grid));
  PipelineParameters native;
  native.nativeGrid = true;
  EXPECT_EQ(VoteGrid(input, native), input.grid);

  const auto grid = VoteGrid(input, PipelineParameters());
  ASSERT_TRUE(grid);
  EXPECT_NE(grid, input.grid);
  for (unsigned k = 0; k < 3; ++k)
  {
    EXPECT_DOUBLE_EQ(grid->GetSpacing()[k], 0.5);
    EXPECT_DOUBLE_EQ(grid->GetOrigin()[k], aniso->GetOrigin()[k]);
    for (unsigned j = 0; j < 3; ++j)
      EXPECT_DOUBLE_EQ(grid->GetDirection()(k, j), aniso->GetDirection()(k, j));
  }
  // 24 slices 1 mm apart span 23 mm: 47 slices of 0.5 mm.
  EXPECT_EQ(grid->GetLargestPossibleRegion().GetSize()[0], 48u);
  EXPECT_EQ(grid->GetLargestPossibleRegion().GetSize()[2], 47u);

  PipelineInput mesh;
  mesh.kind = PipelineInputKind::Mesh;
  EXPECT_FALSE(VoteGrid(mesh, PipelineParameters()));
}

TEST(IsotropicResampling, ForegroundIsTheCylinderOnTheFinerLattice)
{
  const auto          aniso = MakeLabels(1.0);
  const PipelineInput input = LabelInput(aniso, 3);
  PipelineParameters  labels;
  labels.label = 3;
  const auto          grid = VoteGrid(input, labels);
  const PipelineInput out = ResampleVolumeInput(input, MakeForegroundRule(labels), *grid, 1e9);
  ASSERT_TRUE(out.volume);
  EXPECT_EQ(out.grid->GetLargestPossibleRegion(), grid->GetLargestPossibleRegion());
  EXPECT_DOUBLE_EQ(out.volume->GetSpacing()[2], 0.5);
  ASSERT_EQ(out.notes.size(), input.notes.size() + 1);

  // The crop's origin is a voxel of the new grid.
  const auto continuous = grid->TransformPhysicalPointToContinuousIndex<double, double>(out.volume->GetOrigin());
  for (unsigned k = 0; k < 3; ++k)
    EXPECT_NEAR(continuous[k], std::round(continuous[k]), 1e-6);

  // Inside (> 0.5) where the cylinder is, up to the old grid's resolution:
  // every voxel farther than one old voxel diagonal (1.23 mm) from the wall
  // is classified right; the other label never appears.
  const ForegroundRule rule = MakeForegroundRule(ResampledVolumeParameters(labels));
  std::size_t          inside = 0, wrongFar = 0, other = 0;
  for (itk::ImageRegionIteratorWithIndex<VolumeImageType> it(out.volume, out.volume->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    Point p;
    out.volume->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const bool in = rule.Inside(it.Get());
    inside += in ? 1 : 0;
    const double wall = std::min(std::abs(AxisDistance(p) - kRadius), std::abs(std::abs(p[0]) - 8.0));
    const bool   truth = AxisDistance(p) < kRadius && std::abs(p[0]) < 8.0;
    if (wall > 1.23 && in != truth)
      ++wrongFar;
    if (in && std::hypot(p[0] - 6.0, p[1] - 7.0, p[2] - 2.0) < 1.0)
      ++other;
  }
  EXPECT_EQ(wrongFar, 0u);
  EXPECT_EQ(other, 0u);
  // The cylinder's volume in 0.5 mm voxels: pi 2^2 16 / 0.125 = 1608 (the
  // 1 mm mask holds 208 mm^3, 1664). On a 2:1 refinement every other new
  // slice at a wall lies midway between an inside and an outside voxel;
  // those ties are inside (measured 1910, +15 %; 1418 with ties outside).
  EXPECT_GE(static_cast<double>(inside), 1608.0);
  EXPECT_LE(static_cast<double>(inside), 1.2 * 1608.0);
}

TEST(IsotropicResampling, EdgeConnectedVoxelsStayConnected)
{
  // A staircase of single voxels on a 0.5 x 0.5 x 1 mm grid, each touching
  // the next along an edge only (x + 1, z + 1): one 26-connected line. On
  // the 0.5 mm grid the midway samples (value 0.5) join the steps by faces.
  auto image = VolumeImageType::New();
  image->SetRegions(itk::ImageRegion<3>({ { 0, 0, 0 } }, { { 12, 5, 12 } }));
  VolumeImageType::SpacingType spacing;
  spacing[0] = 0.5;
  spacing[1] = 0.5;
  spacing[2] = 1.0;
  image->SetSpacing(spacing);
  image->Allocate(true);
  for (itk::IndexValueType i = 1; i < 11; ++i)
    image->SetPixel({ { i, 2, i } }, 1.0f);
  const PipelineParameters p;
  const PipelineInput      input = MakeVolumeInput(image.GetPointer(), p, "stairs.nrrd");
  const PipelineInput      out = ResampleVolumeInput(input, MakeForegroundRule(p), *VoteGrid(input, p), 1e9);
  const auto mask = MakeForegroundMask(out.volume.GetPointer(), MakeForegroundRule(ResampledVolumeParameters(p)), "stairs.nrrd");
  using Components = itk::ConnectedComponentImageFilter<ForegroundMaskImageType, itk::Image<unsigned, 3>>;
  auto components = Components::New();
  components->SetInput(mask);
  components->FullyConnectedOff(); // faces only
  components->Update();
  EXPECT_EQ(components->GetObjectCount(), 1u);
}

TEST(IsotropicResampling, BudgetTooSmallIsRefusedBeforeAllocating)
{
  const auto          aniso = MakeLabels(1.0);
  const PipelineInput input = LabelInput(aniso, 3);
  PipelineParameters  labels;
  labels.label = 3;
  const auto grid = VoteGrid(input, labels);
  try
  {
    ResampleVolumeInput(input, MakeForegroundRule(labels), *grid, 1000.0);
    FAIL() << "no error";
  }
  catch (const UsageError & e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find("--native-grid"), std::string::npos) << message;
    EXPECT_NE(message.find("memory budget"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(IsotropicResampling, RunVotesOnTheIsotropicGridAndFindsTheAxis)
{
  const auto         aniso = MakeLabels(1.0);
  PipelineParameters p;
  p.label = 3;
  p.threads = 2;
  const PipelineInput  input = MakeVolumeInput(aniso.GetPointer(), p, "labels.nrrd");
  const PipelineResult result = RunPipeline(input, p);
  EXPECT_DOUBLE_EQ(result.summary.gridStep, 0.5);
  ASSERT_TRUE(result.graph);
  ASSERT_GT(result.graph->GetNumberOfVertices(), 5u);
  double worst = 0.0;
  for (std::size_t v = 0; v < result.graph->GetNumberOfVertices(); ++v)
  {
    const auto & position = result.graph->GetVertex(v).Position;
    if (std::abs(position[0]) < 6.0) // away from the flat ends
      worst = std::max(worst, AxisDistance(position));
  }
  EXPECT_LT(worst, 0.25); // half a new voxel
  // Every vertex carries the label, as without resampling.
  for (std::size_t v = 0; v < result.graph->GetNumberOfVertices(); ++v)
    EXPECT_EQ(result.graph->GetVertex(v).Label, 3);
}
