/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkOrientedPointSetNormalSmoothingFilter.h"

#include "itkCellNeighbourhood.h"

#include "itkMeshToOrientedPointsFilter.h"
#include "itkNormalOrientationVoteFilter.h"

#include "tvTriangleMesh.h"
#include "tvTubeTree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace
{
using PointSetType = itk::OrientedPointSet3;
using FilterType = itk::OrientedPointSetNormalSmoothingFilter<PointSetType>;
using itk::SizeValueType;

constexpr double Pi = 3.14159265358979323846;
constexpr double Radius = 5.0; // mm

/** Points on a cylinder of radius 5 mm about z, every ~0.25 mm (or
 * `nTheta` around and `nZ` rings `dz` apart), with inward radial normals
 * plus Gaussian noise (sigma per component), renormalised. */
PointSetType::Pointer
NoisyCylinder(double sigma, unsigned int seed = 3, unsigned int nTheta = 125, unsigned int nZ = 40, double dz = 0.25)
{
  auto                             points = PointSetType::New();
  std::mt19937                     rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  SizeValueType                    id = 0;
  for (unsigned int j = 0; j < nZ; ++j)
  {
    for (unsigned int i = 0; i < nTheta; ++i)
    {
      const double            t = 2.0 * Pi * i / nTheta;
      PointSetType::PointType p;
      p[0] = static_cast<float>(Radius * std::cos(t));
      p[1] = static_cast<float>(Radius * std::sin(t));
      p[2] = static_cast<float>(dz * j);
      double n[3] = { -std::cos(t) + sigma * gauss(rng), -std::sin(t) + sigma * gauss(rng), sigma * gauss(rng) };
      const double norm = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      PointSetType::PixelType v;
      for (unsigned int d = 0; d < 3; ++d)
      {
        v[d] = static_cast<float>(n[d] / norm);
      }
      points->SetPoint(id, p);
      points->SetPointData(id, v);
      ++id;
    }
  }
  return points;
}

/** Mean angle (degrees) between each normal and the inward radial direction. */
double
MeanAngularError(const PointSetType * points)
{
  double sum = 0.0;
  for (SizeValueType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    const auto & p = points->GetPoint(i);
    const auto & n = points->GetPointData()->ElementAt(i);
    const double r = std::hypot(p[0], p[1]);
    const double c = -(n[0] * p[0] + n[1] * p[1]) / (r * n.GetNorm());
    sum += std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / Pi;
  }
  return sum / points->GetNumberOfPoints();
}

PointSetType::Pointer
Smooth(const PointSetType * input, double radius, const std::vector<double> & weights = {}, int workUnits = 0)
{
  auto filter = FilterType::New();
  filter->SetInput(input);
  filter->SetNormalSmoothingRadius(radius);
  filter->SetWeights(weights);
  if (workUnits > 0)
  {
    filter->SetNumberOfWorkUnits(workUnits);
  }
  filter->Update();
  PointSetType::Pointer output = filter->GetOutput();
  output->DisconnectPipeline();
  return output;
}

double
Angle(const PointSetType::PixelType & a, const PointSetType::PixelType & b)
{
  const double c = (a * b) / (a.GetNorm() * b.GetNorm());
  return std::acos(std::max(-1.0, std::min(1.0, c)));
}

TEST(OrientedPointSetNormalSmoothingFilter, SmoothingReducesTheAngularError)
{
  const auto   noisy = NoisyCylinder(0.4);
  const double before = MeanAngularError(noisy);
  const double small = MeanAngularError(Smooth(noisy, 0.6));
  const double large = MeanAngularError(Smooth(noisy, 1.2));
  EXPECT_GT(before, 15.0);
  EXPECT_LT(small, 0.5 * before);
  EXPECT_LT(large, small);
  // The bias of averaging over a 1.2 mm cap of a 5 mm cylinder is tiny; the
  // residual is the noise averaged over ~70 neighbours.
  EXPECT_LT(large, 4.0);
  const auto smoothed = Smooth(noisy, 1.2);
  for (SizeValueType i = 0; i < smoothed->GetNumberOfPoints(); ++i)
  {
    ASSERT_NEAR(smoothed->GetPointData()->ElementAt(i).GetNorm(), 1.0, 1e-5);
    ASSERT_EQ(smoothed->GetPoint(i), noisy->GetPoint(i));
  }
}

TEST(OrientedPointSetNormalSmoothingFilter, RadiusZeroIsTheIdentity)
{
  auto noisy = NoisyCylinder(0.4);
  // A non-unit normal passes through untouched too.
  noisy->SetPointData(0, noisy->GetPointData()->ElementAt(0) * 3.0f);
  const auto out = Smooth(noisy, 0.0);
  ASSERT_EQ(out->GetNumberOfPoints(), noisy->GetNumberOfPoints());
  EXPECT_EQ(out->GetPointData()->CastToSTLConstContainer(), noisy->GetPointData()->CastToSTLConstContainer());
  EXPECT_EQ(out->GetPoints()->CastToSTLConstContainer(), noisy->GetPoints()->CastToSTLConstContainer());
  EXPECT_NE(out->GetPointData(), noisy->GetPointData());
}

// Two points 0.5 mm apart, normals x and y, radius 1 mm: each becomes the
// weighted mean (w0 x + w1 y) / |.|, so a heavier point pulls its neighbour.
TEST(OrientedPointSetNormalSmoothingFilter, WeightsGiveTheWeightedMean)
{
  auto                    points = PointSetType::New();
  PointSetType::PointType p;
  p.Fill(0.0f);
  PointSetType::PixelType nx(0.0f);
  PointSetType::PixelType ny(0.0f);
  nx[0] = 2.0f; // not unit: the unit normal is averaged
  ny[1] = 1.0f;
  points->SetPoint(0, p);
  points->SetPointData(0, nx);
  p[2] = 0.5f;
  points->SetPoint(1, p);
  points->SetPointData(1, ny);
  p[2] = 5.0f; // far away: unchanged (its own mean)
  points->SetPoint(2, p);
  points->SetPointData(2, ny * 4.0f);

  const auto equal = Smooth(points, 1.0);
  const auto heavy = Smooth(points, 1.0, { 3.0, 1.0, 1.0 });
  const double s2 = std::sqrt(0.5);
  const double s10 = std::sqrt(10.0);
  for (SizeValueType i = 0; i < 2; ++i)
  {
    EXPECT_NEAR(equal->GetPointData()->ElementAt(i)[0], s2, 1e-6);
    EXPECT_NEAR(equal->GetPointData()->ElementAt(i)[1], s2, 1e-6);
    EXPECT_NEAR(heavy->GetPointData()->ElementAt(i)[0], 3.0 / s10, 1e-6);
    EXPECT_NEAR(heavy->GetPointData()->ElementAt(i)[1], 1.0 / s10, 1e-6);
    EXPECT_NEAR(heavy->GetPointData()->ElementAt(i)[2], 0.0, 1e-7);
  }
  EXPECT_EQ(heavy->GetPointData()->ElementAt(2), ny);

  // On the noisy cylinder, a point of weight 100 drags its neighbours'
  // normals towards its own.
  const auto          noisy = NoisyCylinder(0.4);
  const SizeValueType centre = 20 * 125 + 60;
  std::vector<double> weights(noisy->GetNumberOfPoints(), 1.0);
  weights[centre] = 100.0;
  const auto plain = Smooth(noisy, 1.0);
  const auto pulled = Smooth(noisy, 1.0, weights);
  const auto heavyNormal = noisy->GetPointData()->ElementAt(centre);
  unsigned int neighbours = 0;
  for (SizeValueType i = 0; i < noisy->GetNumberOfPoints(); ++i)
  {
    if (noisy->GetPoint(i).EuclideanDistanceTo(noisy->GetPoint(centre)) < 1.0)
    {
      ++neighbours;
      EXPECT_LT(Angle(pulled->GetPointData()->ElementAt(i), heavyNormal),
                Angle(plain->GetPointData()->ElementAt(i), heavyNormal));
    }
    else
    {
      EXPECT_EQ(pulled->GetPointData()->ElementAt(i), plain->GetPointData()->ElementAt(i));
    }
  }
  EXPECT_GT(neighbours, 20u);
}

TEST(OrientedPointSetNormalSmoothingFilter, BitIdenticalForAnyNumberOfWorkUnits)
{
  const auto noisy = NoisyCylinder(0.4);
  std::vector<double> weights(noisy->GetNumberOfPoints());
  for (std::size_t i = 0; i < weights.size(); ++i)
  {
    weights[i] = 0.5 + static_cast<double>(i % 7);
  }
  const auto reference = Smooth(noisy, 1.0, weights, 1);
  for (const int workUnits : { 2, 8 })
  {
    const auto other = Smooth(noisy, 1.0, weights, workUnits);
    EXPECT_EQ(0,
              std::memcmp(&reference->GetPointData()->ElementAt(0),
                          &other->GetPointData()->ElementAt(0),
                          reference->GetNumberOfPoints() * sizeof(PointSetType::PixelType)))
      << workUnits << " work units";
  }
}

TEST(OrientedPointSetNormalSmoothingFilter, DenseSurfaceSmoothsASampleOfTheNeighbours)
{
  // 16 points per mm along both axes: about 1,150 neighbours within 1.2 mm
  // and 3,400 candidates per point, so the sums take every 7th point
  // (CellNeighbourhood::SampleStride). The residual noise is that of ~165
  // neighbours instead of ~1,150 (2.6 degrees of the 25 per point), still
  // below the sparse cylinder's (~70 neighbours).
  const auto dense = NoisyCylinder(0.4, 3, 500, 160, 0.0625);
  const auto sparse = NoisyCylinder(0.4);
  const itk::TubeVoteDetail::CellNeighbourhood<3> cells(
    dense->GetNumberOfPoints(), 1.2, [&](SizeValueType i, unsigned int k) { return dense->GetPoint(i)[k]; }, false);
  EXPECT_GE(cells.SampleStride(), 5u);
  const double denseError = MeanAngularError(Smooth(dense, 1.2));
  EXPECT_LT(denseError, 3.0);
  EXPECT_LT(denseError, 0.75 * MeanAngularError(Smooth(sparse, 1.2)));
  // The sample does not depend on the threads.
  const auto one = Smooth(dense, 1.2, {}, 1);
  const auto two = Smooth(dense, 1.2, {}, 2);
  EXPECT_EQ(0,
            std::memcmp(&one->GetPointData()->ElementAt(0),
                        &two->GetPointData()->ElementAt(0),
                        one->GetNumberOfPoints() * sizeof(PointSetType::PixelType)));
}

TEST(OrientedPointSetNormalSmoothingFilter, ZeroNormalStaysZero)
{
  auto noisy = NoisyCylinder(0.1);
  noisy->SetPointData(5, PointSetType::PixelType(0.0f));
  const auto out = Smooth(noisy, 1.0);
  EXPECT_EQ(out->GetPointData()->ElementAt(5), PointSetType::PixelType(0.0f));
  EXPECT_NEAR(out->GetPointData()->ElementAt(6).GetNorm(), 1.0, 1e-6);
}

TEST(OrientedPointSetNormalSmoothingFilter, PreconditionsThrow)
{
  const auto noisy = NoisyCylinder(0.1);
  EXPECT_THROW(Smooth(noisy, -1.0), itk::ExceptionObject);
  EXPECT_THROW(Smooth(noisy, std::numeric_limits<double>::infinity()), itk::ExceptionObject);
  EXPECT_THROW(Smooth(noisy, 1.0, { 1.0, 2.0 }), itk::ExceptionObject);
  std::vector<double> negative(noisy->GetNumberOfPoints(), 1.0);
  negative[3] = -1.0;
  EXPECT_THROW(Smooth(noisy, 1.0, negative), itk::ExceptionObject);
  EXPECT_THROW(Smooth(PointSetType::New(), 1.0), itk::ExceptionObject);
}

using MeshFilterType = itk::MeshToOrientedPointsFilter<tubevote::testing::ITKMeshType, PointSetType>;

MeshFilterType::Pointer
MeshPoints(const tubevote::testing::TriangleMesh & mesh, double radius)
{
  auto filter = MeshFilterType::New();
  filter->SetInput(tubevote::testing::ToITKMesh(mesh));
  filter->SetNormalSmoothingRadius(radius);
  filter->Update();
  return filter;
}

// The mesh filter's built-in smoothing is this filter with the face areas as
// weights (up to the float rounding of the intermediate points).
TEST(OrientedPointSetNormalSmoothingFilter, MatchesTheMeshFilterSmoothing)
{
  tubevote::testing::MeshOptions options;
  options.EdgeLength = 0.5;
  options.VertexNoiseSigma = 0.15;
  const auto mesh = tubevote::testing::MakeTubeMesh(tubevote::testing::TubeTree::MakeYBranch(), options);
  const auto builtIn = MeshPoints(mesh, 1.0);
  const auto raw = MeshPoints(mesh, 0.0);
  const auto out = Smooth(raw->GetOutput(), 1.0, raw->GetFaceAreas());
  ASSERT_EQ(out->GetNumberOfPoints(), builtIn->GetOutput()->GetNumberOfPoints());
  double worst = 0.0;
  for (SizeValueType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    worst = std::max(worst, Angle(out->GetPointData()->ElementAt(i), builtIn->GetOutput()->GetPointData()->ElementAt(i)));
  }
  EXPECT_LT(worst, 1e-3);
}

// Why the order matters: on a mesh with half of its faces flipped, smoothing
// the raw normals averages opposite vectors; orienting first (the vote) and
// smoothing after gives clean inward normals.
TEST(OrientedPointSetNormalSmoothingFilter, SmoothAfterTheOrientationVote)
{
  const auto tree = tubevote::testing::TubeTree::MakeYBranch();
  tubevote::testing::MeshOptions options;
  options.EdgeLength = 0.5;
  options.VertexNoiseSigma = 0.15;
  auto mesh = tubevote::testing::MakeTubeMesh(tree, options);
  tubevote::testing::FlipRandomFaces(mesh, 0.5, 9);
  const auto raw = MeshPoints(mesh, 0.0);
  const double spacing = raw->GetMeanEdgeLength();

  auto inwardFraction = [&tree](const PointSetType * points) {
    SizeValueType inward = 0;
    for (SizeValueType i = 0; i < points->GetNumberOfPoints(); ++i)
    {
      const auto &              p = points->GetPoint(i);
      const auto &              n = points->GetPointData()->ElementAt(i);
      tubevote::testing::Point3 q;
      for (unsigned int k = 0; k < 3; ++k)
      {
        q[k] = p[k];
      }
      const auto axis = tree.FindClosestAxisPoint(q).Point.Position;
      double     dot = 0.0;
      for (unsigned int k = 0; k < 3; ++k)
      {
        dot += n[k] * (axis[k] - q[k]);
      }
      inward += dot > 0.0 ? 1 : 0;
    }
    return static_cast<double>(inward) / points->GetNumberOfPoints();
  };

  using VoteType = itk::NormalOrientationVoteFilter<PointSetType>;
  const auto oriented = VoteType::OrientNormals(raw->GetOutput(), 2.0, VoteType::SpacingType(spacing));
  const auto after = Smooth(oriented, 2.0 * spacing, raw->GetFaceAreas());
  const auto before = Smooth(raw->GetOutput(), 2.0 * spacing, raw->GetFaceAreas());
  EXPECT_GE(inwardFraction(after), 0.995);
  EXPECT_LT(inwardFraction(before), 0.8);
}
} // namespace
