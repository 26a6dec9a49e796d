/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkMeshToOrientedPointsFilter.h"

#include "itkLineCell.h"
#include "itkMesh.h"
#include "itkQuadrilateralCell.h"
#include "itkTriangleCell.h"

#include "itkOrientedPointSetTestUtilities.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

namespace
{
using MeshType = itk::Mesh<float, 3>;
using CellType = MeshType::CellType;
using TriangleType = itk::TriangleCell<CellType>;
using QuadType = itk::QuadrilateralCell<CellType>;
using LineType = itk::LineCell<CellType>;
using FilterType = itk::MeshToOrientedPointsFilter<MeshType>;
using PointSetType = itk::OrientedPointSet3;

constexpr double       Pi = 3.14159265358979323846;
constexpr double       Radius = 5.0;
constexpr double       Height = 20.0;
constexpr unsigned int NTheta = 96;
constexpr unsigned int NZ = 40;

double
ThetaStep()
{
  return 2.0 * Pi / NTheta;
}

double
ZStep()
{
  return Height / NZ;
}

/** Open cylinder along z, radius 5 mm, height 20 mm, faces counter-clockwise
 * seen from outside (outward wound). Optional Gaussian vertex noise (mm). */
MeshType::Pointer
MakeCylinder(bool                quads,
             double              noise = 0.0,
             unsigned int        seed = 7,
             itk::IdentifierType flippedTriangle = itk::NumericTraits<itk::IdentifierType>::max(),
             itk::IdentifierType firstPointId = 0)
{
  auto                             mesh = MeshType::New();
  std::mt19937                     rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (unsigned int j = 0; j <= NZ; ++j)
  {
    for (unsigned int i = 0; i < NTheta; ++i)
    {
      const double      t = i * ThetaStep();
      MeshType::PointType p;
      p[0] = Radius * std::cos(t);
      p[1] = Radius * std::sin(t);
      p[2] = j * ZStep();
      if (noise > 0.0)
      {
        for (unsigned int d = 0; d < 3; ++d)
        {
          p[d] += noise * gauss(rng);
        }
      }
      mesh->SetPoint(firstPointId + j * NTheta + i, p);
    }
  }
  itk::IdentifierType cellId = 0;
  for (unsigned int j = 0; j < NZ; ++j)
  {
    for (unsigned int i = 0; i < NTheta; ++i)
    {
      const itk::IdentifierType v00 = firstPointId + j * NTheta + i;
      const itk::IdentifierType v10 = firstPointId + j * NTheta + (i + 1) % NTheta;
      const itk::IdentifierType v01 = firstPointId + (j + 1) * NTheta + i;
      const itk::IdentifierType v11 = firstPointId + (j + 1) * NTheta + (i + 1) % NTheta;
      MeshType::CellAutoPointer cell;
      if (quads)
      {
        cell.TakeOwnership(new QuadType);
        cell->SetPointId(0, v00);
        cell->SetPointId(1, v10);
        cell->SetPointId(2, v11);
        cell->SetPointId(3, v01);
        mesh->SetCell(cellId++, cell);
      }
      else
      {
        const bool flip = cellId == flippedTriangle;
        cell.TakeOwnership(new TriangleType);
        cell->SetPointId(0, v00);
        cell->SetPointId(1, flip ? v11 : v10);
        cell->SetPointId(2, flip ? v10 : v11);
        mesh->SetCell(cellId++, cell);
        cell.TakeOwnership(new TriangleType);
        cell->SetPointId(0, v00);
        cell->SetPointId(1, v11);
        cell->SetPointId(2, v01);
        mesh->SetCell(cellId++, cell);
      }
    }
  }
  return mesh;
}

void
AddTriangle(MeshType * mesh, itk::IdentifierType a, itk::IdentifierType b, itk::IdentifierType c)
{
  MeshType::CellAutoPointer cell;
  cell.TakeOwnership(new TriangleType);
  cell->SetPointId(0, a);
  cell->SetPointId(1, b);
  cell->SetPointId(2, c);
  mesh->SetCell(mesh->GetNumberOfCells(), cell);
}

/** Angle (degrees) between a normal and the direction from point p straight
 * to the z axis (sign = +1) or away from it (sign = -1). */
double
AngleToAxisDegrees(const PointSetType::PointType & p, const PointSetType::PixelType & n, double sign)
{
  const double r = std::hypot(p[0], p[1]);
  const double radial[3] = { -sign * p[0] / r, -sign * p[1] / r, 0.0 };
  const double nn = std::sqrt(double(n[0]) * n[0] + double(n[1]) * n[1] + double(n[2]) * n[2]);
  const double c = (radial[0] * n[0] + radial[1] * n[1] + radial[2] * n[2]) / nn;
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / Pi;
}

struct AngleStats
{
  double mean{ 0.0 };
  double max{ 0.0 };
};

AngleStats
Angles(const PointSetType * ps, double sign)
{
  AngleStats   s;
  const auto   n = ps->GetNumberOfPoints();
  for (itk::IdentifierType i = 0; i < n; ++i)
  {
    const double a = AngleToAxisDegrees(ps->GetPoint(i), ps->GetPointData()->ElementAt(i), sign);
    s.mean += a / n;
    s.max = std::max(s.max, a);
  }
  return s;
}
} // namespace

