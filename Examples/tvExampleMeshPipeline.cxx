// The full TubeVote pipeline on a surface mesh, wired by hand from the filters.
//   tvExampleMeshPipeline MESH RMAX OUTPUT.json
// MESH: .off .ply .stl .obj .vtk .vtp of unknown winding; RMAX: largest tube radius, mm.
#include "itkAccumulationConfidenceImageFilter.h"
#include "itkCenterlineGraphCleanupFilter.h"
#include "itkCenterlineGraphRayRefinementFilter.h"
#include "itkConfidenceToCenterlineGraphFilter.h"
#include "itkMeshToOrientedPointsFilter.h"
#include "itkNormalAccumulationImageFilter.h"
#include "itkNormalOrientationVoteFilter.h"
#include "itkOrientedPointSetNormalSmoothingFilter.h"
#include "tvCenterlineGraphIO.h"
#include "tvMeshIO.h"

#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc != 4)
  {
    std::cerr << "usage: " << argv[0] << " MESH RMAX OUTPUT.json" << std::endl;
    return EXIT_FAILURE;
  }
  using PointSet = itk::OrientedPointSet3;
  const double rmax = std::atof(argv[2]);
  try
  {
    // 1. Read the mesh as triangles (mm).
    tubevote::TriangleMeshType::Pointer mesh = tubevote::ReadTriangleMesh(argv[1]);
    // 2. One point per face with its raw normal (sign unknown, no smoothing yet).
    auto faces = itk::MeshToOrientedPointsFilter<tubevote::TriangleMeshType, PointSet>::New();
    faces->SetInput(mesh);
    faces->SetNormalSmoothingRadius(0.0);
    faces->Update();
    const double h = faces->GetMeanEdgeLength(); // grid step: the mean edge length, mm
    itk::NormalAccumulationImageFilter<PointSet>::SpacingType spacing;
    spacing.Fill(h);
    // 3. Rays along +n and -n, then each normal is flipped to the side that votes more.
    auto both = itk::NormalAccumulationImageFilter<PointSet>::New();
    both->SetInput(faces->GetOutput());
    both->SetMaximumRadius(rmax);
    both->SetSpacing(spacing);
    both->SetBidirectional(true);
    auto orient = itk::NormalOrientationVoteFilter<PointSet>::New();
    orient->SetInput(faces->GetOutput());
    orient->SetAccumulationImage(both->GetOutput());
    orient->SetMaximumRadius(rmax);
    // 4. Smooth the now inward normals over 2 grid steps, weighted by face area.
    auto smooth = itk::OrientedPointSetNormalSmoothingFilter<PointSet>::New();
    smooth->SetInput(orient->GetOutput());
    smooth->SetNormalSmoothingRadius(2.0 * h);
    smooth->SetWeights(faces->GetFaceAreas());
    // 5. Accumulation: how many inward rays cross each voxel.
    auto accumulation = itk::NormalAccumulationImageFilter<PointSet>::New();
    accumulation->SetInput(smooth->GetOutput());
    accumulation->SetMaximumRadius(rmax);
    accumulation->SetSpacing(spacing);
    // 6. Confidence (votes / accumulation) and radius maps.
    auto confidence = itk::AccumulationConfidenceImageFilter<PointSet>::New();
    confidence->SetAccumulationImage(accumulation->GetOutput());
    confidence->SetPointSet(smooth->GetOutput());
    confidence->SetMaximumRadius(rmax);
    // 7. Geodesic graph through the confident voxels.
    auto graph = itk::ConfidenceToCenterlineGraphFilter<>::New();
    graph->SetConfidenceImage(confidence->GetConfidenceOutput());
    graph->SetAccumulationImage(accumulation->GetOutput());
    graph->SetRadiusImage(confidence->GetRadiusOutput());
    // 8. Clean-up: prune spurs, merge junctions, bridge gaps, smooth.
    auto cleanup = itk::CenterlineGraphCleanupFilter::New();
    cleanup->SetInput(graph->GetOutput());
    // 9. Refinement: each vertex moves across its branch to the least-squares
    // centre of the rays that voted near it (finer than the grid).
    auto refine = itk::CenterlineGraphRayRefinementFilter<PointSet>::New();
    refine->SetInput(cleanup->GetOutput());
    refine->SetPointSet(smooth->GetOutput());
    refine->SetRayMaxima(confidence->GetRayMaximaOutput());
    refine->SetGridStep(spacing[0]);
    refine->Update();
    // 10. Write the graph as centerline.json (vertices, edges, branches, summary).
    const itk::CenterlineGraph * result = refine->GetOutput();
    tubevote::WriteCenterlineGraphJSON(*result, argv[3]);

    std::cout << "points: " << smooth->GetOutput()->GetNumberOfPoints() << "\n"
              << "vertices: " << result->GetNumberOfVertices() << "\n"
              << "branches: " << result->GetBranches().size() << "\n"
              << "junctions: " << result->GetJunctions().size() << "\n"
              << "length: " << result->GetTotalLength() << " mm" << std::endl;
    return result->GetNumberOfVertices() > 0 ? EXIT_SUCCESS : EXIT_FAILURE;
  }
  catch (const std::exception & e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }
}
