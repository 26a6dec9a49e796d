/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphToCenterlineGraphFilter.h"
#include "itkCenterlineGraphComponentFilter.h"
#include "itkCenterlineGraphGapBridgingFilter.h"
#include "itkCenterlineGraphJunctionMergingFilter.h"
#include "itkCenterlineGraphSmoothingFilter.h"
#include "itkCenterlineGraphSpurPruningFilter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace itk
{
/** A pass-through step, to test the base class on its own. */
class CenterlineGraphCopyFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphCopyFilter);
  using Self = CenterlineGraphCopyFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphCopyFilter, CenterlineGraphToCenterlineGraphFilter);
  unsigned int m_Runs{ 0 };

protected:
  CenterlineGraphCopyFilter() = default;
  void
  GenerateData() override
  {
    this->CopyInputToOutput();
    ++m_Runs;
  }
};
} // namespace itk

namespace
{
using GraphType = itk::CenterlineGraph;
using Id = GraphType::VertexIdType;

Id
AddPoint(GraphType * g, double x, double y, double radius = 1.0)
{
  GraphType::Vertex v;
  v.Position[0] = x;
  v.Position[1] = y;
  v.Radius = radius;
  return g->AddVertex(v);
}

// A Y-shaped tube as a fragmented extraction would give it: a trunk along -x,
// a double junction J1 (0, 0) - J2 (0.4, 0), a short spur on J2, an upper arm
// broken by a gap of about 3 r, and a lower arm.
GraphType::Pointer
MakeFragmentedY()
{
  auto g = GraphType::New();
  const Id j1 = AddPoint(g, 0, 0);
  const Id j2 = AddPoint(g, 0.4, 0);
  g->AddEdge(j1, j2);
  Id prev = j1;
  for (int k = 1; k <= 20; ++k)
  {
    const Id v = AddPoint(g, -k, 0);
    g->AddEdge(prev, v);
    prev = v;
  }
  prev = j1;
  for (int k = 1; k <= 15; ++k)
  {
    if (k == 8 || k == 9)
    {
      continue; // the gap
    }
    const Id v = AddPoint(g, 0.7 * k, 0.7 * k);
    if (k != 10)
    {
      g->AddEdge(prev, v);
    }
    prev = v;
  }
  prev = j2;
  for (int k = 1; k <= 15; ++k)
  {
    const Id v = AddPoint(g, 0.4 + 0.7 * k, -0.7 * k);
    g->AddEdge(prev, v);
    prev = v;
  }
  const Id spur = AddPoint(g, 0.9, 0.3);
  g->AddEdge(j2, spur);
  return g;
}
} // namespace

TEST(CenterlineGraphToCenterlineGraphFilter, OutputIsACopyAndInputIsUntouched)
{
  auto input = MakeFragmentedY();
  auto filter = itk::CenterlineGraphCopyFilter::New();
  ASSERT_NE(filter->GetOutput(), nullptr); // made by MakeOutput
  EXPECT_STREQ(filter->MakeOutput(0)->GetNameOfClass(), "CenterlineGraph");
  filter->SetInput(input);
  EXPECT_EQ(filter->GetInput(), input.GetPointer());
  filter->Update();
  GraphType * out = filter->GetOutput();
  EXPECT_NE(out, input.GetPointer());
  EXPECT_EQ(out->GetNumberOfVertices(), input->GetNumberOfVertices());
  EXPECT_EQ(out->GetEdges(), input->GetEdges());
  EXPECT_EQ(filter->m_Runs, 1u);

  // Up to date: no re-execution; a changed input re-executes.
  filter->Update();
  EXPECT_EQ(filter->m_Runs, 1u);
  input->AddVertex(GraphType::Vertex{});
  filter->Update();
  EXPECT_EQ(filter->m_Runs, 2u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfVertices(), input->GetNumberOfVertices());
}

TEST(CenterlineGraphToCenterlineGraphFilter, MissingInputThrows)
{
  auto filter = itk::CenterlineGraphCopyFilter::New();
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}

TEST(CenterlineGraphToCenterlineGraphFilter, FullCleanUpChainGivesOneTree)
{
  auto input = MakeFragmentedY();
  ASSERT_EQ(input->GetNumberOfComponents(), 2u);
  ASSERT_EQ(input->GetJunctions().size(), 2u);

  auto prune = itk::CenterlineGraphSpurPruningFilter::New();
  auto merge = itk::CenterlineGraphJunctionMergingFilter::New();
  auto bridge = itk::CenterlineGraphGapBridgingFilter::New();
  auto smooth = itk::CenterlineGraphSmoothingFilter::New();
  auto drop = itk::CenterlineGraphComponentFilter::New();
  prune->SetInput(input);
  merge->SetInput(prune->GetOutput());
  bridge->SetInput(merge->GetOutput());
  smooth->SetInput(bridge->GetOutput());
  drop->SetInput(smooth->GetOutput());
  drop->SetMinimumLength(1.0);
  drop->Update();

  const GraphType * out = drop->GetOutput();
  EXPECT_EQ(prune->GetNumberOfPrunedBranches(), 1u);
  EXPECT_EQ(bridge->GetNumberOfBridges(), 1u);
  EXPECT_EQ(drop->GetNumberOfDroppedComponents(), 0u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_EQ(out->GetNumberOfCycles(), 0u);
  EXPECT_EQ(out->GetJunctions().size(), 1u);
  EXPECT_EQ(out->GetEndpoints().size(), 3u);
  EXPECT_EQ(out->GetBranches().size(), 3u);
  // The tips did not move.
  for (const Id e : out->GetEndpoints())
  {
    const auto & p = out->GetVertex(e).Position;
    const bool   trunk = std::abs(p[0] + 20.0) < 1e-12 && std::abs(p[1]) < 1e-12;
    const bool   upper = std::abs(p[0] - 10.5) < 1e-12 && std::abs(p[1] - 10.5) < 1e-12;
    const bool   lower = std::abs(p[0] - 10.9) < 1e-12 && std::abs(p[1] + 10.5) < 1e-12;
    EXPECT_TRUE(trunk || upper || lower) << p;
  }

  // Changing a parameter upstream re-runs the chain.
  prune->SetSpurLengthFactor(0.0);
  drop->Update();
  EXPECT_EQ(prune->GetNumberOfPrunedBranches(), 0u);
  EXPECT_EQ(drop->GetOutput()->GetNumberOfComponents(), 1u);
}