TEST(MeshToOrientedPointsFilter, CleanCylinderNormalsPointToAxis)
{
  auto mesh = MakeCylinder(false);
  auto filter = FilterType::New();
  filter->SetInput(mesh);
  filter->SetNormalSmoothingRadius(0.0);
  filter->Update();
  const PointSetType * out = filter->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), 2u * NTheta * NZ);
  ASSERT_EQ(out->GetPointData()->Size(), 2u * NTheta * NZ);
  EXPECT_EQ(filter->GetNumberOfDegenerateFaces(), 0u);
  EXPECT_EQ(filter->GetEffectiveNormalSmoothingRadius(), 0.0);
  EXPECT_LT(Angles(out, +1.0).max, 1.0);

  // Unit normals, ids in cell order, areas = half a planar quad.
  const double chord = 2.0 * Radius * std::sin(0.5 * ThetaStep());
  for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const auto & n = out->GetPointData()->ElementAt(i);
    EXPECT_NEAR(n.GetNorm(), 1.0, 1e-5);
    EXPECT_EQ(filter->GetFaceIds()[i], i);
    EXPECT_NEAR(filter->GetFaceAreas()[i], 0.5 * chord * ZStep(), 1e-4);
  }
  // Mean of the face edges: chord, height and diagonal, each once per triangle.
  const double expectedEdge = (chord + ZStep() + std::hypot(chord, ZStep())) / 3.0;
  EXPECT_NEAR(filter->GetMeanEdgeLength(), expectedEdge, 1e-5);

  // Default smoothing (2 mean edge lengths) keeps a clean cylinder radial.
  auto smoothing = FilterType::New();
  smoothing->SetInput(mesh);
  smoothing->Update();
  EXPECT_NEAR(smoothing->GetEffectiveNormalSmoothingRadius(), 2.0 * expectedEdge, 1e-5);
  EXPECT_LT(Angles(smoothing->GetOutput(), +1.0).max, 1.0);
}

TEST(MeshToOrientedPointsFilter, InwardWindingFlipsNormals)
{
  auto mesh = MakeCylinder(false);
  auto filter = FilterType::New();
  filter->SetInput(mesh);
  filter->SetOrientation(FilterType::OrientationEnum::Inward);
  filter->Update();
  EXPECT_LT(Angles(filter->GetOutput(), -1.0).max, 1.0);
  std::ostringstream os;
  filter->Print(os);
  EXPECT_NE(os.str().find("Orientation: Inward"), std::string::npos);
}

