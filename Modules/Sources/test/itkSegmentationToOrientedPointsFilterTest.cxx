/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkSegmentationToOrientedPointsFilter.h"

#include "itkBinaryFillholeImageFilter.h"
#include "itkGradientRecursiveGaussianImageFilter.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkVersor.h"

#include "itkOrientedPointSetTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>

namespace
{
using LabelImageType = itk::Image<unsigned char, 3>;
using FloatImageType = itk::Image<float, 3>;
using FilterType = itk::SegmentationToOrientedPointsFilter<LabelImageType>;
using PointSetType = itk::OrientedPointSet3;
using VectorType = itk::Vector<double, 3>;
using PhysicalPoint = itk::Point<double, 3>;
using itk::SizeValueType;

constexpr double Pi = 3.14159265358979323846;

/** An anisotropic (0.5, 0.7, 1.2 mm), rotated, off-origin grid of 50 x 40 x 24
 * voxels, filled by a function of the physical voxel centre. */
template <typename TImage>
typename TImage::Pointer
MakeImage(const std::function<typename TImage::PixelType(const PhysicalPoint &)> & value)
{
  auto                         image = TImage::New();
  typename TImage::SizeType    size = { { 50, 40, 24 } };
  typename TImage::SpacingType spacing;
  spacing[0] = 0.5;
  spacing[1] = 0.7;
  spacing[2] = 1.2;
  typename TImage::PointType origin;
  origin[0] = 10.0;
  origin[1] = -5.0;
  origin[2] = 3.0;
  itk::Versor<double> rotation;
  VectorType          axis;
  axis[0] = 1.0;
  axis[1] = 2.0;
  axis[2] = 3.0;
  rotation.Set(axis / axis.GetNorm(), 0.6);
  image->SetRegions(size);
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(rotation.GetMatrix());
  image->Allocate();
  for (itk::ImageRegionIteratorWithIndex<TImage> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    PhysicalPoint p;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(value(p));
  }
  return image;
}

/** Physical centre of the grid above. */
PhysicalPoint
GridCentre()
{
  auto image = MakeImage<LabelImageType>([](const PhysicalPoint &) { return 0; });
  itk::ContinuousIndex<double, 3> c;
  c[0] = 24.5;
  c[1] = 19.5;
  c[2] = 11.5;
  PhysicalPoint p;
  image->TransformContinuousIndexToPhysicalPoint(c, p);
  return p;
}

double
VoxelDiagonal()
{
  return std::sqrt(0.5 * 0.5 + 0.7 * 0.7 + 1.2 * 1.2);
}

double
AngleDegrees(const VectorType & a, const PointSetType::PixelType & n)
{
  const double c = (a[0] * n[0] + a[1] * n[1] + a[2] * n[2]) / (a.GetNorm() * n.GetNorm());
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / Pi;
}

PhysicalPoint
ToPoint(const PointSetType::PointType & q)
{
  PhysicalPoint p;
  for (unsigned int d = 0; d < 3; ++d)
  {
    p[d] = q[d];
  }
  return p;
}

constexpr double BallRadius = 6.0;

LabelImageType::Pointer
MakeBall(double cavityRadius = 0.0)
{
  const PhysicalPoint c = GridCentre();
  return MakeImage<LabelImageType>([c, cavityRadius](const PhysicalPoint & p) -> unsigned char {
    const double r = p.EuclideanDistanceTo(c);
    return (r < BallRadius && r >= cavityRadius) ? 1 : 0;
  });
}

struct BallErrors
{
  double maxDistance{ 0.0 };
  double meanDistance{ 0.0 };
  double maxAngle{ 0.0 };
};

BallErrors
MeasureBall(const PointSetType * ps)
{
  const PhysicalPoint c = GridCentre();
  BallErrors          e;
  const auto          n = ps->GetNumberOfPoints();
  for (itk::IdentifierType i = 0; i < n; ++i)
  {
    const PhysicalPoint p = ToPoint(ps->GetPoint(i));
    const double        dist = std::abs(p.EuclideanDistanceTo(c) - BallRadius);
    e.maxDistance = std::max(e.maxDistance, dist);
    e.meanDistance += dist / n;
    e.maxAngle = std::max(e.maxAngle, AngleDegrees(c - p, ps->GetPointData()->ElementAt(i)));
  }
  return e;
}
} // namespace

