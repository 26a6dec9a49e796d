/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphComponentFilter.h"
#include "itkCenterlineGraphGapBridgingFilter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
using GraphType = itk::CenterlineGraph;
using FilterType = itk::CenterlineGraphComponentFilter;
using Id = GraphType::VertexIdType;

Id
AddChain(GraphType * g, double x0, double y0, int count)
{
  const Id first = g->GetNumberOfVertices();
  for (int k = 0; k < count; ++k)
  {
    GraphType::Vertex v;
    v.Position[0] = x0 + k;
    v.Position[1] = y0;
    v.Radius = 1.0;
    g->AddVertex(v);
    if (k > 0)
    {
      g->AddEdge(first + k - 1, first + k);
    }
  }
  return first;
}

// Components of length 10 (ids 0..10), 2 (ids 11..13) and 0 (id 14).
GraphType::Pointer
MakeThree()
{
  auto g = GraphType::New();
  AddChain(g, 0, 0, 11);
  AddChain(g, 0, 20, 3);
  AddChain(g, 0, 40, 1);
  return g;
}
} // namespace

TEST(CenterlineGraphComponentFilter, DropsShortComponents)
{
  auto filter = FilterType::New();
  filter->SetInput(MakeThree());
  filter->SetMinimumLength(5.0);
  filter->Update();
  auto out = filter->GetOutput();
  EXPECT_EQ(filter->GetNumberOfDroppedComponents(), 2u);
  EXPECT_EQ(out->GetNumberOfComponents(), 1u);
  EXPECT_EQ(out->GetNumberOfVertices(), 11u);
  EXPECT_DOUBLE_EQ(out->GetTotalLength(), 10.0);

  filter->SetMinimumLength(1.0); // only the isolated vertex goes
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfDroppedComponents(), 1u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfVertices(), 14u);
}

TEST(CenterlineGraphComponentFilter, DefaultKeepsEverything)
{
  auto input = MakeThree();
  auto filter = FilterType::New();
  filter->SetInput(input);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfDroppedComponents(), 0u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfVertices(), 15u);
  EXPECT_EQ(filter->GetOutput()->GetEdges(), input->GetEdges());
}

TEST(CenterlineGraphComponentFilter, RingStaysRingAndChainsAfterBridging)
{
  auto      g = GraphType::New();
  const int n = 20;
  for (int i = 0; i < n; ++i)
  {
    GraphType::Vertex v;
    v.Position[0] = 5 * std::cos(2 * M_PI * i / n);
    v.Position[1] = 5 * std::sin(2 * M_PI * i / n);
    g->AddVertex(v);
  }
  for (int i = 0; i < n; ++i)
  {
    g->AddEdge(i, (i + 1) % n);
  }
  AddChain(g, 100, 0, 3);   // 2 mm fragment, far away
  AddChain(g, 103.5, 0, 3); // collinear, 1.5 r gap: bridged first
  auto bridge = itk::CenterlineGraphGapBridgingFilter::New();
  bridge->SetInput(g);
  auto filter = FilterType::New();
  filter->SetInput(bridge->GetOutput());
  filter->SetMinimumLength(5.0); // bridged fragment: 2 + 1.5 + 2 = 5.5 stays
  filter->Update();
  EXPECT_EQ(bridge->GetNumberOfBridges(), 1u);
  EXPECT_EQ(filter->GetNumberOfDroppedComponents(), 0u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfComponents(), 2u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfCycles(), 1u);

  filter->SetMinimumLength(6.0);
  filter->Update();
  EXPECT_EQ(filter->GetNumberOfDroppedComponents(), 1u);
  EXPECT_EQ(filter->GetOutput()->GetNumberOfVertices(), static_cast<std::size_t>(n));
  EXPECT_EQ(filter->GetOutput()->GetNumberOfCycles(), 1u);
  EXPECT_EQ(filter->GetOutput()->GetBranches().size(), 1u);
}

TEST(CenterlineGraphComponentFilter, NegativeLengthThrows)
{
  auto filter = FilterType::New();
  filter->SetInput(MakeThree());
  filter->SetMinimumLength(-1.0);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
}