TEST(MeshToOrientedPointsFilter, QuadCellsGiveOnePointPerQuad)
{
  auto filter = FilterType::New();
  filter->SetInput(MakeCylinder(true));
  filter->SetNormalSmoothingRadius(0.0);
  filter->Update();
  const PointSetType * out = filter->GetOutput();
  ASSERT_EQ(out->GetNumberOfPoints(), NTheta * NZ);
  EXPECT_LT(Angles(out, +1.0).max, 0.05); // float coordinates
  // A planar quad's centroid lies on the axis-facing mid-line of the facet.
  const double apothem = Radius * std::cos(0.5 * ThetaStep());
  for (itk::IdentifierType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const auto p = out->GetPoint(i);
    EXPECT_NEAR(std::hypot(p[0], p[1]), apothem, 1e-4);
  }
}

TEST(MeshToOrientedPointsFilter, DegenerateFacesAndNonPolygonCellsAreSkipped)
{
  auto mesh = MakeCylinder(false);
  const auto faces = mesh->GetNumberOfCells();
  AddTriangle(mesh, 0, 0, 1);             // repeated vertex
  MeshType::PointType a, b, c;            // collinear: zero area
  a.Fill(1.0);
  b.Fill(2.0);
  c.Fill(3.0);
  const auto base = mesh->GetNumberOfPoints();
  mesh->SetPoint(base, a);
  mesh->SetPoint(base + 1, b);
  mesh->SetPoint(base + 2, c);
  AddTriangle(mesh, base, base + 1, base + 2);
  MeshType::CellAutoPointer line;
  line.TakeOwnership(new LineType);
  line->SetPointId(0, 0);
  line->SetPointId(1, 1);
  mesh->SetCell(mesh->GetNumberOfCells(), line);

  auto filter = FilterType::New();
  filter->SetInput(mesh);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfDegenerateFaces(), 2u);
  EXPECT_EQ(filter->GetNumberOfSkippedCells(), 1u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), faces);
  EXPECT_EQ(filter->GetFaceIds().back(), faces - 1);
  EXPECT_LT(Angles(filter->GetOutput(), +1.0).max, 1.0);
}

TEST(MeshToOrientedPointsFilter, SmoothingReducesNoiseOnNoisyCylinder)
{
  // Vertex noise of 0.3 edge length (the chord is about 0.33 mm).
  const double chord = 2.0 * Radius * std::sin(0.5 * ThetaStep());
  auto         mesh = MakeCylinder(false, 0.3 * chord);

  auto raw = FilterType::New();
  raw->SetInput(mesh);
  raw->SetNormalSmoothingRadius(0.0);
  raw->Update();
  auto smooth = FilterType::New();
  smooth->SetInput(mesh);
  smooth->Update();

  const AngleStats rawStats = Angles(raw->GetOutput(), +1.0);
  const AngleStats smoothStats = Angles(smooth->GetOutput(), +1.0);
  std::cout << "mean angular error: raw " << rawStats.mean << " deg, smoothed " << smoothStats.mean << " deg"
            << std::endl;
  EXPECT_GT(rawStats.mean, 20.0);
  EXPECT_LT(smoothStats.mean, 10.0);
  EXPECT_LT(smoothStats.mean, 0.4 * rawStats.mean);
}