TEST(SegmentationToOrientedPointsFilter, BallOnRotatedAnisotropicGrid)
{
  auto filter = FilterType::New();
  filter->SetInput(MakeBall());
  filter->Update();
  const PointSetType * out = filter->GetOutput();
  ASSERT_GT(out->GetNumberOfPoints(), 500u);
  EXPECT_EQ(out->GetPointData()->Size(), out->GetNumberOfPoints());
  EXPECT_NEAR(filter->GetEffectiveSigma(), VoxelDiagonal(), 1e-12);
  EXPECT_EQ(filter->GetNumberOfZeroGradientVoxels(), 0u);
  EXPECT_EQ(filter->GetNumberOfBoundaryVoxels(), out->GetNumberOfPoints());
  EXPECT_EQ(filter->GetNumberOfFilledVoxels(), 0u);
  EXPECT_EQ(filter->GetVoxelIndices().size(), out->GetNumberOfPoints());
  const BallErrors e = MeasureBall(out);
  std::cout << "voxel centres: max distance " << e.maxDistance << " mm, mean " << e.meanDistance
            << " mm, max angle " << e.maxAngle << " deg" << std::endl;
  EXPECT_LT(e.maxDistance, VoxelDiagonal());
  EXPECT_LT(e.maxAngle, 15.0);
  for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    EXPECT_NEAR(out->GetPointData()->ElementAt(i).GetNorm(), 1.0, 1e-5);
  }
}

TEST(SegmentationToOrientedPointsFilter, SubVoxelPositioningMovesSamplesOntoTheSurface)
{
  auto ball = MakeBall();
  auto centres = FilterType::New();
  centres->SetInput(ball);
  centres->Update();
  auto subVoxel = FilterType::New();
  subVoxel->SetInput(ball);
  subVoxel->SubVoxelPositioningOn();
  subVoxel->Update();
  ASSERT_EQ(subVoxel->GetOutput()->GetNumberOfPoints(), centres->GetOutput()->GetNumberOfPoints());
  const BallErrors a = MeasureBall(centres->GetOutput());
  const BallErrors b = MeasureBall(subVoxel->GetOutput());
  std::cout << "mean distance to the sphere: centres " << a.meanDistance << " mm, sub-voxel " << b.meanDistance
            << " mm" << std::endl;
  EXPECT_LT(b.maxDistance, VoxelDiagonal());
  EXPECT_LT(b.meanDistance, 0.5 * a.meanDistance);
  EXPECT_LT(b.meanDistance, 0.2);
  EXPECT_NEAR(subVoxel->GetEffectiveSubVoxelSigma(), 0.5 * VoxelDiagonal(), 1e-12);
  // Normals do not depend on the positioning.
  for (itk::IdentifierType i = 0; i < centres->GetOutput()->GetNumberOfPoints(); ++i)
  {
    ASSERT_EQ(subVoxel->GetOutput()->GetPointData()->ElementAt(i), centres->GetOutput()->GetPointData()->ElementAt(i));
  }
}

TEST(SegmentationToOrientedPointsFilter, SigmaTamesANoisyBoundary)
{
  // 35% of the voxels within 0.7 mm of the sphere are flipped.
  const PhysicalPoint                    c = GridCentre();
  std::mt19937                           rng(11);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  auto noisy = MakeImage<LabelImageType>([&](const PhysicalPoint & p) -> unsigned char {
    const double r = p.EuclideanDistanceTo(c);
    const bool   inside = r < BallRadius;
    const bool   flip = std::abs(r - BallRadius) < 0.7 && coin(rng) < 0.35;
    return (inside != flip) ? 1 : 0;
  });
  auto meanAngle = [&](double sigma) {
    auto filter = FilterType::New();
    filter->SetInput(noisy);
    filter->SetSigma(sigma);
    filter->Update();
    const PointSetType * out = filter->GetOutput();
    double               sum = 0.0;
    for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
    {
      sum += AngleDegrees(c - ToPoint(out->GetPoint(i)), out->GetPointData()->ElementAt(i));
    }
    return sum / out->GetNumberOfPoints();
  };
  const double sharp = meanAngle(0.3);
  const double automatic = meanAngle(0.0);
  std::cout << "noisy boundary, mean normal error: sigma 0.3 mm " << sharp << " deg, automatic " << automatic
            << " deg" << std::endl;
  EXPECT_LT(automatic, 12.0);
  EXPECT_LT(automatic, 0.7 * sharp);
}

