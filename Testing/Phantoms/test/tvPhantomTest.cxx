/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of the phantom generator and the graph metrics against analytic truth.

#include "tvGraphMetrics.h"
#include "tvRandom.h"
#include "tvSurfaceSampler.h"
#include "tvTriangleMesh.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include "itkImageRegionConstIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>

using namespace tubevote::testing;

namespace
{
constexpr double Pi = 3.14159265358979323846;

Point3
P(double x, double y, double z)
{
  Point3 p;
  p[0] = x;
  p[1] = y;
  p[2] = z;
  return p;
}

} // namespace

// ---------------------------------------------------------------- TubeTree

TEST(TubeTree, CylinderQueriesMatchGeometry)
{
  const TubeTree tree = TubeTree::MakeCylinder(20.0, 2.0);
  EXPECT_NEAR(tree.GetTotalLength(), 20.0, 1e-12);
  const AxisQuery q = tree.FindClosestAxisPoint(P(3.0, 4.0, 2.5));
  EXPECT_NEAR(q.Distance, 5.0, 1e-12);
  EXPECT_NEAR(q.Point.Position[2], 2.5, 1e-12);
  EXPECT_NEAR(q.Point.Radius, 2.0, 1e-12);
  EXPECT_NEAR(q.Point.ArcLength, 12.5, 1e-12);
  // Beyond the end: nearest point is the end, canal distance to the end ball.
  EXPECT_NEAR(tree.DistanceToAxis(P(0.0, 0.0, 13.0)), 3.0, 1e-12);
  EXPECT_NEAR(tree.CanalDistance(P(0.0, 0.0, 13.0)), 1.0, 1e-12);
  EXPECT_NEAR(tree.CanalDistance(P(1.5, 0.0, 0.0)), -0.5, 1e-12);
  EXPECT_TRUE(tree.IsInside(P(0.0, 1.9, 9.0)));
  EXPECT_FALSE(tree.IsInside(P(0.0, 2.1, 9.0)));
}

TEST(TubeTree, ConeCanalDistanceIsDistanceToConeSurface)
{
  const double   L = 20.0, r0 = 3.0, r1 = 1.0;
  const TubeTree tree = TubeTree::MakeCone(L, r0, r1);
  // Surface line in the xz plane from (r0', z0') ... use the envelope: the
  // cone surface is at distance 0; a point moved by d along the outward
  // normal is at canal distance d.
  const double k = (r1 - r0) / L;
  const double c = std::sqrt(1.0 - k * k);
  for (double s : { 4.0, 10.0, 16.0 })
  {
    const Point3 axis = P(0.0, 0.0, -L / 2 + s);
    const double r = r0 + k * s;
    const Point3 surface = P(r * c, 0.0, axis[2] - k * r);
    EXPECT_NEAR(tree.CanalDistance(surface), 0.0, 1e-12);
    EXPECT_NEAR(tree.CanalDistance(P(surface[0] + 0.3 * c, 0.0, surface[2] - 0.3 * k)), 0.3, 1e-12);
  }
}

TEST(TubeTree, BuildersHaveTheirExpectedTopology)
{
  struct Case
  {
    const char *   name;
    TubeTree       tree;
    TopologyCounts expected;
  };
  const Case cases[] = {
    { "cylinder", TubeTree::MakeCylinder(), { 0, 2, 1, 0 } },
    { "cone", TubeTree::MakeCone(), { 0, 2, 1, 0 } },
    { "arc", TubeTree::MakeTorusArc(), { 0, 2, 1, 0 } },
    { "torus", TubeTree::MakeTorus(), { 0, 0, 1, 1 } },
    { "Y", TubeTree::MakeYBranch(), { 1, 3, 1, 0 } },
    { "tree", TubeTree::MakeBinaryTree(), { 3, 5, 1, 0 } },
    { "helix", TubeTree::MakeHelix(), { 0, 2, 1, 0 } },
  };
  for (const Case & c : cases)
  {
    SCOPED_TRACE(c.name);
    const TopologyCounts computed = c.tree.ComputeTopology();
    const TopologyCounts & stored = c.tree.GetExpectedTopology();
    EXPECT_EQ(computed.Junctions, c.expected.Junctions);
    EXPECT_EQ(computed.Endpoints, c.expected.Endpoints);
    EXPECT_EQ(computed.Components, c.expected.Components);
    EXPECT_EQ(computed.Cycles, c.expected.Cycles);
    EXPECT_EQ(stored.Junctions, c.expected.Junctions);
    EXPECT_EQ(stored.Endpoints, c.expected.Endpoints);
    EXPECT_EQ(stored.Cycles, c.expected.Cycles);
  }
  EXPECT_TRUE(TubeTree::MakeTorus().HasCycle());
  EXPECT_FALSE(TubeTree::MakeYBranch().HasCycle());
}