// Winding patches: faces joined across edges that only they share and that
// they traverse in opposite directions.
TEST(MeshToOrientedPointsFilter, WindingPatches)
{
  auto patchesOf = [](const MeshType * mesh) {
    auto filter = FilterType::New();
    filter->SetInput(mesh);
    filter->SetNormalSmoothingRadius(0.0);
    filter->ComputeWindingPatchesOn();
    filter->Update();
    EXPECT_EQ(filter->GetWindingPatchIds().size(), filter->GetOutput()->GetNumberOfPoints());
    return std::make_pair(filter->GetNumberOfWindingPatches(), filter->GetWindingPatchIds());
  };
  const auto faces = static_cast<itk::IdentifierType>(2 * NTheta * NZ);
  // A consistently wound cylinder is one patch, in triangles or quads.
  for (const bool quads : { false, true })
  {
    const auto [count, ids] = patchesOf(MakeCylinder(quads));
    EXPECT_EQ(count, 1u);
    EXPECT_EQ(std::count(ids.begin(), ids.end(), 0u), static_cast<std::ptrdiff_t>(ids.size()));
  }
  // One triangle wound the other way is a patch of its own.
  {
    const itk::IdentifierType flipped = 122; // the first triangle of a quad
    const auto [count, ids] = patchesOf(MakeCylinder(false, 0.0, 7, flipped));
    EXPECT_EQ(count, 2u);
    EXPECT_EQ(ids[flipped], 1u);
    EXPECT_EQ(std::count(ids.begin(), ids.end(), 1u), 1);
  }
  // Two cylinders that share no vertex: two patches, labelled in face order.
  {
    auto mesh = MakeCylinder(false);
    const auto first = mesh->GetNumberOfPoints();
    auto       second = MakeCylinder(false, 0.0, 7, itk::NumericTraits<itk::IdentifierType>::max(), first);
    for (auto it = second->GetPoints()->Begin(); it != second->GetPoints()->End(); ++it)
    {
      if (it.Index() >= first) // the ids below are the vector container's zero fill
      {
        mesh->SetPoint(it.Index(), it.Value());
      }
    }
    for (auto it = second->GetCells()->Begin(); it != second->GetCells()->End(); ++it)
    {
      AddTriangle(mesh, it.Value()->GetPointIds()[0], it.Value()->GetPointIds()[1], it.Value()->GetPointIds()[2]);
    }
    const auto [count, ids] = patchesOf(mesh);
    EXPECT_EQ(count, 2u);
    ASSERT_EQ(ids.size(), 2 * faces);
    EXPECT_EQ(std::count(ids.begin(), ids.begin() + faces, 0u), static_cast<std::ptrdiff_t>(faces));
    EXPECT_EQ(std::count(ids.begin() + faces, ids.end(), 1u), static_cast<std::ptrdiff_t>(faces));
  }
  // A fin on an edge makes it non-manifold: the fin joins nothing, and the
  // cylinder stays one patch through its other edges.
  {
    auto                mesh = MakeCylinder(false);
    MeshType::PointType tip;
    tip[0] = 2.0 * Radius;
    tip[1] = 0.0;
    tip[2] = 0.5 * ZStep();
    const auto tipId = mesh->GetNumberOfPoints();
    mesh->SetPoint(tipId, tip);
    AddTriangle(mesh, NTheta, 0, tipId); // the edge (0, NTheta) of the first column
    const auto [count, ids] = patchesOf(mesh);
    EXPECT_EQ(count, 2u);
    EXPECT_EQ(ids.back(), 1u);
  }
}

