/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkPointCloudNormalEstimationFilter.h"

#include "itkPointSet.h"

#include "itkOrientedPointSetTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

namespace
{
using CloudType = itk::PointSet<float, 3>;    // no normals
using HintedType = itk::OrientedPointSet3;    // normals given
using PointSetType = itk::OrientedPointSet3;
using FilterType = itk::PointCloudNormalEstimationFilter<CloudType>;
using HintedFilterType = itk::PointCloudNormalEstimationFilter<HintedType>;

static_assert(!FilterType::InputHasVectorPixels, "scalar pixels carry no orientation");
static_assert(HintedFilterType::InputHasVectorPixels, "covariant vectors carry orientation");

constexpr double Pi = 3.14159265358979323846;
constexpr double Radius = 5.0;

/** Points on the cylinder x^2 + y^2 = 25 (mm), z in [0, 20), about 0.26 x
 * 0.5 mm apart, with a 0.01 mm jitter. */
template <typename TPointSet>
typename TPointSet::Pointer
MakeCylinderCloud(bool withInwardNormals, unsigned int seed = 3)
{
  auto                                   cloud = TPointSet::New();
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::uniform_real_distribution<double> tilt(-0.3, 0.3);
  itk::IdentifierType                    id = 0;
  for (unsigned int j = 0; j < 40; ++j)
  {
    for (unsigned int i = 0; i < 120; ++i)
    {
      const double                  t = 2.0 * Pi * i / 120.0;
      typename TPointSet::PointType p;
      p[0] = Radius * std::cos(t) + jitter(rng);
      p[1] = Radius * std::sin(t) + jitter(rng);
      p[2] = 0.5 * j + jitter(rng);
      cloud->SetPoint(id, p);
      if constexpr (std::is_same<TPointSet, HintedType>::value)
      {
        if (withInwardNormals)
        {
          // A rough inward hint, up to ~40 degrees off.
          typename TPointSet::PixelType n;
          n[0] = -std::cos(t) + tilt(rng);
          n[1] = -std::sin(t) + tilt(rng);
          n[2] = tilt(rng);
          cloud->SetPointData(id, n);
        }
      }
      ++id;
    }
  }
  return cloud;
}

/** |cos| of the angle between normal i and the radial direction, and the
 * signed cosine with the inward radial direction. */
void
RadialCosines(const PointSetType * ps, itk::IdentifierType i, double & absCos, double & inwardCos)
{
  const auto   p = ps->GetPoint(i);
  const auto   n = ps->GetPointData()->ElementAt(i);
  const double r = std::hypot(p[0], p[1]);
  inwardCos = -(p[0] * n[0] + p[1] * n[1]) / (r * n.GetNorm());
  absCos = std::abs(inwardCos);
}
} // namespace

TEST(PointCloudNormalEstimationFilter, CylinderNormalsAreRadialUpToSign)
{
  auto cloud = MakeCylinderCloud<CloudType>(false);
  auto filter = FilterType::New();
  filter->SetInput(cloud);
  filter->Update();
  const PointSetType * out = filter->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), cloud->GetNumberOfPoints());
  EXPECT_EQ(filter->GetNumberOfSkippedPoints(), 0u);
  EXPECT_FALSE(filter->GetOrientedByInputNormals());
  const double cos3 = std::cos(3.0 * Pi / 180.0);
  for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double absCos, inwardCos;
    RadialCosines(out, i, absCos, inwardCos);
    ASSERT_GT(absCos, cos3) << "point " << i;
    const auto   n = out->GetPointData()->ElementAt(i);
    EXPECT_NEAR(n.GetNorm(), 1.0, 1e-5);
    // Deterministic sign: the largest-magnitude component is positive.
    unsigned int largest = 0;
    for (unsigned int d = 1; d < 3; ++d)
    {
      largest = (std::abs(n[d]) > std::abs(n[largest])) ? d : largest;
    }
    EXPECT_GT(n[largest], 0.0F);
    EXPECT_EQ(filter->GetPointIds()[i], i);
  }
}

TEST(PointCloudNormalEstimationFilter, InputNormalsOrientTheResult)
{
  auto cloud = MakeCylinderCloud<HintedType>(true);
  auto filter = HintedFilterType::New();
  filter->SetInput(cloud);
  filter->Update();
  EXPECT_TRUE(filter->GetOrientedByInputNormals());
  std::ostringstream os;
  filter->Print(os);
  EXPECT_NE(os.str().find("NumberOfNeighbors: 16"), std::string::npos);
  const PointSetType * out = filter->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), cloud->GetNumberOfPoints());
  const double cos3 = std::cos(3.0 * Pi / 180.0);
  for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double absCos, inwardCos;
    RadialCosines(out, i, absCos, inwardCos);
    ASSERT_GT(inwardCos, cos3) << "point " << i; // inward, not just radial
  }
}

