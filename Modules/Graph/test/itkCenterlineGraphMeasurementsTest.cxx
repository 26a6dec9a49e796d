/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphMeasurements.h"
#include "tvGraphMetrics.h"
#include "tvTubeTree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace
{
using GraphType = itk::CenterlineGraph;
using MeasurementsType = itk::CenterlineGraphMeasurements;
using itk::BranchEndType;
using tubevote::testing::MakeGraphFromTree;
using tubevote::testing::TubeTree;
using Vector3 = itk::Vector<double, 3>;

constexpr double Pi = 3.14159265358979323846;

// |actual - expected| <= 5% of |expected|.
#define EXPECT_WITHIN_5_PERCENT(actual, expected) EXPECT_NEAR((actual), (expected), 0.05 * std::abs(expected))

Vector3
V(double x, double y, double z)
{
  return TubeTree::MakeVector(x, y, z);
}

MeasurementsType::Pointer
Measure(const GraphType * graph, const Vector3 & axis = V(0.0, 0.0, 1.0))
{
  auto m = MeasurementsType::New();
  m->SetGraph(graph);
  m->SetReferenceAxis(axis);
  m->Compute();
  return m;
}

GraphType::Vertex
MakeVertex(double x, double y, double z, double radius = 1.0, int label = 0)
{
  GraphType::Vertex v;
  v.Position[0] = x;
  v.Position[1] = y;
  v.Position[2] = z;
  v.Radius = radius;
  v.Label = label;
  return v;
}
} // namespace

TEST(CenterlineGraphMeasurements, StraightCylinder)
{
  const double L = 20.0, r = 2.0;
  const auto   graph = MakeGraphFromTree(TubeTree::MakeCylinder(L, r), 0.5);
  const auto   m = Measure(graph);
  ASSERT_EQ(m->GetBranchMeasurements().size(), 1u);
  const auto & b = m->GetBranchMeasurements()[0];
  EXPECT_EQ(b.Id, 0u);
  EXPECT_EQ(b.ComponentId, 0u);
  EXPECT_EQ(b.StartType, BranchEndType::Endpoint);
  EXPECT_EQ(b.EndType, BranchEndType::Endpoint);
  EXPECT_FALSE(b.Closed);
  EXPECT_EQ(b.NumberOfVertices, graph->GetNumberOfVertices());
  EXPECT_NEAR(b.Length, L, 1e-9);
  EXPECT_NEAR(b.ChordLength, L, 1e-9);
  EXPECT_NEAR(b.Tortuosity, 1.0, 1e-9);
  EXPECT_NEAR(b.MeanCurvature, 0.0, 1e-9);
  EXPECT_NEAR(b.MaximumCurvature, 0.0, 1e-9);
  EXPECT_NEAR(b.AngleToReferenceAxis, 0.0, 1e-6);
  EXPECT_NEAR(std::abs(b.ChordDirection[2]), 1.0, 1e-12);
  EXPECT_NEAR(b.MeanRadius, r, 1e-12);
  EXPECT_NEAR(b.MinimumRadius, r, 1e-12);
  EXPECT_NEAR(b.MaximumRadius, r, 1e-12);
  EXPECT_NEAR(b.StartRadius, r, 1e-12);
  EXPECT_NEAR(b.EndRadius, r, 1e-12);

  ASSERT_EQ(m->GetComponentSummaries().size(), 1u);
  const auto & c = m->GetComponentSummaries()[0];
  EXPECT_EQ(c.NumberOfVertices, graph->GetNumberOfVertices());
  EXPECT_EQ(c.NumberOfBranches, 1u);
  EXPECT_EQ(c.NumberOfJunctions, 0u);
  EXPECT_EQ(c.NumberOfEndpoints, 2u);
  EXPECT_EQ(c.NumberOfCycles, 0u);
  EXPECT_NEAR(c.TotalLength, L, 1e-9);
  EXPECT_NEAR(c.Volume, Pi * r * r * L, 1e-9);
  EXPECT_NEAR(c.BoundingBoxMinimum[2], -0.5 * L, 1e-9);
  EXPECT_NEAR(c.BoundingBoxMaximum[2], 0.5 * L, 1e-9);
  EXPECT_NEAR(c.BoundingBoxMinimum[0], 0.0, 1e-9);
  EXPECT_NEAR(c.BoundingBoxMaximum[0], 0.0, 1e-9);
}

