/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkTriangleMeshToInsideMaskImageFilter.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIteratorWithIndex.h"
#include "itkMesh.h"
#include "itkTriangleCell.h"
#include "tvMaskTools.h"
#include "tvTriangleMesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace
{
using MeshType = itk::Mesh<float, 3>;
using MaskType = itk::Image<unsigned char, 3>;
using FilterType = itk::TriangleMeshToInsideMaskImageFilter<MeshType, MaskType>;
using tubevote::testing::TriangleMesh;

constexpr double Pi = 3.14159265358979323846;

/** A closed UV sphere of radius r about c, optional radial vertex noise. */
TriangleMesh
MakeSphere(double r, const double c[3], unsigned int rings = 40, unsigned int sectors = 80, double noise = 0.0)
{
  TriangleMesh    m;
  std::mt19937    rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto add = [&](double theta, double phi) {
    const double rr = r + noise * gauss(rng);
    m.vertices.push_back(itk::Point<double, 3>());
    auto & p = m.vertices.back();
    p[0] = c[0] + rr * std::sin(theta) * std::cos(phi);
    p[1] = c[1] + rr * std::sin(theta) * std::sin(phi);
    p[2] = c[2] + rr * std::cos(theta);
  };
  add(0.0, 0.0); // north pole: 0
  for (unsigned int i = 1; i < rings; ++i)
    for (unsigned int j = 0; j < sectors; ++j)
      add(Pi * i / rings, 2.0 * Pi * j / sectors);
  add(Pi, 0.0); // south pole
  const std::uint32_t south = static_cast<std::uint32_t>(m.vertices.size() - 1);
  auto ring = [&](unsigned int i, unsigned int j) { return static_cast<std::uint32_t>(1 + (i - 1) * sectors + j % sectors); };
  for (unsigned int j = 0; j < sectors; ++j)
  {
    m.faces.push_back({ 0, ring(1, j), ring(1, j + 1) });
    m.faces.push_back({ south, ring(rings - 1, j + 1), ring(rings - 1, j) });
  }
  for (unsigned int i = 1; i + 1 < rings; ++i)
    for (unsigned int j = 0; j < sectors; ++j)
    {
      m.faces.push_back({ ring(i, j), ring(i + 1, j), ring(i + 1, j + 1) });
      m.faces.push_back({ ring(i, j), ring(i + 1, j + 1), ring(i, j + 1) });
    }
  return m;
}

/** Appends b's vertices and faces to a. */
void
Append(TriangleMesh & a, const TriangleMesh & b)
{
  const auto offset = static_cast<std::uint32_t>(a.vertices.size());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto f : b.faces)
    a.faces.push_back({ f[0] + offset, f[1] + offset, f[2] + offset });
}

struct Rasterised
{
  MaskType::Pointer  mask;
  itk::SizeValueType oddRows{ 0 };
};

Rasterised
Rasterise(const TriangleMesh & mesh, double spacing, unsigned int workUnits = 0)
{
  auto filter = FilterType::New();
  filter->SetInput(tubevote::testing::ToITKMesh(mesh));
  filter->SetSpacing(spacing);
  if (workUnits > 0)
    filter->SetNumberOfWorkUnits(workUnits);
  filter->Update();
  return { filter->GetOutput(), filter->GetNumberOfOddRows() };
}

std::size_t
CountInside(const MaskType * mask)
{
  std::size_t n = 0;
  const auto  count = mask->GetLargestPossibleRegion().GetNumberOfPixels();
  for (std::size_t i = 0; i < count; ++i)
    n += mask->GetBufferPointer()[i] != 0;
  return n;
}
} // namespace

