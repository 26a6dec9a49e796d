/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphGapBridgingFilter.h"
#include "itkCenterlineGraphSpurPruningFilter.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using FilterType = itk::CenterlineGraphGapBridgingFilter;
using Id = GraphType::VertexIdType;

Id
AddPoint(GraphType * g, double x, double y, double z = 0.0, double radius = 1.0)
{
  GraphType::Vertex v;
  v.Position[0] = x;
  v.Position[1] = y;
  v.Position[2] = z;
  v.Radius = radius;
  return g->AddVertex(v);
}

// Chain of `count` vertices from (x0, y0) with step (dx, dy); returns the first id.
Id
AddChain(GraphType * g, double x0, double y0, double dx, double dy, int count)
{
  const Id first = g->GetNumberOfVertices();
  for (int k = 0; k < count; ++k)
  {
    AddPoint(g, x0 + k * dx, y0 + k * dy);
    if (k > 0)
    {
      g->AddEdge(first + k - 1, first + k);
    }
  }
  return first;
}

GraphType::Pointer
RunFilter(const GraphType * input, FilterType * filter)
{
  // The rule's tests look at single bridge edges; the subdivision has its own.
  filter->SubdivideBridgesOff();
  filter->SetInput(input);
  filter->Update();
  return filter->GetOutput();
}
} // namespace

TEST(CenterlineGraphGapBridgingFilter, CollinearChainsAcrossTwoRadiiGapJoin)
{
  auto g = GraphType::New();
  AddChain(g, 0, 0, 1, 0, 11);  // ids 0..10, x = 0..10
  AddChain(g, 12, 0, 1, 0, 11); // ids 11..21, x = 12..22 (gap 2 r)
  ASSERT_EQ(g->GetNumberOfComponents(), 2u);
  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_TRUE(out->HasEdge(10, 11));
  EXPECT_EQ(out->GetNumberOfEdges(), 21u);
  EXPECT_EQ(out->GetBranches().size(), 1u);
  EXPECT_DOUBLE_EQ(out->GetTotalLength(), 22.0);
  EXPECT_EQ(g->GetNumberOfComponents(), 2u); // input untouched
}

TEST(CenterlineGraphGapBridgingFilter, NoBridgeAcrossTheMasksBackground)
{
  // The chains of the test above, in a mask of 0.5 mm voxels: a tube of
  // radius 1 mm along them, whole or with a background gap of `gapVoxels`
  // voxels across x = 11 mm. Up to two voxels of background are bridged (a
  // noisy thin tube), three or more are not: the mask keeps the pieces apart.
  for (const int gapVoxels : { 0, 2, 3, 6 })
  {
    auto mask = FilterType::MaskImageType::New();
    mask->SetRegions(itk::Size<3>{ { 60, 12, 12 } });
    FilterType::MaskImageType::SpacingType spacing;
    spacing.Fill(0.5);
    mask->SetSpacing(spacing);
    FilterType::MaskImageType::PointType origin;
    origin[0] = -4.75;
    origin[1] = -2.75;
    origin[2] = -2.75;
    mask->SetOrigin(origin);
    mask->Allocate(true);
    const int centre = static_cast<int>(std::lround((11.0 - origin[0]) / 0.5)); // the voxel at x = 11 mm
    for (itk::IndexValueType x = 0; x < 60; ++x)
      for (itk::IndexValueType y = 0; y < 12; ++y)
        for (itk::IndexValueType z = 0; z < 12; ++z)
        {
          FilterType::MaskImageType::PointType p;
          mask->TransformIndexToPhysicalPoint({ { x, y, z } }, p);
          const bool inGap = gapVoxels > 0 && x >= centre - gapVoxels / 2 && x < centre - gapVoxels / 2 + gapVoxels;
          mask->SetPixel({ { x, y, z } }, std::hypot(p[1], p[2]) <= 1.0 && !inGap ? 1 : 0);
        }
    auto g = GraphType::New();
    AddChain(g, 0, 0, 1, 0, 11);
    AddChain(g, 12, 0, 1, 0, 11);
    auto filter = FilterType::New();
    filter->SetForegroundMask(mask);
    auto out = RunFilter(g, filter);
    EXPECT_EQ(filter->GetNumberOfBridges(), gapVoxels <= 2 ? 1u : 0u) << gapVoxels << " voxels of background";
    EXPECT_EQ(out->GetNumberOfComponents(), gapVoxels <= 2 ? 1u : 2u) << gapVoxels << " voxels of background";
  }
}