TEST(CenterlineGraphMeasurements, HelixLengthChordTortuosityCurvature)
{
  TubeTree::HelixParameters p;
  p.HelixRadius = 6.0;
  p.Pitch = 10.0;
  p.Turns = 2.0;
  p.TubeRadius = 1.5;
  const double a = p.HelixRadius, bb = p.Pitch / (2.0 * Pi), n = p.Turns;
  const auto   graph = MakeGraphFromTree(TubeTree::MakeHelix(p), 0.25);
  const auto   m = Measure(graph);
  ASSERT_EQ(m->GetBranchMeasurements().size(), 1u);
  const auto & b = m->GetBranchMeasurements()[0];
  const double length = n * 2.0 * Pi * std::sqrt(a * a + bb * bb);
  const double chord = n * p.Pitch;
  EXPECT_WITHIN_5_PERCENT(b.Length, length);
  EXPECT_WITHIN_5_PERCENT(b.ChordLength, chord);
  EXPECT_WITHIN_5_PERCENT(b.Tortuosity, length / chord);
  EXPECT_WITHIN_5_PERCENT(b.MeanCurvature, a / (a * a + bb * bb));
  EXPECT_NEAR(b.AngleToReferenceAxis, 0.0, 1e-6); // whole turns: the chord is along z
  EXPECT_NEAR(b.MeanRadius, p.TubeRadius, 1e-12);
}

TEST(CenterlineGraphMeasurements, TorusArcCurvatureIsOneOverR)
{
  const double R = 12.0;
  const auto   graph = MakeGraphFromTree(TubeTree::MakeTorusArc(R, 2.0, 180.0), 0.5);
  const auto   m = Measure(graph);
  ASSERT_EQ(m->GetBranchMeasurements().size(), 1u);
  const auto & b = m->GetBranchMeasurements()[0];
  // The mean only: the graph resamples the truth polyline (vertices ~0.6 mm
  // apart) every 0.5 mm, so the turning angle is unevenly shared among the
  // graph vertices; the total turning, hence the weighted mean, is kept.
  EXPECT_WITHIN_5_PERCENT(b.MeanCurvature, 1.0 / R);
  EXPECT_WITHIN_5_PERCENT(b.Length, Pi * R);
  EXPECT_WITHIN_5_PERCENT(b.ChordLength, 2.0 * R);
  EXPECT_WITHIN_5_PERCENT(b.Tortuosity, Pi / 2.0);
  // The chord (R,0,0) -> (-R,0,0) lies along x: 90 degrees to z, 0 to x.
  EXPECT_NEAR(b.AngleToReferenceAxis, 90.0, 1e-6);
  EXPECT_NEAR(Measure(graph, V(1, 0, 0))->GetBranchMeasurements()[0].AngleToReferenceAxis, 0.0, 1e-6);
}

TEST(CenterlineGraphMeasurements, ClosedTorusIsOneCycleBranch)
{
  const double R = 12.0;
  const auto   graph = MakeGraphFromTree(TubeTree::MakeTorus(R, 2.0), 0.5);
  const auto   m = Measure(graph);
  ASSERT_EQ(m->GetBranchMeasurements().size(), 1u);
  const auto & b = m->GetBranchMeasurements()[0];
  EXPECT_TRUE(b.Closed);
  EXPECT_EQ(b.StartVertex, b.EndVertex);
  EXPECT_EQ(b.StartType, BranchEndType::Cycle);
  EXPECT_EQ(b.EndType, BranchEndType::Cycle);
  EXPECT_EQ(b.NumberOfVertices, graph->GetNumberOfVertices());
  EXPECT_EQ(b.ChordLength, 0.0);
  EXPECT_TRUE(std::isnan(b.Tortuosity));
  EXPECT_TRUE(std::isnan(b.AngleToReferenceAxis));
  EXPECT_EQ(b.ChordDirection.GetNorm(), 0.0);
  EXPECT_WITHIN_5_PERCENT(b.Length, 2.0 * Pi * R);
  // The mean only: the graph resamples the truth polyline (vertices ~0.6 mm
  // apart) every 0.5 mm, so the turning angle is unevenly shared among the
  // graph vertices; the total turning, hence the weighted mean, is kept.
  EXPECT_WITHIN_5_PERCENT(b.MeanCurvature, 1.0 / R);

  const auto & c = m->GetComponentSummaries().at(0);
  EXPECT_EQ(c.NumberOfBranches, 1u);
  EXPECT_EQ(c.NumberOfEndpoints, 0u);
  EXPECT_EQ(c.NumberOfJunctions, 0u);
  EXPECT_EQ(c.NumberOfCycles, 1u);
  EXPECT_WITHIN_5_PERCENT(c.Volume, Pi * 4.0 * 2.0 * Pi * R);
  EXPECT_WITHIN_5_PERCENT(c.BoundingBoxMaximum[0], R);
  EXPECT_WITHIN_5_PERCENT(c.BoundingBoxMinimum[1], -R);
}