TEST(TubeTree, LengthsMatchAnalyticCurves)
{
  EXPECT_NEAR(TubeTree::MakeTorus(12.0, 2.0).GetTotalLength(), 2 * Pi * 12.0, 0.01);
  EXPECT_NEAR(TubeTree::MakeTorusArc(12.0, 2.0, 90.0).GetTotalLength(), 0.5 * Pi * 12.0, 0.01);
  const TubeTree::HelixParameters h;
  const double helixLength = h.Turns * std::sqrt(std::pow(2 * Pi * h.HelixRadius, 2) + h.Pitch * h.Pitch);
  EXPECT_NEAR(TubeTree::MakeHelix().GetTotalLength(), helixLength, 5e-4 * helixLength); // chords
  EXPECT_NEAR(TubeTree::MakeYBranch().GetTotalLength(), 48.0, 1e-9);
  EXPECT_NEAR(TubeTree::MakeBinaryTree().GetTotalLength(), 16.0 + 2 * 12.0 + 4 * 10.0, 1e-9);
  // The torus axis polyline stays on the circle to well within 1% of r.
  const TubeTree torus = TubeTree::MakeTorus(12.0, 2.0);
  for (const AxisPoint & a : torus.SampleAxis(0.1))
  {
    EXPECT_NEAR(std::hypot(a.Position[0], a.Position[1]), 12.0, 0.01);
  }
}

TEST(TubeTree, SampleAxisIsUniformAndCoversEverything)
{
  const TubeTree tree = TubeTree::MakeYBranch();
  const auto     samples = tree.SampleAxis(0.5);
  EXPECT_EQ(samples.size(), 3u * 33u); // 16 mm branches: 32 steps, 33 samples each
  const TubeTree torus = TubeTree::MakeTorus();
  const auto     ring = torus.SampleAxis(0.5);
  const auto     n = static_cast<std::size_t>(std::ceil(torus.GetTotalLength() / 0.5));
  EXPECT_EQ(ring.size(), n); // no duplicate at the seam
}

