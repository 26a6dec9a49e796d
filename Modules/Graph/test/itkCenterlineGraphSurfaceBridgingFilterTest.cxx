/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// CenterlineGraphSurfaceBridgingFilter on broken axes whose rays carry the
// label of the surface piece they came from: pieces of one surface are
// joined by their nearest vertices, at most one bridge per pair and no
// cycle; pieces of two surfaces, or farther apart than MaximumGapFactor
// radii, stay apart.

#include "itkCenterlineGraphSurfaceBridgingFilter.h"
#include "tvRaySceneTestUtilities.h"

#include <gtest/gtest.h>

namespace
{
using FilterType = itk::CenterlineGraphSurfaceBridgingFilter<itk::OrientedPointSet3>;
using GraphType = itk::CenterlineGraph;
using Id = GraphType::VertexIdType;

constexpr double Pi = 3.14159265358979323846;
constexpr double Step = 0.5; // grid step, mm

/** A scene whose rays each carry a surface label. */
struct Scene : tvtest::RayScene
{
  FilterType::LabelContainer labels;

  /** A chain along z (radius 1 mm), seen from all around, its rays labelled. */
  std::vector<Id>
  AddTube(double x, double z0, double z1, itk::IdentifierType label)
  {
    const auto ids = this->AddChain(x, 0.0, z0, z1, 1.0);
    for (const Id v : ids)
    {
      this->AddRays(v, 8, 0.0, 2.0 * Pi);
    }
    labels.resize(this->points->GetNumberOfPoints(), label);
    return ids;
  }

  GraphType::Pointer
  Bridge(FilterType * filter, unsigned int threads = 0)
  {
    filter->SetSurfaceLabels(labels);
    return this->Run(filter, Step, threads);
  }
};
} // namespace

TEST(CenterlineGraphSurfaceBridgingFilter, PiecesOfOneSurfaceAreJoinedAtTheirGap)
{
  // One tube broken twice: z 0-9, 12-21 and 24-30 (gaps of 3 mm = 3 radii).
  Scene      scene;
  const auto a = scene.AddTube(0.0, 0.0, 9.0, 7);
  const auto b = scene.AddTube(0.0, 12.0, 21.0, 7);
  const auto c = scene.AddTube(0.0, 24.0, 30.0, 7);
  auto       filter = FilterType::New();
  const auto out = scene.Bridge(filter);
  EXPECT_EQ(filter->GetNumberOfBridges(), 2u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_EQ(out->GetNumberOfCycles(), 0u);
  // Across each gap, between its two ends.
  EXPECT_TRUE(out->HasEdge(a.back(), b.front()));
  EXPECT_TRUE(out->HasEdge(b.back(), c.front()));
  EXPECT_EQ(out->GetNumberOfVertices(), scene.graph->GetNumberOfVertices());
  EXPECT_EQ(out->GetNumberOfEdges(), scene.graph->GetNumberOfEdges() + 2);
}

TEST(CenterlineGraphSurfaceBridgingFilter, PiecesOfTwoSurfacesStayApart)
{
  // Two tubes side by side, 3 mm apart (within reach), from two surfaces.
  Scene scene;
  scene.AddTube(0.0, 0.0, 15.0, 1);
  scene.AddTube(3.0, 0.0, 15.0, 2);
  auto       filter = FilterType::New();
  const auto out = scene.Bridge(filter);
  EXPECT_EQ(filter->GetNumberOfBridges(), 0u);
  EXPECT_EQ(out->GetNumberOfComponents(), 2u);
}

TEST(CenterlineGraphSurfaceBridgingFilter, AGapBeyondTheFactorStaysOpen)
{
  // The same surface, 6 radii apart: joined at factor 7, not at 5.
  for (const double factor : { 5.0, 7.0 })
  {
    Scene scene;
    scene.AddTube(0.0, 0.0, 9.0, 3);
    scene.AddTube(0.0, 15.0, 24.0, 3);
    auto filter = FilterType::New();
    filter->SetMaximumGapFactor(factor);
    const auto out = scene.Bridge(filter);
    EXPECT_EQ(out->GetNumberOfComponents(), factor < 6.0 ? 2u : 1u) << factor;
  }
}

TEST(CenterlineGraphSurfaceBridgingFilter, WithoutLabelsNothingIsJoined)
{
  Scene scene;
  scene.AddTube(0.0, 0.0, 9.0, 0);
  scene.AddTube(0.0, 12.0, 21.0, 0);
  scene.labels.clear();
  auto       filter = FilterType::New();
  const auto out = scene.Bridge(filter);
  EXPECT_EQ(filter->GetNumberOfBridges(), 0u);
  EXPECT_EQ(out->GetNumberOfComponents(), 2u);
}

TEST(CenterlineGraphSurfaceBridgingFilter, ResultDoesNotDependOnTheThreads)
{
  auto make = [] {
    Scene scene;
    for (int i = 0; i < 6; ++i)
    {
      scene.AddTube(0.7 * (i % 2), 10.5 * i, 10.5 * i + 7.5, 4);
    }
    return scene;
  };
  Scene      one = make(), two = make();
  auto       f1 = FilterType::New();
  auto       f2 = FilterType::New();
  const auto a = one.Bridge(f1, 1);
  const auto b = two.Bridge(f2, 2);
  EXPECT_EQ(f1->GetNumberOfBridges(), 5u);
  EXPECT_EQ(a->GetEdges(), b->GetEdges());
}

TEST(CenterlineGraphSurfaceBridgingFilter, BadParametersAreRefused)
{
  {
    Scene scene;
    scene.AddTube(0.0, 0.0, 9.0, 0);
    scene.labels.pop_back(); // one label short
    auto filter = FilterType::New();
    EXPECT_THROW(scene.Bridge(filter), itk::ExceptionObject);
  }
  {
    Scene scene;
    scene.AddTube(0.0, 0.0, 9.0, 0);
    auto filter = FilterType::New();
    filter->SetMaximumGapFactor(0.0);
    EXPECT_THROW(scene.Bridge(filter), itk::ExceptionObject);
  }
  {
    Scene scene;
    scene.AddTube(0.0, 0.0, 9.0, 0);
    auto filter = FilterType::New();
    filter->SetSurfaceLabels(scene.labels);
    scene.maximaObject->Set(scene.maxima);
    filter->SetInput(scene.graph);
    filter->SetPointSet(scene.points);
    filter->SetRayMaxima(scene.maximaObject);
    EXPECT_THROW(filter->Update(), itk::ExceptionObject); // no GridStep
  }
}