TEST(CenterlineGraphMeasurements, CurvatureIsExactOnARegularPolygon)
{
  // Vertices equally spaced on a circle: kappa_i = 2 sin(phi) / (2 R sin(phi)) = 1/R.
  const double R = 5.0;
  auto         graph = GraphType::New();
  const int    n = 7; // coarse on purpose
  for (int i = 0; i < n; ++i)
  {
    const double phi = 2.0 * Pi * i / n;
    graph->AddVertex(MakeVertex(R * std::cos(phi), R * std::sin(phi), 0.0));
    if (i > 0)
    {
      graph->AddEdge(i - 1, i);
    }
  }
  graph->AddEdge(n - 1, 0);
  const auto   m = Measure(graph); // keep it alive: b refers into it
  const auto & b = m->GetBranchMeasurements().at(0);
  EXPECT_NEAR(b.MeanCurvature, 1.0 / R, 1e-12);
  EXPECT_NEAR(b.MaximumCurvature, 1.0 / R, 1e-12);
}

TEST(CenterlineGraphMeasurements, ConeRadiusProfile)
{
  const double L = 20.0, r0 = 3.0, r1 = 1.5;
  const auto   graph = MakeGraphFromTree(TubeTree::MakeCone(L, r0, r1), 0.5); // 41 vertices
  const auto   m = Measure(graph);
  ASSERT_EQ(m->GetBranchMeasurements().size(), 1u);
  const auto & b = m->GetBranchMeasurements()[0];
  // The branch starts at the lowest node id, which MakeGraphFromTree gives to
  // the cone's start (z = -L/2, radius r0).
  ASSERT_LT(graph->GetVertex(b.StartVertex).Position[2], 0.0);
  EXPECT_WITHIN_5_PERCENT(b.StartRadius, r0);
  EXPECT_WITHIN_5_PERCENT(b.EndRadius, r1);
  EXPECT_WITHIN_5_PERCENT(b.MaximumRadius, r0);
  EXPECT_WITHIN_5_PERCENT(b.MinimumRadius, r1);
  EXPECT_WITHIN_5_PERCENT(b.MeanRadius, 0.5 * (r0 + r1));
  EXPECT_NEAR(b.MeanCurvature, 0.0, 1e-9);

  // Linear profile: r(s) = r0 + (r1 - r0) s / L along the branch, and the
  // mid-vertex has the mean radius.
  const auto path = graph->GetBranches().at(0);
  ASSERT_EQ(path.size() % 2, 1u);
  const auto & mid = graph->GetVertex(path[path.size() / 2]);
  EXPECT_WITHIN_5_PERCENT(mid.Radius, 0.5 * (r0 + r1));
  double s = 0.0;
  for (std::size_t k = 0; k < path.size(); ++k)
  {
    if (k > 0)
    {
      s += graph->GetVertex(path[k - 1]).Position.EuclideanDistanceTo(graph->GetVertex(path[k]).Position);
    }
    EXPECT_WITHIN_5_PERCENT(graph->GetVertex(path[k]).Radius, r0 + (r1 - r0) * s / b.Length) << "vertex " << k;
  }
}