TEST(TubeTree, BadInputThrows)
{
  TubeTree tree;
  EXPECT_THROW(tree.AddBranch({ P(0, 0, 0) }, { 1.0 }), std::invalid_argument);
  EXPECT_THROW(tree.AddBranch({ P(0, 0, 0), P(1, 0, 0) }, { 1.0 }), std::invalid_argument);
  EXPECT_THROW(tree.AddBranch({ P(0, 0, 0), P(1, 0, 0) }, { 1.0, -1.0 }), std::invalid_argument);
  EXPECT_THROW(tree.AddBranch({ P(0, 0, 0), P(0, 0, 0) }, { 1.0, 1.0 }), std::invalid_argument);
  EXPECT_THROW(tree.FindClosestAxisPoint(P(0, 0, 0)), std::invalid_argument);
  EXPECT_THROW(TubeTree::MakeTorus(1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(TubeTree::MakeCone(2.0, 3.0, 0.5), std::invalid_argument);
  TubeTree::YBranchParameters y;
  y.AngleDegrees = 20.0;
  EXPECT_THROW(TubeTree::MakeYBranch(y), std::invalid_argument);
  TubeTree::HelixParameters h;
  h.Pitch = 2.0;
  EXPECT_THROW(TubeTree::MakeHelix(h), std::invalid_argument);
  EXPECT_THROW(TubeTree::MakeCylinder().SampleAxis(0.0), std::invalid_argument);
}

// ---------------------------------------------------------- SurfaceSampler

TEST(SurfaceSampler, StraightTubePointsAtRadiusWithNormalsToAxis)
{
  const double   r = 2.0, L = 20.0;
  const TubeTree tree = TubeTree::MakeCylinder(L, r);
  SamplingOptions options;
  options.Spacing = 0.5;
  const auto points = SampleOrientedPoints(tree, options);
  // Rings every 0.5 mm (41) with ceil(2 pi r / 0.5) = 26 points.
  EXPECT_EQ(points->GetNumberOfPoints(), 41u * 26u);
  for (itk::IdentifierType i = 0; i < points->GetNumberOfPoints(); ++i)
  {
    const auto p = points->GetPoint(i);
    itk::OrientedPointSet3::PixelType n;
    ASSERT_TRUE(points->GetPointData(i, &n));
    const double rho = std::hypot(p[0], p[1]);
    EXPECT_NEAR(rho, r, 1e-5);
    EXPECT_NEAR(n.GetNorm(), 1.0, 1e-6);
    // Inward normal = -(x, y, 0) / rho.
    EXPECT_NEAR(n[0], -p[0] / rho, 1e-5);
    EXPECT_NEAR(n[1], -p[1] / rho, 1e-5);
    EXPECT_NEAR(n[2], 0.0, 1e-6);
    EXPECT_LE(std::abs(p[2]), L / 2 + 1e-5);
  }
}

TEST(SurfaceSampler, ConeNormalsAreTrueSurfaceNormals)
{
  const double   L = 20.0, r0 = 3.0, r1 = 1.0, k = (r1 - r0) / L;
  const TubeTree tree = TubeTree::MakeCone(L, r0, r1);
  const auto     samples = SampleSurface(tree);
  ASSERT_GT(samples.size(), 500u);
  for (const auto & s : samples)
  {
    // On the surface, and the normal tilted from radial by atan(dr/ds):
    // inward . axis = dr/ds.
    EXPECT_NEAR(tree.CanalDistance(s.Position), 0.0, 1e-9);
    EXPECT_NEAR(s.InwardNormal[2], k, 1e-9);
    // The inward normal line meets the axis at the centre c of the ball of
    // contact, at a distance equal to r(c).
    const double px = s.Position[0], py = s.Position[1];
    const double nx = s.InwardNormal[0], ny = s.InwardNormal[1];
    EXPECT_NEAR(px * ny - py * nx, 0.0, 1e-9);
    const double t = std::hypot(px, py) / std::hypot(nx, ny);
    const double cz = s.Position[2] + t * s.InwardNormal[2];
    EXPECT_NEAR(t, r0 + k * (cz + L / 2), 1e-9);
  }
}

TEST(SurfaceSampler, OneSidedKeepsTheVisibleHalf)
{
  const TubeTree  tree = TubeTree::MakeCylinder();
  SamplingOptions options;
  const auto      all = SampleSurface(tree, options);
  options.OneSided = true;
  options.ViewDirection = TubeTree::MakeVector(0.0, 1.0, 0.0);
  const auto half = SampleSurface(tree, options);
  const double fraction = static_cast<double>(half.size()) / static_cast<double>(all.size());
  EXPECT_NEAR(fraction, 0.5, 0.05);
  for (const auto & s : half)
  {
    EXPECT_LT(s.InwardNormal[1], 0.0); // outward normal faces the viewer
    EXPECT_GT(s.Position[1], 0.0);
  }
}

TEST(SurfaceSampler, UnionSemanticsAtTheYBranch)
{
  TubeTree::YBranchParameters y;
  y.DaughterRadius1 = 1.5;
  y.DaughterRadius2 = 1.0;
  const TubeTree tree = TubeTree::MakeYBranch(y);
  const auto     samples = SampleSurface(tree);
  std::size_t    fromSphere = 0;
  for (const auto & s : samples)
  {
    // Every sample on the union surface, none strictly inside.
    ASSERT_NEAR(tree.CanalDistance(s.Position), 0.0, 1e-9);
    // Normals point inward: a small step along them enters the object.
    EXPECT_LT(tree.CanalDistance(s.Position + s.InwardNormal * 0.05), 0.0);
    fromSphere += s.Branch == TubeTree::NoBranch ? 1 : 0;
  }
  EXPECT_GT(fromSphere, 0u); // the outside of the bifurcation is covered
  // The trunk's samples on the daughters' side near the junction are gone.
  for (const auto & s : samples)
  {
    if (s.Branch == 0)
    {
      EXPECT_GE(tree.CanalDistance(s.Position, 0), -1e-9);
    }
  }
}

TEST(SurfaceSampler, HolesNoiseAndSeedsAreDeterministic)
{
  const TubeTree  tree = TubeTree::MakeTorusArc();
  SamplingOptions options;
  options.NumberOfHoles = 3;
  options.HoleRadius = 1.5;
  options.PositionNoiseSigma = 0.05;
  options.NormalNoiseSigma = 0.1;
  options.Seed = 42;
  const auto a = SampleSurface(tree, options);
  const auto b = SampleSurface(tree, options);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].Position, b[i].Position);
    EXPECT_EQ(a[i].InwardNormal, b[i].InwardNormal);
  }
  SamplingOptions clean;
  const auto      c = SampleSurface(tree, clean);
  EXPECT_LT(a.size(), c.size()); // holes removed something
  EXPECT_GT(a.size(), c.size() - 3 * static_cast<std::size_t>(Pi * 1.5 * 1.5 / 0.25 * 1.3));
  // Noise statistics: radial offsets have sigma ~ 0.05 mm.
  double sum2 = 0.0;
  for (const auto & s : a)
  {
    const double d = tree.CanalDistance(s.Position);
    sum2 += d * d;
  }
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(a.size())), 0.05, 0.01);
  options.Seed = 43;
  const auto d = SampleSurface(tree, options);
  EXPECT_TRUE(d.size() != a.size() || d[0].Position != a[0].Position);
}

