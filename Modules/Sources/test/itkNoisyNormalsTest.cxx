/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Robust normals (issue 9; METHOD.md, "Noisy normals" and "Enclosed
// cavities"), end to end on the project's own noisy phantoms:
//   mesh / cloud / mask -> oriented points -> accumulation + confidence ->
//   geodesic graph + clean-up (OrientedPointsToCenterlineGraphFilter).
//
// Two figures per run:
//   near fraction: of the confident voxels (C >= 0.5), the fraction within
//                  0.5 x the local radius of the true axis;
//   graph:         EvaluateGraph precision / recall (tolerance 0.5 r, end
//                  margin = r_max) and the number of components.
//
// The TEST()s assert the acceptance figures of issue 9. The DISABLED_Measure*
// tests print the tables behind the defaults (Documentation/Method.md,
// "Robust normals"); run them with
//   itkNoisyNormalsTest --gtest_also_run_disabled_tests --gtest_filter='*Measure*'

#include "itkMeshToOrientedPointsFilter.h"
#include "itkNormalOrientationVoteFilter.h"
#include "itkOrientedPointSetNormalSmoothingFilter.h"
#include "itkOrientedPointsToCenterlineGraphFilter.h"
#include "itkPointCloudNormalEstimationFilter.h"
#include "itkSegmentationToOrientedPointsFilter.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIteratorWithIndex.h"

#include "tvGraphMetrics.h"
#include "tvSurfaceSampler.h"
#include "tvTriangleMesh.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace
{
using namespace tubevote::testing;
using PointSetType = itk::OrientedPointSet3;
using VoteFilterType = itk::OrientedPointsToCenterlineGraphFilter<PointSetType>;
using MeshFilterType = itk::MeshToOrientedPointsFilter<ITKMeshType, PointSetType>;
using PcaFilterType = itk::PointCloudNormalEstimationFilter<PointSetType, PointSetType>;
using SegmentationFilterType = itk::SegmentationToOrientedPointsFilter<MaskImageType, PointSetType>;

constexpr double Pi = 3.14159265358979323846;

/** What one run of the vote gives. */
struct VoteResult
{
  double       NearFraction{ 0.0 };
  std::size_t  ConfidentVoxels{ 0 };
  GraphMetrics Graph;
};

std::ostream &
operator<<(std::ostream & os, const VoteResult & r)
{
  return os << "near " << r.NearFraction << " of " << r.ConfidentVoxels << " confident voxels; " << r.Graph;
}

/** Accumulation, confidence, graph and clean-up on a grid of step h (mm),
 * r_max = 1.2 x the largest truth radius. */
VoteResult
Vote(const PointSetType * points, const TubeTree & tree, double h)
{
  auto filter = VoteFilterType::New();
  filter->SetInput(points);
  filter->SetMaximumRadius(1.2 * tree.GetMaximumRadius());
  VoteFilterType::AccumulationFilterType::SpacingType spacing;
  spacing.Fill(h);
  filter->GetAccumulationFilter()->SetSpacing(spacing);
  filter->Update();

  VoteResult result;
  std::size_t near = 0;
  const auto * confidence = filter->GetConfidenceOutput();
  for (itk::ImageRegionConstIteratorWithIndex<VoteFilterType::FloatImageType> it(confidence,
                                                                                 confidence->GetLargestPossibleRegion());
       !it.IsAtEnd();
       ++it)
  {
    if (it.Get() < 0.5F)
    {
      continue;
    }
    Point3 p;
    confidence->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const AxisQuery q = tree.FindClosestAxisPoint(p);
    ++result.ConfidentVoxels;
    near += (q.Distance <= 0.5 * q.Point.Radius) ? 1 : 0;
  }
  result.NearFraction = result.ConfidentVoxels > 0 ? static_cast<double>(near) / result.ConfidentVoxels : 0.0;
  MetricOptions options;
  options.EndMargin = tree.GetMaximumRadius();
  result.Graph = EvaluateGraph(*filter->GetOutput(), tree, options);
  return result;
}

/** Mean angle (degrees) between the output normals and the true inward
 * normal (towards the nearest axis point); unsigned when `unsignedAngle`. */
double
MeanAngularError(const PointSetType * points, const TubeTree & tree, bool unsignedAngle = false)
{
  double      sum = 0.0;
  std::size_t n = 0;
  for (itk::IdentifierType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    const auto   pf = points->GetPoint(i);
    Point3       p;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = pf[d];
    }
    const auto   q = tree.FindClosestAxisPoint(p);
    Vector3      truth = q.Point.Position - p;
    const double tn = truth.GetNorm();
    const auto   normal = points->GetPointData()->ElementAt(i);
    const double nn = normal.GetNorm();
    if (tn <= 0.0 || nn <= 0.0)
    {
      continue;
    }
    double c = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      c += truth[d] * normal[d];
    }
    c /= tn * nn;
    if (unsignedAngle)
    {
      c = std::abs(c);
    }
    sum += std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / Pi;
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

// ------------------------------------------------------------------ meshes --
enum class Phantom
{
  YBranch,
  Cylinder
};

TubeTree
MakePhantom(Phantom phantom)
{
  return phantom == Phantom::YBranch ? TubeTree::MakeYBranch() : TubeTree::MakeCylinder(20.0, 2.0);
}

const char *
PhantomName(Phantom phantom)
{
  return phantom == Phantom::YBranch ? "Y-branch" : "cylinder";
}

constexpr double EdgeLength = 0.5; // mm, mesh edge
const double     MeshGridStep = std::getenv("TV_GRID") ? std::atof(std::getenv("TV_GRID")) : 0.28; // mm

/** A noisy tube mesh; noise in units of the edge length. */
ITKMeshType::Pointer
MakeNoisyMesh(const TubeTree & tree, bool oneSided, double noise, std::uint32_t seed = 7)
{
  MeshOptions options;
  options.EdgeLength = EdgeLength;
  options.OneSided = oneSided;
  options.VertexNoiseSigma = noise * EdgeLength;
  options.Seed = seed;
  return ToITKMesh(MakeTubeMesh(tree, options));
}

/** Face normals smoothed over `radius` mm (negative: the filter's default,
 * 2 x the mean edge length; 0: raw). */
PointSetType::Pointer
MeshPoints(const ITKMeshType * mesh, double radius, double * effective = nullptr)
{
  auto filter = MeshFilterType::New();
  filter->SetInput(mesh);
  filter->SetNormalSmoothingRadius(radius);
  filter->Update();
  if (effective)
  {
    *effective = filter->GetEffectiveNormalSmoothingRadius();
  }
  PointSetType::Pointer out = filter->GetOutput();
  out->DisconnectPipeline();
  return out;
}

// ------------------------------------------------------------------- masks --
/** Flips (0 <-> 1) each voxel of the boundary layer (a voxel with a
 * face-neighbour of the other value) with probability `fraction`. */
void
FlipBoundaryLayer(MaskImageType * mask, double fraction, std::uint32_t seed)
{
  const auto region = mask->GetLargestPossibleRegion();
  const auto size = region.GetSize();
  std::vector<itk::Index<3>> layer;
  for (itk::ImageRegionConstIteratorWithIndex<MaskImageType> it(mask, region); !it.IsAtEnd(); ++it)
  {
    const auto idx = it.GetIndex();
    bool       boundary = false;
    for (unsigned int d = 0; d < 3 && !boundary; ++d)
    {
      for (int s = -1; s <= 1 && !boundary; s += 2)
      {
        auto j = idx;
        j[d] += s;
        if (j[d] < 0 || j[d] >= static_cast<itk::IndexValueType>(size[d]))
        {
          continue;
        }
        boundary = mask->GetPixel(j) != it.Get();
      }
    }
    if (boundary)
    {
      layer.push_back(idx);
    }
  }
  std::mt19937                     rng(seed);
  std::bernoulli_distribution      flip(fraction);
  for (const auto & idx : layer)
  {
    if (flip(rng))
    {
      mask->SetPixel(idx, mask->GetPixel(idx) ? 0 : 1);
    }
  }
}

/** Carves enclosed cavities, as failed-contrast regions: balls of 0.4 x the
 * local radius centred 0.3 x the radius off the axis (wall left: 0.3 r, at
 * least one voxel) at 1/4, 1/2 and 3/4 of every branch. */
void
CarveCavities(MaskImageType * mask, const TubeTree & tree)
{
  std::vector<std::pair<Point3, double>> balls;
  for (std::size_t b = 0; b < tree.GetNumberOfBranches(); ++b)
  {
    const double length = tree.GetBranchLength(b);
    for (double f : { 0.25, 0.5, 0.75 })
    {
      const AxisPoint a = tree.EvaluateBranch(b, f * length);
      // A unit vector perpendicular to the axis.
      Vector3 side = itk::CrossProduct(a.Direction, TubeTree::MakeVector(0.0, 1.0, 0.0));
      if (side.GetNorm() < 0.1)
      {
        side = itk::CrossProduct(a.Direction, TubeTree::MakeVector(1.0, 0.0, 0.0));
      }
      side.Normalize();
      balls.emplace_back(a.Position + side * (0.3 * a.Radius), 0.4 * a.Radius);
    }
  }
  for (itk::ImageRegionIteratorWithIndex<MaskImageType> it(mask, mask->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    if (!it.Get())
    {
      continue;
    }
    Point3 p;
    mask->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    for (const auto & ball : balls)
    {
      if (p.EuclideanDistanceTo(ball.first) <= ball.second)
      {
        it.Set(0);
        break;
      }
    }
  }
}

enum class Roughness
{
  Clean,
  Flipped,  // 35% of the boundary layer flipped
  Cavities, // enclosed cavities in the lumen
  Both
};

const char *
RoughnessName(Roughness r)
{
  switch (r)
  {
    case Roughness::Clean:
      return "clean";
    case Roughness::Flipped:
      return "35% flips";
    case Roughness::Cavities:
      return "cavities";
    default:
      return "flips+cavities";
  }
}

constexpr double VoxelSpacing = 0.4; // mm: r = 5 voxels (trunk), 3.75 (daughters)

MaskImageType::Pointer
MakeRoughMask(const TubeTree & tree, Roughness roughness, std::uint32_t seed = 11)
{
  itk::Vector<double, 3> spacing;
  spacing.Fill(VoxelSpacing);
  auto mask = Voxelize(tree, spacing);
  if (roughness == Roughness::Cavities || roughness == Roughness::Both)
  {
    CarveCavities(mask, tree);
  }
  if (roughness == Roughness::Flipped || roughness == Roughness::Both)
  {
    FlipBoundaryLayer(mask, 0.35, seed);
  }
  return mask;
}

/** Boundary points of a mask; sigma in voxels (0: the filter's default). */
PointSetType::Pointer
MaskPoints(const MaskImageType * mask, double sigmaVoxels, bool fillHoles = true)
{
  auto filter = SegmentationFilterType::New();
  filter->SetInput(mask);
  filter->SetFillHoles(fillHoles);
  if (sigmaVoxels > 0.0)
  {
    filter->SetSigma(sigmaVoxels * VoxelSpacing);
  }
  filter->Update();
  PointSetType::Pointer out = filter->GetOutput();
  out->DisconnectPipeline();
  return out;
}

// ------------------------------------------------------------------ clouds --
constexpr double CloudSpacing = 0.5; // mm

PointSetType::Pointer
MakeNoisyCloud(const TubeTree & tree, bool oneSided, double positionNoise, std::uint32_t seed = 5)
{
  SamplingOptions options;
  options.Spacing = CloudSpacing;
  options.OneSided = oneSided;
  options.PositionNoiseSigma = positionNoise;
  options.Seed = seed;
  return SampleOrientedPoints(tree, options);
}

/** Mean distance from each point to its nearest other point (brute force). */
double
MeanNearestNeighbourDistance(const PointSetType * points)
{
  const auto n = points->GetNumberOfPoints();
  double     sum = 0.0;
  for (itk::IdentifierType i = 0; i < n; ++i)
  {
    const auto p = points->GetPoint(i);
    double     best = std::numeric_limits<double>::infinity();
    for (itk::IdentifierType j = 0; j < n; ++j)
    {
      if (j != i)
      {
        best = std::min(best, static_cast<double>(p.SquaredEuclideanDistanceTo(points->GetPoint(j))));
      }
    }
    sum += std::sqrt(best);
  }
  return sum / n;
}

/** PCA normals: k neighbours, or a radius (mm) when radius > 0. Oriented by
 * the sampler's true normals when `orientByTruth`, else by the automatic
 * orientation vote (as the CLI does). */
PointSetType::Pointer
CloudPoints(const PointSetType * cloud, unsigned int k, double radius, bool orientByTruth, double h, double rmax)
{
  auto filter = PcaFilterType::New();
  filter->SetInput(cloud);
  if (k > 0)
  {
    filter->SetNumberOfNeighbors(k);
  }
  filter->SetNeighborhoodRadius(radius);
  filter->SetUseInputNormals(orientByTruth);
  filter->Update();
  PointSetType::Pointer out = filter->GetOutput();
  out->DisconnectPipeline();
  if (!orientByTruth)
  {
    itk::NormalOrientationVoteFilter<PointSetType>::SpacingType spacing;
    spacing.Fill(h);
    out = itk::NormalOrientationVoteFilter<PointSetType>::OrientNormals(out, rmax, spacing);
  }
  return out;
}
} // namespace

// =================================================================== TESTS ==

// Noisy meshes, one-sided and full, Y-branch and straight tube, vertex noise
// 0.1-0.4 edge lengths: with the default smoothing (2 x mean edge length) the
// confident voxels sit on the axis and the graph is right; without it the
// near fraction drops clearly where the noise is real.
TEST(NoisyNormals, MeshSmoothingRestoresTheCenterline)
{
  for (Phantom phantom : { Phantom::YBranch, Phantom::Cylinder })
  {
    const TubeTree tree = MakePhantom(phantom);
    for (bool oneSided : { true, false })
    {
      for (double noise : { 0.1, 0.2, 0.3, 0.4 })
      {
        SCOPED_TRACE(std::string(PhantomName(phantom)) + (oneSided ? " one-sided" : " full") + " noise " +
                     std::to_string(noise));
        const auto mesh = MakeNoisyMesh(tree, oneSided, noise);
        const auto smooth = Vote(MeshPoints(mesh, -1.0), tree, MeshGridStep);
        const auto raw = Vote(MeshPoints(mesh, 0.0), tree, MeshGridStep);
        EXPECT_GE(smooth.NearFraction, 0.95) << smooth;
        EXPECT_GE(smooth.Graph.Precision, 0.9) << smooth;
        EXPECT_GE(smooth.Graph.Recall, 0.9) << smooth;
        EXPECT_EQ(smooth.Graph.NumberOfComponents, 1u) << smooth;
        if (noise >= 0.3 && oneSided)
        {
          // Measured (grid 0.3): raw 0.19-0.35 here, smoothed 0.95-1.00
          // (Documentation/Method.md, "Robust normals").
          EXPECT_LT(raw.NearFraction, 0.75) << raw;
          EXPECT_GT(smooth.NearFraction - raw.NearFraction, 0.3) << "raw: " << raw << "\nsmoothed: " << smooth;
        }
        else
        {
          // Where raw normals are already fine (noise 0.1) smoothing costs at
          // most a few percent.
          EXPECT_GE(smooth.NearFraction, raw.NearFraction - 0.05) << "raw: " << raw << "\nsmoothed: " << smooth;
        }
      }
    }
  }
}

// Clean meshes are not made worse by the default smoothing.
TEST(NoisyNormals, SmoothingKeepsCleanMeshesRight)
{
  for (Phantom phantom : { Phantom::YBranch, Phantom::Cylinder })
  {
    const TubeTree tree = MakePhantom(phantom);
    for (bool oneSided : { true, false })
    {
      SCOPED_TRACE(std::string(PhantomName(phantom)) + (oneSided ? " one-sided" : " full"));
      const auto mesh = MakeNoisyMesh(tree, oneSided, 0.0);
      const auto smooth = Vote(MeshPoints(mesh, -1.0), tree, MeshGridStep);
      EXPECT_GE(smooth.NearFraction, 0.95) << smooth;
      EXPECT_GE(smooth.Graph.Precision, 0.95) << smooth;
      EXPECT_GE(smooth.Graph.Recall, 0.95) << smooth;
      EXPECT_EQ(smooth.Graph.NumberOfComponents, 1u) << smooth;
    }
  }
}

// Rough-boundary masks (35% of the boundary layer flipped) and masks with
// enclosed cavities: the default sigma (one voxel diagonal) and FillHoles
// keep the confident voxels on the axis and the graph right.
TEST(NoisyNormals, RoughMasksWithDefaultSigmaAndFillHoles)
{
  for (Phantom phantom : { Phantom::YBranch, Phantom::Cylinder })
  {
    const TubeTree tree = MakePhantom(phantom);
    for (Roughness roughness : { Roughness::Flipped, Roughness::Cavities, Roughness::Both })
    {
      SCOPED_TRACE(std::string(PhantomName(phantom)) + " " + RoughnessName(roughness));
      const auto mask = MakeRoughMask(tree, roughness);
      const auto result = Vote(MaskPoints(mask, 0.0), tree, VoxelSpacing);
      EXPECT_GE(result.NearFraction, 0.95) << result;
      EXPECT_GE(result.Graph.Precision, 0.9) << result;
      EXPECT_GE(result.Graph.Recall, 0.9) << result;
      EXPECT_EQ(result.Graph.NumberOfComponents, 1u) << result;
    }
  }
}

// FillHoles (default on) fills the carved cavities and the result is right.
// Measured on these phantoms, the unfilled cavities cost little (Y-branch
// near fraction 0.990 either way, P/R 0.923/0.921 unfilled vs 0.931/0.930
// filled), less than the prototype's 64% (METHOD.md): that is recorded in
// Documentation/Method.md, and the test only asserts that the step runs.
TEST(NoisyNormals, FillHolesFillsTheCavities)
{
  const TubeTree tree = TubeTree::MakeYBranch();
  const auto     mask = MakeRoughMask(tree, Roughness::Cavities);
  auto           filter = SegmentationFilterType::New();
  filter->SetInput(mask);
  filter->Update();
  EXPECT_GT(filter->GetNumberOfFilledVoxels(), 100u);
  const auto filled = Vote(filter->GetOutput(), tree, VoxelSpacing);
  EXPECT_GE(filled.NearFraction, 0.95) << filled;
  EXPECT_GE(filled.Graph.Precision, 0.9) << filled;
  EXPECT_GE(filled.Graph.Recall, 0.9) << filled;
}

// Noisy point clouds (position noise 0.2 x spacing, one-sided): PCA normals
// with the default neighbourhood (k = 16), oriented by the automatic vote as
// in the CLI, give the centerline.
TEST(NoisyNormals, PointCloudDefaultNeighbourhood)
{
  for (Phantom phantom : { Phantom::YBranch, Phantom::Cylinder })
  {
    const TubeTree tree = MakePhantom(phantom);
    SCOPED_TRACE(PhantomName(phantom));
    const auto cloud = MakeNoisyCloud(tree, true, 0.2 * CloudSpacing);
    auto       pca = PcaFilterType::New();
    pca->SetInput(cloud);
    pca->SetUseInputNormals(false);
    pca->Update();
    // Grid step: the sampling spacing. (At the finer mean nearest-neighbour
    // spacing, 0.39 mm, the Y-branch precision is 0.89: see Method.md.)
    const double h = CloudSpacing;
    itk::NormalOrientationVoteFilter<PointSetType>::SpacingType spacing;
    spacing.Fill(h);
    const auto oriented = itk::NormalOrientationVoteFilter<PointSetType>::OrientNormals(
      pca->GetOutput(), 1.2 * tree.GetMaximumRadius(), spacing);
    const auto result = Vote(oriented, tree, h);
    EXPECT_GE(result.NearFraction, 0.95) << result;
    EXPECT_GE(result.Graph.Precision, 0.9) << result;
    EXPECT_GE(result.Graph.Recall, 0.9) << result;
    EXPECT_EQ(result.Graph.NumberOfComponents, 1u) << result;
  }
}

// ============================================================ MEASUREMENTS ==
// Tables behind the defaults; not run by default.

TEST(NoisyNormals, DISABLED_MeasureMeshSmoothingRadius)
{
  std::printf("\n| phantom | view | noise/edge | radius/edge | near | P | R | comp | angle deg |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (Phantom phantom : { Phantom::YBranch, Phantom::Cylinder })
  {
    const TubeTree tree = MakePhantom(phantom);
    for (bool oneSided : { true, false })
    {
      for (double noise : { 0.0, 0.1, 0.2, 0.3, 0.4 })
      {
        const auto mesh = MakeNoisyMesh(tree, oneSided, noise);
        for (double r : { 0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0 })
        {
          if (r != 0.0 && r != 1.5 && r != 2.0 && !(noise == 0.3 && oneSided) && !(noise == 0.0))
          {
            continue;
          }
          double     meanEdge = 0.0;
          auto       probe = MeshFilterType::New();
          probe->SetInput(mesh);
          probe->SetNormalSmoothingRadius(0.0);
          probe->Update();
          meanEdge = probe->GetMeanEdgeLength();
          const auto points = MeshPoints(mesh, r * meanEdge);
          const auto res = Vote(points, tree, MeshGridStep);
          std::printf("| %s | %s | %.1f | %.1f | %.3f | %.3f | %.3f | %zu | %.1f |\n",
                      PhantomName(phantom),
                      oneSided ? "one-sided" : "full",
                      noise,
                      r,
                      res.NearFraction,
                      res.Graph.Precision,
                      res.Graph.Recall,
                      res.Graph.NumberOfComponents,
                      MeanAngularError(points, tree));
          std::fflush(stdout);
        }
      }
    }
  }
}

TEST(NoisyNormals, DISABLED_MeasurePointCloudNeighbourhood)
{
  std::printf("\n| phantom | noise/spacing | neighbourhood | angle deg | near (truth sign) | P | R | near (vote) | P | R | comp |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (Phantom phantom : { Phantom::YBranch, Phantom::Cylinder })
  {
    const TubeTree tree = MakePhantom(phantom);
    const double   rmax = 1.2 * tree.GetMaximumRadius();
    for (double noise : { 0.1, 0.2, 0.3 })
    {
      const auto   cloud = MakeNoisyCloud(tree, true, noise * CloudSpacing);
      const double nn = MeanNearestNeighbourDistance(cloud);
      struct Choice
      {
        unsigned int k;
        double       radius;
        std::string  name;
      };
      std::vector<Choice> choices{ { 8, 0.0, "k=8" },
                                   { 16, 0.0, "k=16" },
                                   { 32, 0.0, "k=32" },
                                   { 0, 1.0 * nn, "r=1 nn" },
                                   { 0, 2.0 * nn, "r=2 nn" },
                                   { 0, 3.0 * nn, "r=3 nn" } };
      for (const auto & c : choices)
      {
        const auto truthSigned = CloudPoints(cloud, c.k, c.radius, true, nn, rmax);
        const auto voted = CloudPoints(cloud, c.k, c.radius, false, nn, rmax);
        const auto a = Vote(truthSigned, tree, nn);
        const auto b = Vote(voted, tree, nn);
        std::printf("| %s | %.1f | %s (nn %.3f mm) | %.1f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %zu |\n",
                    PhantomName(phantom),
                    noise,
                    c.name.c_str(),
                    nn,
                    MeanAngularError(truthSigned, tree, true),
                    a.NearFraction,
                    a.Graph.Precision,
                    a.Graph.Recall,
                    b.NearFraction,
                    b.Graph.Precision,
                    b.Graph.Recall,
                    b.Graph.NumberOfComponents);
        std::fflush(stdout);
      }
    }
  }
}

TEST(NoisyNormals, DISABLED_MeasureGradientSigma)
{
  std::printf("\n| phantom | mask | sigma (voxels) | points | angle deg | near | P | R | comp |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (Phantom phantom : { Phantom::YBranch, Phantom::Cylinder })
  {
    const TubeTree tree = MakePhantom(phantom);
    for (Roughness roughness : { Roughness::Clean, Roughness::Flipped, Roughness::Cavities, Roughness::Both })
    {
      const auto mask = MakeRoughMask(tree, roughness);
      for (double sigma : { 0.5, 1.0, 1.5, std::sqrt(3.0), 2.0, 3.0 })
      {
        const auto points = MaskPoints(mask, sigma);
        const auto res = Vote(points, tree, VoxelSpacing);
        std::printf("| %s | %s | %.2f | %lu | %.1f | %.3f | %.3f | %.3f | %zu |\n",
                    PhantomName(phantom),
                    RoughnessName(roughness),
                    sigma,
                    static_cast<unsigned long>(points->GetNumberOfPoints()),
                    MeanAngularError(points, tree),
                    res.NearFraction,
                    res.Graph.Precision,
                    res.Graph.Recall,
                    res.Graph.NumberOfComponents);
        std::fflush(stdout);
      }
      if (roughness == Roughness::Cavities || roughness == Roughness::Both)
      {
        const auto res = Vote(MaskPoints(mask, 0.0, false), tree, VoxelSpacing);
        std::printf("| %s | %s, FillHoles off | default | - | - | %.3f | %.3f | %.3f | %zu |\n",
                    PhantomName(phantom),
                    RoughnessName(roughness),
                    res.NearFraction,
                    res.Graph.Precision,
                    res.Graph.Recall,
                    res.Graph.NumberOfComponents);
      }
    }
  }
}

// Performance (issue 9): smoothing the normals of a 1M-face mesh must cost
// less than the accumulation step. A noisy (0.3 edge) full cylinder, r = 2 mm,
// edge 0.1 mm, 400 mm long: 1.0M faces; grid step = the mean edge length (the
// CLI default), r_max = 2.4 mm, so d_acc = 2.88 mm = ~29 voxels per ray.
// Wall times with the filters' default number of work units.
TEST(NoisyNormals, DISABLED_TimeSmoothingVersusAccumulation1MFaces)
{
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
  };
  const TubeTree tree = TubeTree::MakeCylinder(400.0, 2.0);
  MeshOptions    options;
  options.EdgeLength = 0.1;
  options.VertexNoiseSigma = 0.03;
  options.FillJunctions = false;
  const auto mesh = ToITKMesh(MakeTubeMesh(tree, options));
  std::printf("faces: %lu\n", static_cast<unsigned long>(mesh->GetNumberOfCells()));

  auto raw = MeshFilterType::New();
  raw->SetInput(mesh);
  raw->SetNormalSmoothingRadius(0.0);
  auto t0 = Clock::now();
  raw->Update();
  auto t1 = Clock::now();
  const double edge = raw->GetMeanEdgeLength();
  std::printf("face normals (no smoothing): %.3f s, mean edge %.4f mm\n", seconds(t0, t1), edge);

  auto smoothed = MeshFilterType::New();
  smoothed->SetInput(mesh);
  t0 = Clock::now();
  smoothed->Update();
  t1 = Clock::now();
  std::printf("face normals + built-in smoothing (2 x edge): %.3f s\n", seconds(t0, t1));

  auto smooth = itk::OrientedPointSetNormalSmoothingFilter<PointSetType>::New();
  smooth->SetInput(raw->GetOutput());
  smooth->SetNormalSmoothingRadius(2.0 * edge);
  smooth->SetWeights(raw->GetFaceAreas());
  t0 = Clock::now();
  smooth->Update();
  t1 = Clock::now();
  const double smoothingTime = seconds(t0, t1);
  std::printf("OrientedPointSetNormalSmoothingFilter (2 x edge, area weights): %.3f s\n", smoothingTime);

  using AccumulationFilterType = itk::NormalAccumulationImageFilter<PointSetType>;
  auto accumulation = AccumulationFilterType::New();
  accumulation->SetInput(smooth->GetOutput());
  accumulation->SetMaximumRadius(2.4);
  AccumulationFilterType::SpacingType spacing;
  spacing.Fill(edge);
  accumulation->SetSpacing(spacing);
  t0 = Clock::now();
  accumulation->Update();
  t1 = Clock::now();
  const double accumulationTime = seconds(t0, t1);
  const auto   size = accumulation->GetOutput()->GetLargestPossibleRegion().GetSize();
  std::printf("NormalAccumulationImageFilter: %.3f s (%lu x %lu x %lu voxels, %lu visits)\n",
              accumulationTime,
              static_cast<unsigned long>(size[0]),
              static_cast<unsigned long>(size[1]),
              static_cast<unsigned long>(size[2]),
              static_cast<unsigned long>(accumulation->GetNumberOfVisits()));

  using ConfidenceFilterType = itk::AccumulationConfidenceImageFilter<PointSetType, AccumulationFilterType::OutputImageType>;
  auto confidence = ConfidenceFilterType::New();
  confidence->SetAccumulationImage(accumulation->GetOutput());
  confidence->SetPointSet(smooth->GetOutput());
  confidence->SetMaximumRadius(2.4);
  t0 = Clock::now();
  confidence->Update();
  t1 = Clock::now();
  std::printf("AccumulationConfidenceImageFilter: %.3f s\n", seconds(t0, t1));
  std::printf("smoothing / accumulation = %.2f\n", smoothingTime / accumulationTime);
  EXPECT_LT(smoothingTime, accumulationTime);
}