// A sphere: every voxel centre farther than a face's sagitta plus a hair
// inside the radius is 1, every one beyond the radius is 0, and the volume
// is the polyhedron's.
TEST(TriangleMeshToInsideMaskImageFilter, SphereMatchesItsRadiusAndVolume)
{
  const double c[3] = { 1.3, -2.1, 0.7 }, r = 6.0, h = 0.25;
  const auto   sphere = MakeSphere(r, c);
  EXPECT_TRUE(FilterType::IsClosed(tubevote::testing::ToITKMesh(sphere)));
  const auto result = Rasterise(sphere, h);
  EXPECT_EQ(result.oddRows, 0u);
  const double sagitta = r * (1.0 - std::cos(Pi / 40.0)) + 1e-9;
  std::size_t  wrong = 0, inside = 0;
  for (itk::ImageRegionConstIteratorWithIndex<MaskType> it(result.mask, result.mask->GetLargestPossibleRegion());
       !it.IsAtEnd(); ++it)
  {
    MaskType::PointType p;
    result.mask->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    const double d = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) + (p[2] - c[2]) * (p[2] - c[2]));
    if (d < r - 2.0 * sagitta)
      wrong += it.Get() != 1;
    else if (d > r)
      wrong += it.Get() != 0;
    inside += it.Get() != 0;
  }
  EXPECT_EQ(wrong, 0u);
  const double volume = tubevote::testing::SignedVolume(sphere);
  EXPECT_NEAR(static_cast<double>(inside) * h * h * h, volume, 0.01 * volume);
  // The grid: the box plus one voxel, first voxel centre at the corner.
  EXPECT_NEAR(result.mask->GetOrigin()[0], c[0] - r - h, 1e-6);
  EXPECT_DOUBLE_EQ(result.mask->GetSpacing()[2], h);
}

// A cube whose faces, edges and vertices lie exactly on rows of voxel
// centres: the tie rule (centres shifted by (e^3, e, e^2)) keeps the count
// exact, with no odd row: the centres at x, y or z = 0 are in, at 4 out.
TEST(TriangleMeshToInsideMaskImageFilter, LatticeCubeTiesAreExact)
{
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i)
  {
    itk::Point<double, 3> p;
    p[0] = (i & 1) ? 4.0 : 0.0;
    p[1] = (i & 2) ? 4.0 : 0.0;
    p[2] = (i & 4) ? 4.0 : 0.0;
    cube.vertices.push_back(p);
  }
  const std::uint32_t quads[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 },
                                      { 2, 6, 7, 3 }, { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
  for (const auto & q : quads)
  {
    cube.faces.push_back({ q[0], q[1], q[2] });
    cube.faces.push_back({ q[0], q[2], q[3] });
  }
  const auto result = Rasterise(cube, 1.0);
  EXPECT_EQ(result.oddRows, 0u);
  EXPECT_EQ(CountInside(result.mask), 4u * 4u * 4u);
  MaskType::IndexType idx;
  idx[0] = 1; // x = 0
  idx[1] = 1; // y = 0
  idx[2] = 1; // z = 0
  EXPECT_EQ(result.mask->GetPixel(idx), 1);
  idx[1] = 5; // y = 4
  EXPECT_EQ(result.mask->GetPixel(idx), 0);
  idx[1] = 1;
  idx[0] = 5; // x = 4
  EXPECT_EQ(result.mask->GetPixel(idx), 0);
}

// Two nested spheres (a hollow shell): the inside is the shell, by parity.
TEST(TriangleMeshToInsideMaskImageFilter, NestedSurfacesGiveTheShell)
{
  const double c[3] = { 0.0, 0.0, 0.0 };
  auto         shell = MakeSphere(6.0, c);
  Append(shell, MakeSphere(3.0, c));
  const auto result = Rasterise(shell, 0.25);
  EXPECT_EQ(result.oddRows, 0u);
  MaskType::PointType p;
  p.Fill(0.0);
  MaskType::IndexType idx;
  ASSERT_TRUE(result.mask->TransformPhysicalPointToIndex(p, idx));
  EXPECT_EQ(result.mask->GetPixel(idx), 0); // the hollow
  p[0] = 4.5;
  ASSERT_TRUE(result.mask->TransformPhysicalPointToIndex(p, idx));
  EXPECT_EQ(result.mask->GetPixel(idx), 1); // the shell
  const double volume = tubevote::testing::SignedVolume(MakeSphere(6.0, c)) - tubevote::testing::SignedVolume(MakeSphere(3.0, c));
  EXPECT_NEAR(static_cast<double>(CountInside(result.mask)) * std::pow(0.25, 3), volume, 0.015 * volume);
}