TEST(CenterlineGraphMeasurements, YBranchSummaryAndVolume)
{
  const TubeTree::YBranchParameters p;
  const auto                        graph = MakeGraphFromTree(TubeTree::MakeYBranch(p), 0.25);
  const auto                        m = Measure(graph);
  ASSERT_EQ(m->GetBranchMeasurements().size(), 3u);
  for (const auto & b : m->GetBranchMeasurements())
  {
    EXPECT_FALSE(b.Closed);
    // One free end and the junction, in either order.
    EXPECT_TRUE((b.StartType == BranchEndType::Junction) != (b.EndType == BranchEndType::Junction)) << "branch " << b.Id;
    EXPECT_TRUE((b.StartType == BranchEndType::Endpoint) != (b.EndType == BranchEndType::Endpoint)) << "branch " << b.Id;
    EXPECT_WITHIN_5_PERCENT(b.Length, 16.0);
    EXPECT_NEAR(b.Tortuosity, 1.0, 1e-9);
    EXPECT_NEAR(b.MeanCurvature, 0.0, 1e-9);
  }
  ASSERT_EQ(m->GetComponentSummaries().size(), 1u);
  const auto & c = m->GetComponentSummaries()[0];
  EXPECT_EQ(c.NumberOfBranches, 3u);
  EXPECT_EQ(c.NumberOfJunctions, 1u);
  EXPECT_EQ(c.NumberOfEndpoints, 3u);
  EXPECT_EQ(c.NumberOfCycles, 0u);
  EXPECT_WITHIN_5_PERCENT(c.TotalLength, p.TrunkLength + 2.0 * p.DaughterLength);
  const double volume = Pi * (p.TrunkRadius * p.TrunkRadius * p.TrunkLength +
                              p.DaughterRadius1 * p.DaughterRadius1 * p.DaughterLength +
                              p.DaughterRadius2 * p.DaughterRadius2 * p.DaughterLength);
  EXPECT_WITHIN_5_PERCENT(c.Volume, volume);
}

TEST(CenterlineGraphMeasurements, ReferenceAxisAngles)
{
  const Vector3 d = V(1.0, 1.0, 0.0) / std::sqrt(2.0);
  const auto    graph = MakeGraphFromTree(TubeTree::MakeCylinder(10.0, 1.0, d), 0.5);
  const auto    toZ = Measure(graph).GetPointer()->GetBranchMeasurements().at(0);
  EXPECT_NEAR(toZ.AngleToReferenceAxis, 90.0, 1e-6);
  EXPECT_NEAR(std::abs(toZ.ChordDirection * d), 1.0, 1e-12);
  // The axis need not be unit, and the sign does not matter (undirected lines).
  EXPECT_NEAR(itk::MeasureBranches(graph, V(3.0, 0.0, 0.0)).at(0).AngleToReferenceAxis, 45.0, 1e-6);
  EXPECT_NEAR(itk::MeasureBranches(graph, V(-1.0, 0.0, 0.0)).at(0).AngleToReferenceAxis, 45.0, 1e-6);
  EXPECT_NEAR(itk::MeasureBranches(graph, V(-1.0, -1.0, 0.0)).at(0).AngleToReferenceAxis, 0.0, 1e-6);
  EXPECT_NEAR(itk::MeasureBranches(graph).at(0).AngleToReferenceAxis, 90.0, 1e-6);
}