TEST(SegmentationToOrientedPointsFilter, CylinderNormalsPointToTheAxis)
{
  // An oblique cylinder (radius 4 mm) crossing the whole image: its ends are
  // cut by the image border, where voxels count as boundary.
  const PhysicalPoint c = GridCentre();
  VectorType          axis;
  axis[0] = 0.3;
  axis[1] = -0.5;
  axis[2] = 0.8;
  axis.Normalize();
  auto distanceToAxis = [c, axis](const PhysicalPoint & p, VectorType * towardAxis) {
    const VectorType v = p - c;
    const VectorType radial = v - (v * axis) * axis;
    if (towardAxis)
    {
      *towardAxis = -radial;
    }
    return radial.GetNorm();
  };
  auto image = MakeImage<LabelImageType>(
    [&](const PhysicalPoint & p) -> unsigned char { return distanceToAxis(p, nullptr) < 4.0 ? 1 : 0; });
  auto filter = FilterType::New();
  filter->SetInput(image);
  filter->Update();
  const PointSetType * out = filter->GetOutput();
  const auto           size = image->GetLargestPossibleRegion().GetSize();
  SizeValueType        onBorder = 0;
  SizeValueType        checked = 0;
  for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const auto & idx = filter->GetVoxelIndices()[i];
    bool         nearBorder = false;
    bool         atBorder = false;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double margin = 3.0 * VoxelDiagonal() / image->GetSpacing()[d];
      nearBorder = nearBorder || idx[d] < margin || idx[d] > size[d] - 1 - margin;
      atBorder = atBorder || idx[d] == 0 || idx[d] == static_cast<itk::IndexValueType>(size[d] - 1);
    }
    onBorder += atBorder ? 1 : 0;
    if (nearBorder)
    {
      continue;
    }
    VectorType   toward;
    const double r = distanceToAxis(ToPoint(out->GetPoint(i)), &toward);
    ASSERT_LT(std::abs(r - 4.0), VoxelDiagonal()) << "point " << i;
    ASSERT_LT(AngleDegrees(toward, out->GetPointData()->ElementAt(i)), 15.0) << "point " << i;
    ++checked;
  }
  EXPECT_GT(checked, 300u);
  EXPECT_GT(onBorder, 0u); // the cut ends are sampled too
}

TEST(SegmentationToOrientedPointsFilter, EnclosedCavityIsFilledByDefault)
{
  const double cavityRadius = 2.5;
  auto         hollow = MakeBall(cavityRadius);
  auto         solid = MakeBall();
  SizeValueType cavityVoxels = 0;
  for (itk::ImageRegionConstIterator<LabelImageType> a(hollow, hollow->GetLargestPossibleRegion()),
       b(solid, solid->GetLargestPossibleRegion());
       !a.IsAtEnd();
       ++a, ++b)
  {
    cavityVoxels += (a.Get() != b.Get()) ? 1 : 0;
  }
  ASSERT_GT(cavityVoxels, 20u);

  auto filled = FilterType::New();
  filled->SetInput(hollow);
  filled->Update();
  EXPECT_EQ(filled->GetNumberOfFilledVoxels(), cavityVoxels);
  const PhysicalPoint c = GridCentre();
  for (itk::IdentifierType i = 0; i < filled->GetOutput()->GetNumberOfPoints(); ++i)
  {
    ASSERT_GT(ToPoint(filled->GetOutput()->GetPoint(i)).EuclideanDistanceTo(c), BallRadius - VoxelDiagonal());
  }
  EXPECT_LT(MeasureBall(filled->GetOutput()).maxAngle, 15.0);

  auto kept = FilterType::New();
  kept->SetInput(hollow);
  kept->FillHolesOff();
  kept->Update();
  EXPECT_EQ(kept->GetNumberOfFilledVoxels(), 0u);
  SizeValueType inner = 0;
  for (itk::IdentifierType i = 0; i < kept->GetOutput()->GetNumberOfPoints(); ++i)
  {
    inner += ToPoint(kept->GetOutput()->GetPoint(i)).EuclideanDistanceTo(c) < cavityRadius + VoxelDiagonal() ? 1 : 0;
  }
  EXPECT_GT(inner, 10u);
  EXPECT_EQ(kept->GetOutput()->GetNumberOfPoints(), filled->GetOutput()->GetNumberOfPoints() + inner);
}