// The marching-cubes surface of a voxelised ball (a lattice surface, full of
// ties): rasterised on the mask's own spacing, the volume is the surface's.
TEST(TriangleMeshToInsideMaskImageFilter, MarchingCubesSurfaceBoundsTheMask)
{
  auto mask = MaskType::New();
  MaskType::RegionType region;
  region.SetSize({ { 24, 24, 24 } });
  mask->SetRegions(region);
  MaskType::SpacingType spacing;
  spacing.Fill(0.5);
  mask->SetSpacing(spacing);
  mask->Allocate(true);
  std::size_t voxels = 0;
  for (itk::ImageRegionIteratorWithIndex<MaskType> it(mask, region); !it.IsAtEnd(); ++it)
  {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k)
      d2 += (it.GetIndex()[k] - 11.5) * (it.GetIndex()[k] - 11.5);
    it.Set(d2 < 7.3 * 7.3 ? 1 : 0);
    voxels += it.Get();
  }
  const auto surface = tubevote::testing::MakeMarchingCubesMesh(mask);
  const auto result = Rasterise(surface, 0.5);
  EXPECT_EQ(result.oddRows, 0u);
  const double volume = tubevote::testing::SignedVolume(surface);
  EXPECT_NEAR(static_cast<double>(CountInside(result.mask)) * 0.125, volume, 0.03 * volume);
  EXPECT_LT(volume, 0.125 * static_cast<double>(voxels)); // the corners cut
}

// Closed or not: a sphere with a hole (two faces of the equator removed) has
// a border, and the rows through the hole cross it an odd number of times.
TEST(TriangleMeshToInsideMaskImageFilter, IsClosedSeesABorder)
{
  const double c[3] = { 0.0, 0.0, 0.0 };
  auto         sphere = MakeSphere(5.0, c, 12, 24);
  EXPECT_TRUE(FilterType::IsClosed(tubevote::testing::ToITKMesh(sphere)));
  const std::size_t equatorFace = 2 * 24 + 5 * 48; // ring 6, sector 0
  sphere.faces.erase(sphere.faces.begin() + equatorFace, sphere.faces.begin() + equatorFace + 2);
  EXPECT_FALSE(FilterType::IsClosed(tubevote::testing::ToITKMesh(sphere)));
  auto open = Rasterise(sphere, 0.5);
  EXPECT_GT(open.oddRows, 0u); // the rows through the hole
  // Two copies of one sphere: every edge four times, still closed (even).
  auto twice = MakeSphere(5.0, c, 12, 24);
  twice.faces.insert(twice.faces.end(), twice.faces.begin(), twice.faces.end());
  EXPECT_TRUE(FilterType::IsClosed(tubevote::testing::ToITKMesh(twice)));
}

// The mask is the same for any number of work units.
TEST(TriangleMeshToInsideMaskImageFilter, ThreadCountInvariant)
{
  const double c[3] = { 0.2, 0.1, -0.3 };
  const auto   sphere = MakeSphere(5.0, c, 60, 120, 0.1);
  const auto   one = Rasterise(sphere, 0.2, 1);
  const auto   many = Rasterise(sphere, 0.2, 7);
  const auto   n = one.mask->GetLargestPossibleRegion().GetNumberOfPixels();
  ASSERT_EQ(n, many.mask->GetLargestPossibleRegion().GetNumberOfPixels());
  EXPECT_EQ(std::memcmp(one.mask->GetBufferPointer(), many.mask->GetBufferPointer(), n), 0);
  EXPECT_EQ(one.oddRows, many.oddRows);
}

// Bad parameters are refused before any allocation.
TEST(TriangleMeshToInsideMaskImageFilter, RefusesBadSpacingAndHugeGrids)
{
  const double c[3] = { 0.0, 0.0, 0.0 };
  auto         filter = FilterType::New();
  filter->SetInput(tubevote::testing::ToITKMesh(MakeSphere(5.0, c, 8, 16)));
  filter->SetSpacing(0.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetSpacing(std::nan(""));
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetSpacing(0.1);
  filter->SetMaximumNumberOfVoxels(1000);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}