// Face sampling: k x k sub-triangle centroids per triangle, with the face's
// normal, cell, patch and a k^-2 share of its area.
TEST(MeshToOrientedPointsFilter, FaceSamplingSubdividesLargeFaces)
{
  const auto mesh = MakeCylinder(false);
  auto       reference = FilterType::New();
  reference->SetInput(mesh);
  reference->SetNormalSmoothingRadius(0.0);
  reference->Update();
  EXPECT_TRUE(reference->GetWindingPatchIds().empty()); // off by default
  const auto * one = reference->GetOutput();
  const auto   faces = one->GetNumberOfPoints();
  // Longest edge of every triangle: the diagonal of a 0.327 x 0.5 mm quad.
  const double chord = 2.0 * Radius * std::sin(0.5 * ThetaStep());
  const double diagonal = std::hypot(chord, ZStep());
  for (const unsigned int k : { 2u, 3u, 5u })
  {
    auto filter = FilterType::New();
    filter->SetInput(mesh);
    filter->SetNormalSmoothingRadius(0.0);
    filter->ComputeWindingPatchesOn();
    filter->SetMaximumSampleSpacing(diagonal / k * (1.0 + 1e-5)); // float coordinates
    filter->Update();
    const auto * out = filter->GetOutput();
    ASSERT_EQ(out->GetNumberOfPoints(), k * k * faces) << k;
    EXPECT_EQ(filter->GetNumberOfSampledFaces(), faces);
    ASSERT_EQ(filter->GetFaceIds().size(), out->GetNumberOfPoints());
    ASSERT_EQ(filter->GetFaceAreas().size(), out->GetNumberOfPoints());
    ASSERT_EQ(filter->GetWindingPatchIds().size(), out->GetNumberOfPoints());
    double worstCentroid = 0.0;
    double worstArea = 0.0;
    for (itk::IdentifierType f = 0; f < faces; ++f)
    {
      // The samples of face f follow each other; their mean is its centroid,
      // their areas sum to its area, their normal is its normal.
      PointSetType::PointType::VectorType mean(0.0);
      double                              area = 0.0;
      for (itk::IdentifierType j = f * k * k; j < (f + 1) * k * k; ++j)
      {
        ASSERT_EQ(filter->GetFaceIds()[j], reference->GetFaceIds()[f]);
        EXPECT_EQ(filter->GetWindingPatchIds()[j], 0u);
        EXPECT_EQ(out->GetPointData()->ElementAt(j), one->GetPointData()->ElementAt(f));
        mean += out->GetPoint(j).GetVectorFromOrigin() / static_cast<double>(k * k);
        area += filter->GetFaceAreas()[j];
      }
      worstCentroid = std::max(worstCentroid, (one->GetPoint(f).GetVectorFromOrigin() - mean).GetNorm());
      worstArea = std::max(worstArea, std::abs(area - reference->GetFaceAreas()[f]) / reference->GetFaceAreas()[f]);
    }
    EXPECT_LT(worstCentroid, 1e-5) << k;
    EXPECT_LT(worstArea, 1e-9) << k;
    // The samples are spread over the face: no two coincide.
    std::vector<std::array<float, 3>> first;
    for (itk::IdentifierType j = 0; j < k * k; ++j)
    {
      const auto p = out->GetPoint(j);
      first.push_back({ p[0], p[1], p[2] });
    }
    std::sort(first.begin(), first.end());
    EXPECT_EQ(std::unique(first.begin(), first.end()), first.end()) << k;
  }
  // Faces within the spacing keep their one centroid sample: the output is
  // the unsampled one.
  {
    auto filter = FilterType::New();
    filter->SetInput(mesh);
    filter->SetNormalSmoothingRadius(0.0);
    filter->SetMaximumSampleSpacing(1.01 * diagonal);
    filter->Update();
    EXPECT_EQ(filter->GetNumberOfSampledFaces(), 0u);
    EXPECT_TRUE(itk::testing::IdenticalOrientedPoints(*filter->GetOutput(), *one));
  }
  // Negative: 2 x the mean edge length. A tiny spacing stops at the cap.
  {
    auto filter = FilterType::New();
    filter->SetInput(mesh);
    filter->SetMaximumSampleSpacing(-1.0);
    filter->Update();
    EXPECT_DOUBLE_EQ(filter->GetEffectiveSampleSpacing(), 2.0 * filter->GetMeanEdgeLength());
    filter->SetMaximumSampleSpacing(1e-6);
    filter->SetMaximumSubdivisions(4);
    filter->Update();
    EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 16 * faces);
    filter->SetMaximumNumberOfSamples(16 * faces - 1); // one short: refused
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
    filter->SetMaximumNumberOfSamples(0);
    filter->SetMaximumSampleSpacing(std::numeric_limits<double>::quiet_NaN());
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
    filter->SetMaximumSampleSpacing(1.0);
    filter->SetMaximumSubdivisions(0);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  // Quads are fan-triangulated: two triangles of k x k samples each.
  {
    auto filter = FilterType::New();
    filter->SetInput(MakeCylinder(true));
    filter->SetNormalSmoothingRadius(0.0);
    filter->SetMaximumSampleSpacing(diagonal / 2 * (1.0 + 1e-5));
    filter->Update();
    EXPECT_EQ(filter->GetOutput()->GetNumberOfPoints(), 8 * NTheta * NZ);
  }
}