// The cavity filling fills exactly what ITK's BinaryFillholeImageFilter
// (FullyConnected off) fills, on a random porous block: many cavities, some
// touching others or the outside only through an edge or a corner (which
// face connectivity does not join), and background reaching the image
// border.
TEST(SegmentationToOrientedPointsFilter, CavitiesFilledAsBinaryFillhole)
{
  auto                        image = LabelImageType::New();
  const LabelImageType::SizeType size = { { 26, 22, 18 } };
  image->SetRegions(LabelImageType::RegionType(size));
  image->Allocate(true);
  std::mt19937                          random(7);
  std::bernoulli_distribution           solid(0.72);
  for (itk::ImageRegionIteratorWithIndex<LabelImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd();
       ++it)
  {
    const auto & i = it.GetIndex();
    // A porous block inside a background frame, plus a solid bar that runs
    // to the image border.
    const bool inBlock = i[0] >= 3 && i[0] < 23 && i[1] >= 3 && i[1] < 19 && i[2] >= 2 && i[2] < 16;
    const bool bar = i[1] == 10 && i[2] == 9 && i[0] < 3;
    it.Set((inBlock && solid(random)) || bar ? 1 : 0);
  }
  auto fill = itk::BinaryFillholeImageFilter<LabelImageType>::New();
  fill->SetInput(image);
  fill->SetForegroundValue(1);
  fill->SetFullyConnected(false);
  fill->Update();
  SizeValueType expected = 0;
  for (itk::ImageRegionConstIterator<LabelImageType> a(image, image->GetLargestPossibleRegion()),
       b(fill->GetOutput(), image->GetLargestPossibleRegion());
       !a.IsAtEnd();
       ++a, ++b)
  {
    expected += (a.Get() == 0 && b.Get() != 0) ? 1 : 0;
  }
  ASSERT_GT(expected, 100u); // the block has many cavities

  auto filter = FilterType::New();
  filter->SetInput(image);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfFilledVoxels(), expected);
}

TEST(SegmentationToOrientedPointsFilter, LabelAndThresholdModes)
{
  const PhysicalPoint c = GridCentre();
  // Label 2 is the ball, label 1 a slab elsewhere: Label mode keeps the ball.
  auto labels = MakeImage<LabelImageType>([c](const PhysicalPoint & p) -> unsigned char {
    if (p.EuclideanDistanceTo(c) < BallRadius)
    {
      return 2;
    }
    return (p[2] - c[2] > 9.0) ? 1 : 0;
  });
  auto byLabel = FilterType::New();
  byLabel->SetInput(labels);
  byLabel->SetForegroundMode(FilterType::ForegroundModeEnum::Label);
  byLabel->SetLabel(2);
  byLabel->Update();
  std::ostringstream os;
  byLabel->Print(os);
  EXPECT_NE(os.str().find("ForegroundMode: Label"), std::string::npos);
  EXPECT_NE(os.str().find("Label: 2"), std::string::npos);
  auto reference = FilterType::New();
  reference->SetInput(MakeBall());
  reference->Update();
  ASSERT_EQ(byLabel->GetOutput()->GetNumberOfPoints(), reference->GetOutput()->GetNumberOfPoints());
  EXPECT_LT(MeasureBall(byLabel->GetOutput()).maxDistance, VoxelDiagonal());

  // A signed distance (negative inside) thresholded at 0: the same ball.
  using FloatFilterType = itk::SegmentationToOrientedPointsFilter<FloatImageType>;
  auto levelSet = MakeImage<FloatImageType>(
    [c](const PhysicalPoint & p) { return static_cast<float>(p.EuclideanDistanceTo(c) - BallRadius); });
  auto byThreshold = FloatFilterType::New();
  byThreshold->SetInput(levelSet);
  byThreshold->SetForegroundMode(FloatFilterType::ForegroundModeEnum::Threshold);
  byThreshold->Update();
  ASSERT_EQ(byThreshold->GetOutput()->GetNumberOfPoints(), reference->GetOutput()->GetNumberOfPoints());
  for (itk::IdentifierType i = 0; i < reference->GetOutput()->GetNumberOfPoints(); ++i)
  {
    ASSERT_EQ(byThreshold->GetOutput()->GetPoint(i), reference->GetOutput()->GetPoint(i));
  }
  // InsideIsBelow off selects the complement, which touches the image border.
  byThreshold->InsideIsBelowOff();
  byThreshold->Update();
  EXPECT_GT(byThreshold->GetOutput()->GetNumberOfPoints(), reference->GetOutput()->GetNumberOfPoints());
}