TEST(CenterlineGraphGapBridgingFilter, ParallelChainsSideBySideDoNotJoin)
{
  auto g = GraphType::New();
  AddChain(g, 0, 0, 1, 0, 11);
  AddChain(g, 0, 1, 1, 0, 11); // 1 r beside, pointing the same way
  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfBridges(), 0u);
  EXPECT_EQ(out->GetNumberOfComponents(), 2u);
  EXPECT_EQ(out->GetNumberOfEdges(), 20u);
}

TEST(CenterlineGraphGapBridgingFilter, GapAndAngleLimits)
{
  // Gap of 5 r: too far for the default factor 4, fine for 6.
  auto far = GraphType::New();
  AddChain(far, 0, 0, 1, 0, 6);
  AddChain(far, 10, 0, 1, 0, 6);
  auto filter = FilterType::New();
  RunFilter(far, filter);
  EXPECT_EQ(filter->GetNumberOfBridges(), 0u);
  filter->SetMaximumGapFactor(6.0);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfComponents(), 1u);

  // An isolated vertex (a fragment with no direction of its own) off to the
  // side: the bridge would turn by atan(2.5 / 2) = 51 deg.
  auto side = GraphType::New();
  AddChain(side, 0, 0, 1, 0, 6); // endpoint 5 at (5, 0), facing +x
  AddPoint(side, 7, 2.5);        // id 6
  auto angled = FilterType::New();
  RunFilter(side, angled);
  EXPECT_EQ(angled->GetNumberOfBridges(), 0u);
  angled->SetMaximumAngle(60.0);
  angled->Update();
  EXPECT_EQ(angled->GetNumberOfBridges(), 1u);
  EXPECT_TRUE(angled->GetOutput()->HasEdge(5, 6));
}

TEST(CenterlineGraphGapBridgingFilter, PrefersFacingEndpointOverCloserInteriorVertex)
{
  auto g = GraphType::New();
  AddChain(g, 0, 0, 1, 0, 11);          // A: ids 0..10, endpoint 10 at (10, 0) facing +x
  AddChain(g, 11.5, -3, 0, 1, 7);       // C: ids 11..17, vertical at x = 11.5; id 14 at (11.5, 0)
  const Id f = AddChain(g, 13, 0, 1, 0, 6); // B: ids 18..23, endpoint 18 at (13, 0) facing -x
  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  // 14 is closer (1.5) and within the angle, but 18 faces back at 10 (3.0).
  EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  EXPECT_TRUE(out->HasEdge(10, f));
  EXPECT_FALSE(out->HasEdge(10, 14));
  EXPECT_EQ(out->GetNumberOfComponents(), 2u);
}

TEST(CenterlineGraphGapBridgingFilter, ClosestInteriorVertexWhenNoEndpointFaces)
{
  auto g = GraphType::New();
  AddChain(g, 0, 0, 1, 0, 11);    // endpoint 10 at (10, 0)
  AddChain(g, 12, -3, 0, 1, 7);   // vertical at x = 12: id 14 at (12, 0) is 2 away
  auto filter = FilterType::New();
  auto out = RunFilter(g, filter);
  EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  EXPECT_TRUE(out->HasEdge(10, 14));
  EXPECT_EQ(out->GetJunctions(), GraphType::VertexIdList{ 14 });
}

TEST(CenterlineGraphGapBridgingFilter, ManyFragmentsBecomeOneTreeQuickly)
{
  // 2000 collinear fragments of 50 vertices (100k vertices) with 2 r gaps,
  // on a gentle arc in 3D so the grid is really 3D.
  auto      g = GraphType::New();
  const int fragments = 2000;
  const int perFragment = 50;
  for (int f = 0; f < fragments; ++f)
  {
    const Id first = g->GetNumberOfVertices();
    for (int k = 0; k < perFragment; ++k)
    {
      const double s = f * (perFragment + 1) + k; // one missing step per gap
      AddPoint(g, s, 0.0, 0.0001 * s);
      if (k > 0)
      {
        g->AddEdge(first + k - 1, first + k);
      }
    }
  }
  ASSERT_EQ(g->GetNumberOfComponents(), static_cast<std::size_t>(fragments));
  const auto start = std::chrono::steady_clock::now();
  auto       filter = FilterType::New();
  auto       out = RunFilter(g, filter);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(filter->GetNumberOfBridges(), static_cast<std::size_t>(fragments - 1));
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_EQ(out->GetNumberOfCycles(), 0u);
  EXPECT_EQ(out->GetEndpoints().size(), 2u);
  EXPECT_LT(seconds, 5.0);
}