TEST(CenterlineGraphMeasurements, LoopOnAJunctionLabelsAndIsolatedVertex)
{
  // Tail 0-1, unit square loop 1-2-3-4-1 (vertex 1 is a junction), isolated 5.
  auto graph = GraphType::New();
  graph->AddVertex(MakeVertex(-2, 0, 0, 1.0, 7));
  graph->AddVertex(MakeVertex(0, 0, 0, 1.0, 7));
  graph->AddVertex(MakeVertex(1, 0, 0, 1.0, 3));
  graph->AddVertex(MakeVertex(1, 1, 0, 1.0, 7));
  graph->AddVertex(MakeVertex(0, 1, 0, 1.0, 3));
  graph->AddVertex(MakeVertex(9, 9, 9, 0.5, 5));
  graph->AddEdge(0, 1);
  graph->AddEdge(1, 2);
  graph->AddEdge(2, 3);
  graph->AddEdge(3, 4);
  graph->AddEdge(4, 1);
  const auto m = Measure(graph);

  ASSERT_EQ(m->GetBranchMeasurements().size(), 2u);
  const auto & tail = m->GetBranchMeasurements()[0];
  EXPECT_EQ(tail.StartVertex, 0u);
  EXPECT_EQ(tail.EndVertex, 1u);
  EXPECT_EQ(tail.StartType, BranchEndType::Endpoint);
  EXPECT_EQ(tail.EndType, BranchEndType::Junction);
  EXPECT_EQ(tail.NumberOfVertices, 2u);
  EXPECT_DOUBLE_EQ(tail.Length, 2.0);
  EXPECT_EQ(tail.MeanCurvature, 0.0); // no interior vertex
  const auto & loop = m->GetBranchMeasurements()[1];
  EXPECT_TRUE(loop.Closed);
  EXPECT_EQ(loop.StartVertex, 1u);
  EXPECT_EQ(loop.StartType, BranchEndType::Junction);
  EXPECT_EQ(loop.EndType, BranchEndType::Junction);
  EXPECT_EQ(loop.NumberOfVertices, 4u);
  EXPECT_DOUBLE_EQ(loop.Length, 4.0);
  EXPECT_EQ(loop.ChordLength, 0.0);
  EXPECT_TRUE(std::isnan(loop.Tortuosity));
  // Four right-angle corners: 2 sin(90 deg) / sqrt(2), the seam included.
  EXPECT_NEAR(loop.MeanCurvature, std::sqrt(2.0), 1e-12);

  ASSERT_EQ(m->GetComponentSummaries().size(), 2u);
  const auto & c0 = m->GetComponentSummaries()[0];
  EXPECT_EQ(c0.Label, 7);
  EXPECT_EQ(c0.NumberOfVertices, 5u);
  EXPECT_EQ(c0.NumberOfEdges, 5u);
  EXPECT_EQ(c0.NumberOfBranches, 2u);
  EXPECT_EQ(c0.NumberOfJunctions, 1u);
  EXPECT_EQ(c0.NumberOfEndpoints, 1u);
  EXPECT_EQ(c0.NumberOfCycles, 1u);
  EXPECT_DOUBLE_EQ(c0.TotalLength, 6.0);
  EXPECT_NEAR(c0.Volume, Pi * 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(c0.BoundingBoxMinimum[0], -2.0);
  EXPECT_DOUBLE_EQ(c0.BoundingBoxMaximum[0], 1.0);
  EXPECT_DOUBLE_EQ(c0.BoundingBoxMaximum[1], 1.0);
  const auto & c1 = m->GetComponentSummaries()[1];
  EXPECT_EQ(c1.Label, 5);
  EXPECT_EQ(c1.NumberOfVertices, 1u);
  EXPECT_EQ(c1.NumberOfBranches, 0u);
  EXPECT_EQ(c1.TotalLength, 0.0);
  EXPECT_EQ(c1.Volume, 0.0);
  EXPECT_EQ(c1.BoundingBoxMinimum, graph->GetVertex(5).Position);
  EXPECT_EQ(c1.BoundingBoxMaximum, graph->GetVertex(5).Position);
}

TEST(CenterlineGraphMeasurements, LabelTieTakesTheSmallest)
{
  auto graph = GraphType::New();
  graph->AddVertex(MakeVertex(0, 0, 0, 1.0, 4));
  graph->AddVertex(MakeVertex(1, 0, 0, 1.0, 2));
  graph->AddEdge(0, 1);
  EXPECT_EQ(itk::SummarizeComponents(graph).at(0).Label, 2);
}

TEST(CenterlineGraphMeasurements, EmptyGraphAndRecompute)
{
  auto graph = GraphType::New();
  auto m = Measure(graph);
  EXPECT_TRUE(m->GetBranchMeasurements().empty());
  EXPECT_TRUE(m->GetComponentSummaries().empty());
  // Results follow the graph at the next Compute().
  graph->AddVertex(MakeVertex(0, 0, 0));
  graph->AddVertex(MakeVertex(0, 0, 3));
  graph->AddEdge(0, 1);
  m->Compute();
  ASSERT_EQ(m->GetBranchMeasurements().size(), 1u);
  EXPECT_DOUBLE_EQ(m->GetBranchMeasurements()[0].Length, 3.0);
}

TEST(CenterlineGraphMeasurements, BadInputsThrow)
{
  auto m = MeasurementsType::New();
  EXPECT_THROW(m->Compute(), itk::ExceptionObject); // no graph

  auto graph = GraphType::New();
  graph->AddVertex(MakeVertex(0, 0, 0));
  m->SetGraph(graph);
  m->SetReferenceAxis(V(0, 0, 0));
  EXPECT_THROW(m->Compute(), itk::ExceptionObject);
  m->SetReferenceAxis(V(std::numeric_limits<double>::quiet_NaN(), 0, 1));
  EXPECT_THROW(m->Compute(), itk::ExceptionObject);
  m->SetReferenceAxis(V(0, 1, 0));
  EXPECT_NO_THROW(m->Compute());

  graph->AddVertex(MakeVertex(std::numeric_limits<double>::infinity(), 0, 0));
  try
  {
    m->Compute();
    FAIL() << "a non-finite position must throw";
  }
  catch (const itk::ExceptionObject & e)
  {
    EXPECT_NE(std::string(e.GetDescription()).find("Vertex 1"), std::string::npos) << e.GetDescription();
  }
}