TEST(SegmentationToOrientedPointsFilter, ResultIndependentOfThreadCount)
{
  // The boundary voxels are cut into blocks of 256 computed in parallel.
  for (const bool subVoxel : { false, true })
  {
    auto                  image = MakeBall(2.5);
    PointSetType::Pointer reference;
    for (unsigned int threads : { 1u, 2u, 8u })
    {
      auto filter = FilterType::New();
      filter->SetInput(image);
      filter->SetSubVoxelPositioning(subVoxel);
      filter->SetNumberOfWorkUnits(threads);
      filter->Update();
      PointSetType::Pointer out = filter->GetOutput();
      out->DisconnectPipeline();
      if (!reference)
      {
        reference = out;
        ASSERT_GT(out->GetNumberOfPoints(), 256u);
        continue;
      }
      ASSERT_TRUE(itk::testing::IdenticalOrientedPoints(*out, *reference))
        << "threads " << threads << " sub-voxel " << subVoxel;
    }
  }
}

TEST(SegmentationToOrientedPointsFilter, BadInputsThrow)
{
  {
    auto filter = FilterType::New();
    filter->SetInput(MakeImage<LabelImageType>([](const PhysicalPoint &) { return 0; }));
    EXPECT_THROW(filter->Update(), itk::ExceptionObject); // empty mask
  }
  {
    auto filter = FilterType::New();
    filter->SetInput(MakeImage<LabelImageType>([](const PhysicalPoint &) { return 3; }));
    EXPECT_THROW(filter->Update(), itk::ExceptionObject); // all foreground
  }
  {
    auto filter = FilterType::New();
    filter->SetInput(MakeBall());
    filter->SetSigma(-1.0);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    auto filter = FilterType::New();
    filter->SetInput(MakeBall());
    filter->SetForegroundMode(FilterType::ForegroundModeEnum::Label);
    filter->SetLabel(7); // no voxel has label 7
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
}

TEST(SegmentationToOrientedPointsFilter, BoundaryGradientAgreesWithTheRecursiveGaussian)
{
  // The former computation: GradientRecursiveGaussianImageFilter over the
  // whole (zero-padded) mask, on a lumpy shape (a ball with two off-centre
  // bumps) on the rotated anisotropic grid. The sampled Gaussian at the
  // boundary voxels gives the same normals within a tenth of a degree.
  const PhysicalPoint c = GridCentre();
  VectorType          shift;
  shift[0] = 4.0;
  shift[1] = -2.0;
  shift[2] = 1.0;
  const PhysicalPoint b1 = c + shift;
  const PhysicalPoint b2 = c - shift * 0.8;
  auto image = MakeImage<FloatImageType>([&](const PhysicalPoint & p) -> float {
    return (p.EuclideanDistanceTo(c) < 5.0 || p.EuclideanDistanceTo(b1) < 3.0 || p.EuclideanDistanceTo(b2) < 2.5) ? 1.0f : 0.0f;
  });
  using FloatFilterType = itk::SegmentationToOrientedPointsFilter<FloatImageType>;
  auto filter = FloatFilterType::New();
  filter->SetInput(image);
  filter->Update();
  const PointSetType * out = filter->GetOutput();
  ASSERT_GT(out->GetNumberOfPoints(), 500u);
  using GradientType = itk::GradientRecursiveGaussianImageFilter<FloatImageType, itk::Image<itk::CovariantVector<float, 3>, 3>>;
  auto gradient = GradientType::New();
  gradient->SetInput(image);
  gradient->SetSigma(filter->GetEffectiveSigma());
  gradient->SetUseImageDirection(true);
  gradient->Update();
  double worst = 0.0, mean = 0.0;
  for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const auto & g = gradient->GetOutput()->GetPixel(filter->GetVoxelIndices()[i]);
    VectorType   reference;
    for (unsigned int d = 0; d < 3; ++d)
      reference[d] = g[d];
    const double angle = AngleDegrees(reference, out->GetPointData()->ElementAt(i));
    worst = std::max(worst, angle);
    mean += angle / static_cast<double>(out->GetNumberOfPoints());
  }
  std::cout << "normals against the recursive Gaussian: max " << worst << " deg, mean " << mean << " deg" << std::endl;
  // Measured: max 0.092, mean 0.028 degrees.
  EXPECT_LT(worst, 0.2);
  EXPECT_LT(mean, 0.05);
}