TEST(CenterlineGraphGapBridgingFilter, ChainOfThreeFragmentsIsDeterministic)
{
  auto g = GraphType::New();
  AddChain(g, 0, 0, 1, 0, 5);
  AddChain(g, 6.5, 0, 1, 0, 5);
  AddChain(g, 13, 0, 1, 0, 5);
  auto a = FilterType::New();
  auto b = FilterType::New();
  auto outA = RunFilter(g, a);
  auto outB = RunFilter(g, b);
  EXPECT_EQ(a->GetNumberOfBridges(), 2u);
  EXPECT_EQ(outA->GetNumberOfComponents(), 1u);
  EXPECT_EQ(outA->GetEdges(), outB->GetEdges());
  EXPECT_TRUE(outA->HasEdge(4, 5));
  EXPECT_TRUE(outA->HasEdge(9, 10));
}

TEST(CenterlineGraphGapBridgingFilter, RingStaysRingAndWithinComponentClosesAnOpenRing)
{
  // A closed ring has no endpoint: unchanged.
  const int n = 60;
  auto      ring = GraphType::New();
  for (int i = 0; i < n; ++i)
  {
    AddPoint(ring, 10 * std::cos(2 * M_PI * i / n), 10 * std::sin(2 * M_PI * i / n));
  }
  for (int i = 0; i < n; ++i)
  {
    ring->AddEdge(i, (i + 1) % n);
  }
  ASSERT_EQ(ring->GetNumberOfCycles(), 1u);
  auto filter = FilterType::New();
  auto out = RunFilter(ring, filter);
  EXPECT_EQ(filter->GetNumberOfBridges(), 0u);
  EXPECT_EQ(out->GetNumberOfCycles(), 1u);
  EXPECT_EQ(out->GetNumberOfEdges(), static_cast<std::size_t>(n));

  // An open ring (two vertices missing, gap about 3.1 r): one component, so
  // only BridgeWithinComponent closes it.
  auto open = GraphType::New();
  for (int i = 0; i < n - 2; ++i)
  {
    AddPoint(open, 10 * std::cos(2 * M_PI * i / n), 10 * std::sin(2 * M_PI * i / n));
    if (i > 0)
    {
      open->AddEdge(i - 1, i);
    }
  }
  auto within = FilterType::New();
  RunFilter(open, within);
  EXPECT_EQ(within->GetNumberOfBridges(), 0u);
  within->BridgeWithinComponentOn();
  within->Update();
  EXPECT_EQ(within->GetNumberOfBridges(), 1u);
  EXPECT_TRUE(within->GetOutput()->HasEdge(0, n - 3));
  EXPECT_EQ(within->GetOutput()->GetNumberOfCycles(), 1u);

  // A straight chain never bridges to itself, even with the option.
  auto line = GraphType::New();
  AddChain(line, 0, 0, 1, 0, 20);
  auto self = FilterType::New();
  self->BridgeWithinComponentOn();
  RunFilter(line, self);
  EXPECT_EQ(self->GetNumberOfBridges(), 0u);
}

