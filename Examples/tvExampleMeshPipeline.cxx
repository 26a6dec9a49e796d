// The full TubeVote run on a surface mesh: one call of the library's
// pipeline, as `tubevote centerline` makes it.
//   tvExampleMeshPipeline MESH RMAX OUTPUT.json
// MESH: .off .ply .stl .obj .vtk .vtp of unknown winding; RMAX: largest tube radius, mm.
// The filters it runs (tvPipeline.h) can also be wired by hand: see
// tvExampleMaps.cxx for the accumulation and confidence maps.
#include "tvCenterlineGraphIO.h"
#include "tvMeshIO.h"
#include "tvPipeline.h"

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
  try
  {
    // 1. Read the mesh as triangles (mm).
    const auto                    mesh = tubevote::ReadTriangleMesh(argv[1]);
    const tubevote::PipelineInput input = tubevote::MakeMeshInput(mesh, argv[1]);
    // 2. The run: face normals, their orientation vote and smoothing, the
    //    accumulation, confidence, geodesic graph, clean-up and refinement,
    //    with the command line's defaults (grid step: the mean edge length).
    tubevote::PipelineParameters parameters;
    parameters.rmax = std::atof(argv[2]);
    const tubevote::PipelineResult run = tubevote::RunPipeline(input, parameters);
    // 3. Write the graph as centerline.json (vertices, edges, branches, summary).
    const itk::CenterlineGraph * result = run.graph;
    tubevote::WriteCenterlineGraphJSON(*result, argv[3]);

    std::cout << "points: " << run.summary.numberOfPoints << "\n"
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