TEST(PointCloudNormalEstimationFilter, RadiusNeighbourhoodSkipsIsolatedPoints)
{
  auto                cloud = MakeCylinderCloud<CloudType>(false);
  CloudType::PointType far;
  far.Fill(100.0);
  cloud->SetPoint(cloud->GetNumberOfPoints(), far);
  auto filter = FilterType::New();
  filter->SetInput(cloud);
  filter->SetNeighborhoodRadius(1.0);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfSkippedPoints(), 1u);
  const PointSetType * out = filter->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), cloud->GetNumberOfPoints() - 1);
  const double cos3 = std::cos(3.0 * Pi / 180.0);
  for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    double absCos, inwardCos;
    RadialCosines(out, i, absCos, inwardCos);
    ASSERT_GT(absCos, cos3) << "point " << i;
  }
}

TEST(PointCloudNormalEstimationFilter, ResultIndependentOfThreadCount)
{
  for (const double radius : { 0.0, 1.0 })
  {
    auto                  cloud = MakeCylinderCloud<HintedType>(true);
    PointSetType::Pointer reference;
    for (unsigned int threads : { 1u, 2u, 8u })
    {
      auto filter = HintedFilterType::New();
      filter->SetInput(cloud);
      filter->SetNeighborhoodRadius(radius);
      filter->SetNumberOfWorkUnits(threads);
      filter->Update();
      PointSetType::Pointer out = filter->GetOutput();
      out->DisconnectPipeline();
      if (!reference)
      {
        reference = out;
        continue;
      }
      ASSERT_TRUE(itk::testing::IdenticalOrientedPoints(*out, *reference))
        << "threads " << threads << " radius " << radius;
    }
  }
}

TEST(PointCloudNormalEstimationFilter, BadInputsThrow)
{
  {
    auto filter = FilterType::New();
    filter->SetInput(CloudType::New());
    EXPECT_THROW(filter->Update(), itk::ExceptionObject); // no points
  }
  {
    auto filter = FilterType::New();
    filter->SetInput(MakeCylinderCloud<CloudType>(false));
    filter->SetNumberOfNeighbors(2);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    auto filter = FilterType::New();
    filter->SetInput(MakeCylinderCloud<CloudType>(false));
    filter->SetNeighborhoodRadius(-1.0);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    auto cloud = CloudType::New(); // collinear points: no plane anywhere
    for (unsigned int i = 0; i < 30; ++i)
    {
      CloudType::PointType p;
      p.Fill(0.5 * i);
      cloud->SetPoint(i, p);
    }
    auto filter = FilterType::New();
    filter->SetInput(cloud);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    auto                 cloud = MakeCylinderCloud<CloudType>(false);
    CloudType::PointType p;
    p.Fill(std::numeric_limits<float>::infinity());
    cloud->SetPoint(5, p);
    auto filter = FilterType::New();
    filter->SetInput(cloud);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
}

TEST(PointCloudNormalEstimationFilter, MedianPlaneResidualMeasuresTheNoise)
{
  // A 40 x 40 grid on the plane z = 0 (spacing 0.1), then the same grid with
  // z = +/- a on a checkerboard: the neighbours' RMS distance to their
  // fitted plane is 0 and then close to a (the plane fits z = 0 by symmetry).
  for (const double a : { 0.0, 0.02 })
  {
    auto                  cloud = CloudType::New();
    itk::IdentifierType   id = 0;
    for (int i = 0; i < 40; ++i)
    {
      for (int j = 0; j < 40; ++j)
      {
        CloudType::PointType p;
        p[0] = 0.1F * static_cast<float>(i);
        p[1] = 0.1F * static_cast<float>(j);
        p[2] = static_cast<float>((i + j) % 2 == 0 ? a : -a);
        cloud->SetPoint(id++, p);
      }
    }
    auto filter = FilterType::New();
    filter->SetInput(cloud);
    filter->Update();
    EXPECT_NEAR(filter->GetMedianPlaneResidual(), a, 0.15 * a + 1e-6) << "a = " << a;
  }
}
