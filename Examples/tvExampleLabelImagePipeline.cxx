// The full TubeVote run on a label image: one call of the library's
// pipeline, as `tubevote centerline` makes it.
//   tvExampleLabelImagePipeline LABELS RMAX OUTPUT.json [LABEL]
// LABELS: .nrrd .nii.gz .mha segmentation; RMAX: largest tube radius, mm
// (0: estimated from the largest inscribed ball); LABEL: the label value of
// the tubes (default: every non-zero voxel).
#include "itkImageFileReader.h"
#include "tvCenterlineGraphIO.h"
#include "tvPipeline.h"

#include <cmath>
#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc != 4 && argc != 5)
  {
    std::cerr << "usage: " << argv[0] << " LABELS RMAX OUTPUT.json [LABEL]" << std::endl;
    return EXIT_FAILURE;
  }
  using LabelImage = itk::Image<unsigned short, 3>;
  try
  {
    tubevote::PipelineParameters parameters;
    parameters.rmax = std::atof(argv[2]);
    if (argc == 5)
      parameters.label = std::atoi(argv[4]);
    // 1. Read the segmentation (spacing, origin and direction are kept: mm,
    //    LPS) and keep the box around the foreground; the maps and the graph
    //    stay on the image's own grid.
    const tubevote::PipelineInput input =
      tubevote::MakeVolumeInput(itk::ReadImage<LabelImage>(argv[1]).GetPointer(), parameters, argv[1]);
    // 2. The run: boundary voxels with gradient normals, accumulation,
    //    confidence, geodesic graph, clean-up along the mask, refinement.
    const tubevote::PipelineResult run = tubevote::RunPipeline(input, parameters);
    // 3. Write the graph.
    const itk::CenterlineGraph * graph = run.graph;
    tubevote::WriteCenterlineGraphJSON(*graph, argv[3]);

    std::cout << "boundary points: " << run.summary.numberOfPoints << "\n"
              << "vertices: " << graph->GetNumberOfVertices() << "\n"
              << "branches: " << graph->GetBranches().size() << "\n"
              << "junctions: " << graph->GetJunctions().size() << "\n"
              << "length: " << graph->GetTotalLength() << " mm" << std::endl;
    return graph->GetNumberOfVertices() > 0 ? EXIT_SUCCESS : EXIT_FAILURE;
  }
  catch (const std::exception & e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }
}