TEST(MeshToOrientedPointsFilter, ResultIndependentOfThreadCount)
{
  const double chord = 2.0 * Radius * std::sin(0.5 * ThetaStep());
  auto         mesh = MakeCylinder(false, 0.3 * chord);
  PointSetType::Pointer reference;
  for (unsigned int threads : { 1u, 2u, 8u })
  {
    auto filter = FilterType::New();
    filter->SetInput(mesh);
    filter->SetMaximumSampleSpacing(0.5 * chord); // the sampling runs in parallel too
    filter->SetNumberOfWorkUnits(threads);
    filter->Update();
    PointSetType::Pointer out = filter->GetOutput();
    out->DisconnectPipeline();
    if (!reference)
    {
      reference = out;
      continue;
    }
    ASSERT_TRUE(itk::testing::IdenticalOrientedPoints(*out, *reference)) << "threads " << threads;
  }
}

TEST(MeshToOrientedPointsFilter, BadInputsThrow)
{
  {
    auto filter = FilterType::New();
    filter->SetInput(MeshType::New());
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    auto                mesh = MeshType::New();
    MeshType::PointType p;
    p.Fill(0.0);
    mesh->SetPoint(0, p);
    auto filter = FilterType::New();
    filter->SetInput(mesh);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject); // no cells
  }
  {
    auto                mesh = MakeCylinder(false);
    MeshType::PointType p;
    p.Fill(std::numeric_limits<float>::quiet_NaN());
    mesh->SetPoint(3, p);
    auto filter = FilterType::New();
    filter->SetInput(mesh);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    auto                mesh = MeshType::New();
    MeshType::PointType p;
    p.Fill(1.0);
    mesh->SetPoint(0, p);
    mesh->SetPoint(1, p);
    mesh->SetPoint(2, p);
    AddTriangle(mesh, 0, 1, 2); // coincident vertices: all faces degenerate
    auto filter = FilterType::New();
    filter->SetInput(mesh);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
  {
    auto filter = FilterType::New();
    filter->SetInput(MakeCylinder(false));
    filter->SetNormalSmoothingRadius(std::numeric_limits<double>::quiet_NaN());
    EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  }
}

TEST(MeshToOrientedPointsFilter, DoubleCoordinatesAndOutput)
{
  using DoubleMeshType = itk::Mesh<double, 3, itk::DefaultStaticMeshTraits<double, 3, 3, double, double>>;
  using DoubleFilterType = itk::MeshToOrientedPointsFilter<DoubleMeshType, itk::OrientedPointSet<double, 3>>;
  auto mesh = DoubleMeshType::New();
  const double coordinates[4][3] = { { 0, 0, 1 }, { 2, 0, 1 }, { 2, 3, 1 }, { 0, 3, 1 } };
  for (unsigned int i = 0; i < 4; ++i)
  {
    DoubleMeshType::PointType p(coordinates[i]);
    mesh->SetPoint(i, p);
  }
  DoubleMeshType::CellAutoPointer cell;
  cell.TakeOwnership(new itk::QuadrilateralCell<DoubleMeshType::CellType>);
  for (unsigned int i = 0; i < 4; ++i)
  {
    cell->SetPointId(i, i);
  }
  mesh->SetCell(0, cell);
  auto filter = DoubleFilterType::New();
  filter->SetInput(mesh);
  filter->Update();
  ASSERT_EQ(filter->GetOutput()->GetNumberOfPoints(), 1u);
  const auto p = filter->GetOutput()->GetPoint(0);
  const auto n = filter->GetOutput()->GetPointData()->ElementAt(0);
  EXPECT_DOUBLE_EQ(p[0], 1.0);
  EXPECT_DOUBLE_EQ(p[1], 1.5);
  EXPECT_DOUBLE_EQ(p[2], 1.0);
  EXPECT_DOUBLE_EQ(n[2], -1.0); // counter-clockwise seen from +z: outward is +z
  EXPECT_DOUBLE_EQ(filter->GetFaceAreas()[0], 6.0);
  EXPECT_DOUBLE_EQ(filter->GetMeanEdgeLength(), 2.5);
}