TEST(SurfaceSampler, EveryBuilderGivesSamplesAndFacesOnTheSurface)
{
  const TubeTree trees[] = { TubeTree::MakeCylinder(), TubeTree::MakeCone(),       TubeTree::MakeTorusArc(),
                             TubeTree::MakeTorus(),    TubeTree::MakeYBranch(),    TubeTree::MakeBinaryTree(),
                             TubeTree::MakeHelix() };
  for (std::size_t t = 0; t < std::size(trees); ++t)
  {
    SCOPED_TRACE(t);
    const TubeTree & tree = trees[t];
    const double     tol = 2e-3 * tree.GetMinimumRadius(); // polyline approximation of curves
    const auto       samples = SampleSurface(tree);
    ASSERT_GT(samples.size(), 1000u);
    for (const auto & s : samples)
    {
      ASSERT_NEAR(tree.CanalDistance(s.Position), 0.0, tol);
      ASSERT_LT(tree.CanalDistance(s.Position + s.InwardNormal * 0.1), -0.05);
    }
    const TriangleMesh mesh = MakeTubeMesh(tree);
    ASSERT_GT(mesh.faces.size(), 1000u);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    {
      const Point3 c = FaceCentroid(mesh, f);
      ASSERT_GT(tree.CanalDistance(c), -0.05);
      ASSERT_GT(FaceNormal(mesh, f) * (c - tree.FindClosestAxisPoint(c).Point.Position), 0.0);
    }
  }
}