TEST(CenterlineGraphGapBridgingFilter, BadParametersThrow)
{
  auto g = GraphType::New();
  AddChain(g, 0, 0, 1, 0, 3);
  auto filter = FilterType::New();
  filter->SetInput(g);
  filter->SetMaximumGapFactor(0.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetMaximumGapFactor(4.0);
  filter->SetMaximumAngle(200.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  filter->SetMaximumAngle(45.0);
  filter->SetDirectionSampleCount(0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

// A bridge is laid as a chain about the graph's median edge length apart:
// two collinear chains of unit steps 3.5 apart get 3 inner vertices (4 edges
// of 0.875), on the line, radii interpolated; one bridge counted.
TEST(CenterlineGraphGapBridgingFilter, BridgeIsAChainAtTheGraphsVertexSpacing)
{
  auto g = GraphType::New();
  AddChain(g, 0, 0, 1, 0, 11); // endpoint 10 at (10, 0)
  AddChain(g, 13.5, 0, 1, 0, 11);
  auto filter = FilterType::New();
  filter->SetInput(g);
  filter->Update();
  const GraphType * out = filter->GetOutput();
  EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
  ASSERT_EQ(out->GetNumberOfVertices(), 25u);
  EXPECT_EQ(out->GetNumberOfEdges(), 24u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_TRUE(out->GetJunctions().empty());
  for (Id v = 22; v < 25; ++v)
  {
    EXPECT_NEAR(out->GetVertex(v).Position[0], 10.0 + 0.875 * static_cast<double>(v - 21), 1e-9);
    EXPECT_NEAR(out->GetVertex(v).Position[1], 0.0, 1e-12);
    EXPECT_NEAR(out->GetVertex(v).Radius, 1.0, 1e-12);
  }
  EXPECT_TRUE(out->HasEdge(10, 22));
  EXPECT_TRUE(out->HasEdge(24, 11));
}

// The apex of a tight bend cut off as a small fork: the bridge from the
// incoming tube goes to the fork's end that the cone reaches, 1.25 times as
// far as its nearest (middle) vertex at most, so the bend stays one path;
// with the preference off, the nearest vertex is joined and makes a junction.
TEST(CenterlineGraphGapBridgingFilter, PrefersANearlyAsCloseEndOverAMiddleVertex)
{
  for (const double preference : { 1.25, 1.0 })
  {
    auto g = GraphType::New();
    AddChain(g, 0, 0, 1, 0, 11);                 // 0..10, endpoint 10 at (10, 0) facing +x
    const Id end = AddPoint(g, 13.3, 1.0);       // 11: the fork's end, 3.45 away (17 degrees)
    const Id middle = AddPoint(g, 12.9, -0.6);   // 12: its middle, 2.96 away (12 degrees)
    const Id other = AddPoint(g, 12.9, -3.0);    // 13: its other end, turning back
    g->AddEdge(end, middle);
    g->AddEdge(middle, other);
    auto filter = FilterType::New();
    filter->SetEndpointPreferenceFactor(preference);
    const auto out = RunFilter(g, filter);
    EXPECT_EQ(filter->GetNumberOfBridges(), 1u);
    EXPECT_EQ(out->HasEdge(10, end), preference > 1.0);
    EXPECT_EQ(out->HasEdge(10, middle), preference == 1.0);
    EXPECT_EQ(out->GetJunctions().size(), preference > 1.0 ? 0u : 1u);
  }
  auto bad = FilterType::New();
  bad->SetInput(GraphType::New());
  bad->SetEndpointPreferenceFactor(0.9);
  EXPECT_THROW(bad->Update(), itk::ExceptionObject);
}

// An end that another end's bridge reaches without facing it still closes
// its own gap: A's end bridges to B's end (B runs up, away from A), and B's
// end then bridges on to C (C faces neither; to C's end at (11.5, 2.5), 2.69
// away, which the end preference takes over C's middle at 2.5).
TEST(CenterlineGraphGapBridgingFilter, AnEndReachedByAnotherBridgeStillClosesItsOwnGap)
{
  auto g = GraphType::New();
  AddChain(g, 0, -1, 1, 0, 11);                  // A: 0..10, end 10 at (10, -1) facing +x
  const Id b0 = AddChain(g, 12.5, -3, 0, 1, 4);  // B: 11..14 up x = 12.5, end 14 at (12.5, 0) facing +y
  const Id c0 = AddChain(g, 11.5, 2.5, 1, 0, 5); // C: 15..19 along y = 2.5; 16 at (12.5, 2.5)
  auto filter = FilterType::New();
  const auto out = RunFilter(g, filter);
  EXPECT_TRUE(out->HasEdge(10, b0 + 3));
  EXPECT_TRUE(out->HasEdge(b0 + 3, c0));
  EXPECT_EQ(filter->GetNumberOfBridges(), 2u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
}
