// Links against an installed TubeVote: accumulates the inward rays of a ring
// of points around the z axis, builds a two-edge CenterlineGraph, and asks the
// pipeline library (TubeVote::Pipeline) for its step count.
#include "itkCenterlineGraph.h"
#include "itkNormalAccumulationImageFilter.h"
#include "itkMinimumMaximumImageCalculator.h"
#include "tvPipeline.h"

#include <cmath>
#include <cstdlib>
#include <iostream>

int
main()
{
  using PointSet = itk::OrientedPointSet3;
  auto points = PointSet::New();
  const double radius = 5.0; // mm
  for (unsigned i = 0; i < 36; ++i)
  {
    const double a = 2.0 * M_PI * i / 36.0;
    PointSet::PointType p;
    p[0] = radius * std::cos(a);
    p[1] = radius * std::sin(a);
    p[2] = 0.0;
    PointSet::PixelType n;
    n[0] = -std::cos(a);
    n[1] = -std::sin(a);
    n[2] = 0.0;
    points->SetPoint(i, p);
    points->SetPointData(i, n);
  }
  auto accumulation = itk::NormalAccumulationImageFilter<PointSet>::New();
  accumulation->SetInput(points);
  accumulation->SetMaximumRadius(6.0);
  itk::NormalAccumulationImageFilter<PointSet>::SpacingType spacing;
  spacing.Fill(0.5);
  accumulation->SetSpacing(spacing);
  accumulation->Update();
  auto range = itk::MinimumMaximumImageCalculator<itk::Image<uint32_t, 3>>::New();
  range->SetImage(accumulation->GetOutput());
  range->ComputeMaximum();

  auto graph = itk::CenterlineGraph::New();
  itk::CenterlineGraph::Vertex v;
  for (int k = 0; k < 3; ++k)
  {
    v.Position[2] = 2.0 * k;
    v.Radius = radius;
    graph->AddVertex(v);
  }
  graph->AddEdge(0, 1);
  graph->AddEdge(1, 2);

  std::cout << "max accumulation " << range->GetMaximum() << ", graph length " << graph->GetTotalLength()
            << " mm, " << graph->GetBranches().size() << " branch" << std::endl;
  // Every ray crosses the axis voxel; the graph is one 4 mm branch.
  // The pipeline library is installed and linked: a mesh run with the
  // defaults has 9 steps (face normals ... refinement).
  const std::size_t steps = tubevote::PipelineStepCount(tubevote::PipelineInputKind::Mesh, tubevote::PipelineParameters());
  std::cout << "pipeline steps " << steps << std::endl;
  const bool ok = range->GetMaximum() >= 30 && std::abs(graph->GetTotalLength() - 4.0) < 1e-9 &&
                  graph->GetBranches().size() == 1 && steps == 9;
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