TEST(SurfaceSampler, CapsCloseTheEnds)
{
  const double   r = 2.0;
  const TubeTree tree = TubeTree::MakeCylinder(20.0, r);
  SamplingOptions options;
  const auto      open = SampleSurface(tree, options);
  options.Caps = true;
  const auto closed = SampleSurface(tree, options);
  // Two hemispheres of area 2 pi r^2 each, about one sample per 0.25 mm^2.
  const double added = static_cast<double>(closed.size() - open.size());
  EXPECT_NEAR(added, 4 * Pi * r * r / 0.25, 0.15 * 4 * Pi * r * r / 0.25);
  for (const auto & s : closed)
  {
    EXPECT_NEAR(tree.CanalDistance(s.Position), 0.0, 1e-9);
  }
}

TEST(SurfaceSampler, BadOptionsThrow)
{
  SamplingOptions options;
  options.Spacing = 0.0;
  EXPECT_THROW(SampleSurface(TubeTree::MakeCylinder(), options), std::invalid_argument);
  EXPECT_THROW(SampleSurface(TubeTree(), SamplingOptions()), std::invalid_argument);
  options.Spacing = 0.5;
  options.OneSided = true;
  options.ViewDirection.Fill(0.0);
  EXPECT_THROW(SampleSurface(TubeTree::MakeCylinder(), options), std::invalid_argument);
}

TEST(RandomSource, UniformAndNormalMoments)
{
  RandomSource random(7);
  double       su = 0, sn = 0, sn2 = 0;
  const int    n = 200000;
  for (int i = 0; i < n; ++i)
  {
    const double u = random.Uniform();
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double g = random.Normal();
    sn += g;
    sn2 += g * g;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

// ------------------------------------------------------------ TriangleMesh

TEST(TriangleMesh, FacesAreWoundOutwardAndFlipInvertsThem)
{
  const TubeTree tree = TubeTree::MakeCylinder(20.0, 2.0);
  MeshOptions    options;
  options.EdgeLength = 0.5;
  TriangleMesh mesh = MakeTubeMesh(tree, options);
  ASSERT_EQ(mesh.faces.size(), 2u * 40u * 26u);
  auto outward = [&](std::size_t f) {
    const Point3 c = FaceCentroid(mesh, f);
    return FaceNormal(mesh, f) * (c - tree.FindClosestAxisPoint(c).Point.Position) > 0.0;
  };
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
  {
    ASSERT_TRUE(outward(f)) << "face " << f;
  }
  FlipAllFaces(mesh);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
  {
    ASSERT_FALSE(outward(f)) << "face " << f;
  }
  FlipAllFaces(mesh);
  std::vector<bool> flipped;
  const std::size_t count = FlipRandomFaces(mesh, 0.25, 5, &flipped);
  EXPECT_EQ(count, static_cast<std::size_t>(std::llround(0.25 * static_cast<double>(mesh.faces.size()))));
  std::size_t inward = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
  {
    EXPECT_EQ(!outward(f), static_cast<bool>(flipped[f]));
    inward += outward(f) ? 0 : 1;
  }
  EXPECT_EQ(inward, count);
}

TEST(TriangleMesh, EdgeLengthVerticesAndITKConversion)
{
  const TubeTree tree = TubeTree::MakeCylinder(20.0, 2.0);
  const TriangleMesh mesh = MakeTubeMesh(tree);
  for (const auto & v : mesh.vertices)
  {
    EXPECT_NEAR(std::hypot(v[0], v[1]), 2.0, 1e-9);
  }
  // Axial edges 0.5, ring edges 2 r sin(pi / 26) = 0.482, diagonals ~0.695.
  EXPECT_NEAR(MeanEdgeLength(mesh), (0.5 + 0.4822 + std::hypot(0.5, 0.4822)) / 3.0, 0.01);
  const auto itkMesh = ToITKMesh(mesh);
  EXPECT_EQ(itkMesh->GetNumberOfPoints(), mesh.vertices.size());
  EXPECT_EQ(itkMesh->GetNumberOfCells(), mesh.faces.size());
  ITKMeshType::CellAutoPointer cell;
  ASSERT_TRUE(itkMesh->GetCell(7, cell));
  EXPECT_EQ(cell->GetNumberOfPoints(), 3u);
  EXPECT_EQ(cell->GetPointIds()[1], mesh.faces[7][1]);
}

TEST(TriangleMesh, YBranchUnionOneSidedAndHoles)
{
  const TubeTree tree = TubeTree::MakeYBranch();
  const TriangleMesh full = MakeTubeMesh(tree);
  std::size_t    outwardFaces = 0;
  for (std::size_t f = 0; f < full.faces.size(); ++f)
  {
    const Point3 c = FaceCentroid(full, f);
    // Centroids on or just under the union surface, never deep inside.
    EXPECT_GT(tree.CanalDistance(c), -0.05);
    outwardFaces += tree.CanalDistance(c + FaceNormal(full, f) * 0.05) > tree.CanalDistance(c) ? 1 : 0;
  }
  EXPECT_EQ(outwardFaces, full.faces.size());
  MeshOptions options;
  options.OneSided = true;
  const TriangleMesh half = MakeTubeMesh(tree, options);
  EXPECT_NEAR(static_cast<double>(half.faces.size()) / static_cast<double>(full.faces.size()), 0.5, 0.05);
  options.NumberOfHoles = 2;
  options.VertexNoiseSigma = 0.05;
  options.Seed = 3;
  const TriangleMesh holed = MakeTubeMesh(tree, options);
  EXPECT_LT(holed.faces.size(), half.faces.size());
  const TriangleMesh again = MakeTubeMesh(tree, options);
  ASSERT_EQ(again.vertices.size(), holed.vertices.size());
  EXPECT_EQ(again.vertices[10], holed.vertices[10]);
}

TEST(TriangleMesh, ClosedTorusHasNoBoundary)
{
  const TriangleMesh mesh = MakeTubeMesh(TubeTree::MakeTorus());
  // Every undirected edge of a closed two-manifold is shared by two faces,
  // once in each direction.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> directed;
  for (const auto & f : mesh.faces)
  {
    for (unsigned k = 0; k < 3; ++k)
    {
      directed.emplace_back(f[k], f[(k + 1) % 3]);
    }
  }
  std::sort(directed.begin(), directed.end());
  for (const auto & e : directed)
  {
    ASSERT_TRUE(std::binary_search(directed.begin(), directed.end(), std::make_pair(e.second, e.first)));
  }
  EXPECT_EQ(std::adjacent_find(directed.begin(), directed.end()), directed.end());
  EXPECT_EQ(mesh.vertices.size() + mesh.faces.size() - directed.size() / 2, 0u); // Euler characteristic 0
}

// --------------------------------------------------------------- Voxelize

TEST(Voxelize, CylinderVolumeMatchesAnalytic)
{
  const double   r = 2.0, L = 16.0;
  const TubeTree tree = TubeTree::MakeCylinder(L, r);
  // Union of balls: the cylinder plus two hemispherical end caps.
  const double expected = Pi * r * r * L + 4.0 / 3.0 * Pi * r * r * r;
  itk::Vector<double, 3> spacing(0.2);
  const auto             mask = Voxelize(tree, spacing);
  EXPECT_NEAR(MaskVolume(mask), expected, 0.02 * expected);
  const auto size = mask->GetLargestPossibleRegion().GetSize();
  EXPECT_EQ(size[0], static_cast<itk::SizeValueType>(std::ceil((2 * r + 4.0) / 0.2 - 1e-9)) + 1);
}

TEST(Voxelize, RotatedAnisotropicGridHonoursGeometry)
{
  const double   r = 2.0, L = 16.0;
  const TubeTree tree = TubeTree::MakeCylinder(L, r, TubeTree::MakeVector(1.0, 1.0, 0.5), P(3.0, -2.0, 1.0));
  const double   expected = Pi * r * r * L + 4.0 / 3.0 * Pi * r * r * r;
  itk::Vector<double, 3> spacing;
  spacing[0] = 0.15;
  spacing[1] = 0.25;
  spacing[2] = 0.35;
  const auto direction = MakeRotation(0.3, -0.5, 0.8);
  const auto mask = Voxelize(tree, spacing, direction, 1.0);
  EXPECT_NEAR(MaskVolume(mask), expected, 0.03 * expected);
  // Every voxel agrees with the analytic inside test at its physical centre,
  // and the object does not touch the border (it fits with its margin).
  itk::ImageRegionConstIteratorWithIndex<MaskImageType> it(mask, mask->GetLargestPossibleRegion());
  const auto size = mask->GetLargestPossibleRegion().GetSize();
  std::size_t checked = 0;
  for (; !it.IsAtEnd(); ++it)
  {
    const auto idx = it.GetIndex();
    if ((idx[0] + 3 * idx[1] + 7 * idx[2]) % 11 != 0)
    {
      continue;
    }
    MaskImageType::PointType p;
    mask->TransformIndexToPhysicalPoint(idx, p);
    ASSERT_EQ(it.Get() != 0, tree.IsInside(p)) << idx;
    for (unsigned d = 0; d < 3; ++d)
    {
      if (idx[d] == 0 || idx[d] + 1 == static_cast<long>(size[d]))
      {
        ASSERT_EQ(it.Get(), 0);
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

TEST(Voxelize, TorusVolumeAndExplicitGeometry)
{
  const double R = 10.0, r = 2.0;
  const auto   mask = Voxelize(TubeTree::MakeTorus(R, r), itk::Vector<double, 3>(0.2));
  const double expected = 2 * Pi * Pi * R * r * r;
  EXPECT_NEAR(MaskVolume(mask), expected, 0.02 * expected);
  VoxelizeOptions options;
  options.ExplicitGeometry = true;
  options.Origin = P(-5.0, -5.0, -5.0);
  options.Size.Fill(21);
  options.Spacing.Fill(0.5);
  const auto cut = Voxelize(TubeTree::MakeCylinder(30.0, 2.0), options);
  EXPECT_EQ(cut->GetLargestPossibleRegion().GetSize()[2], 21u);
  // Only the part of the cylinder with |z| <= 5 is in the image.
  EXPECT_NEAR(MaskVolume(cut), Pi * 4.0 * 10.5, 0.06 * Pi * 4.0 * 10.5);
  options.Size.Fill(0);
  EXPECT_THROW(Voxelize(TubeTree::MakeCylinder(), options), std::invalid_argument);
  itk::Matrix<double, 3, 3> skew;
  skew.SetIdentity();
  skew(0, 1) = 0.5;
  EXPECT_THROW(Voxelize(TubeTree::MakeCylinder(), itk::Vector<double, 3>(0.5), skew), std::invalid_argument);
}

// ----------------------------------------------------------- GraphMetrics

TEST(GraphMetrics, ExactAxisGraphIsPerfect)
{
  const TubeTree tree = TubeTree::MakeYBranch();
  const auto     graph = MakeGraphFromTree(tree, 1.0);
  const GraphMetrics m = EvaluateGraph(*graph, tree);
  EXPECT_DOUBLE_EQ(m.Precision, 1.0) << m;
  EXPECT_DOUBLE_EQ(m.Recall, 1.0) << m;
  EXPECT_LT(m.MaxDistance, 1e-9);
  EXPECT_LT(m.MeanRelativeRadiusError, 1e-9);
  EXPECT_EQ(m.NumberOfJunctions, 1u);
  EXPECT_EQ(m.NumberOfEndpoints, 3u);
  EXPECT_EQ(m.NumberOfComponents, 1u);
  EXPECT_EQ(m.NumberOfCycles, 0u);
  EXPECT_NEAR(m.GraphLength, tree.GetTotalLength(), 1e-9);
  EXPECT_GT(m.NumberOfGraphSamples, 48u * 2u);
}

TEST(GraphMetrics, TopologyOfTreeAndTorusGraphs)
{
  const TubeTree     tree = TubeTree::MakeBinaryTree();
  const GraphMetrics m = EvaluateGraph(*MakeGraphFromTree(tree, 1.0), tree);
  EXPECT_EQ(m.NumberOfJunctions, 3u);
  EXPECT_EQ(m.NumberOfEndpoints, 5u);
  EXPECT_DOUBLE_EQ(m.Recall, 1.0);
  const TubeTree     torus = TubeTree::MakeTorus();
  const GraphMetrics t = EvaluateGraph(*MakeGraphFromTree(torus, 1.0), torus);
  EXPECT_EQ(t.NumberOfCycles, 1u);
  EXPECT_EQ(t.NumberOfEndpoints, 0u);
  EXPECT_DOUBLE_EQ(t.Precision, 1.0);
  EXPECT_DOUBLE_EQ(t.Recall, 1.0);
}

TEST(GraphMetrics, OffsetGraphScoresNearZero)
{
  const double   r = 2.0;
  const TubeTree tree = TubeTree::MakeCylinder(20.0, r);
  const auto     graph = MakeGraphFromTree(tree, 0.5, TubeTree::MakeVector(2.0 * r, 0.0, 0.0));
  const GraphMetrics m = EvaluateGraph(*graph, tree);
  EXPECT_LT(m.Precision, 0.01) << m;
  EXPECT_LT(m.Recall, 0.01) << m;
  EXPECT_NEAR(m.MeanDistance, 2.0 * r, 1e-9);
  // Half a radius off: exactly at the tolerance, still matched.
  const auto near = MakeGraphFromTree(tree, 0.5, TubeTree::MakeVector(0.0, 0.49 * r, 0.0));
  EXPECT_DOUBLE_EQ(EvaluateGraph(*near, tree).Precision, 1.0);
}

TEST(GraphMetrics, ShortGraphAndEndMargin)
{
  const double   r = 2.0, L = 20.0;
  const TubeTree tree = TubeTree::MakeCylinder(L, r);
  // A graph that stops one radius short of both ends.
  const TubeTree shorter = TubeTree::MakeCylinder(L - 2 * r, r);
  const auto     graph = MakeGraphFromTree(shorter, 0.5);
  MetricOptions  options;
  const GraphMetrics strict = EvaluateGraph(*graph, tree, options);
  EXPECT_DOUBLE_EQ(strict.Precision, 1.0);
  // Recall misses the last (r - 0.5 r) at both ends: 2 mm of 20 mm.
  EXPECT_NEAR(strict.Recall, 18.0 / 20.0, 0.02) << strict;
  options.EndMargin = r;
  const GraphMetrics lenient = EvaluateGraph(*graph, tree, options);
  EXPECT_DOUBLE_EQ(lenient.Recall, 1.0) << lenient;
  EXPECT_LT(lenient.NumberOfTruthSamples, strict.NumberOfTruthSamples);
  // An empty graph.
  const auto         empty = itk::CenterlineGraph::New();
  const GraphMetrics none = EvaluateGraph(*empty, tree);
  EXPECT_EQ(none.Precision, 0.0);
  EXPECT_EQ(none.Recall, 0.0);
  EXPECT_TRUE(std::isnan(none.MeanDistance));
  options.Tolerance = -1.0;
  EXPECT_THROW(EvaluateGraph(*graph, tree, options), std::invalid_argument);
}

TEST(GraphMetrics, RadiusErrorIsRelative)
{
  const TubeTree tree = TubeTree::MakeCone(20.0, 3.0, 1.0);
  auto           graph = MakeGraphFromTree(tree, 1.0);
  for (std::size_t i = 0; i < graph->GetNumberOfVertices(); ++i)
  {
    auto v = graph->GetVertex(i);
    v.Radius *= 1.1;
    graph->SetVertex(i, v);
  }
  EXPECT_NEAR(EvaluateGraph(*graph, tree).MeanRelativeRadiusError, 0.1, 1e-9);
}
