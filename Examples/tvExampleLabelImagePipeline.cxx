// The full TubeVote pipeline on a label image, with the one-call filter.
//   tvExampleLabelImagePipeline LABELS RMAX OUTPUT.json [LABEL]
// LABELS: .nrrd .nii.gz .mha segmentation; RMAX: largest tube radius, mm;
// LABEL: the label value of the tubes (default: every non-zero voxel).
#include "itkImageFileReader.h"
#include "itkOrientedPointsToCenterlineGraphFilter.h"
#include "itkSegmentationToOrientedPointsFilter.h"
#include "tvCenterlineGraphIO.h"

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
  using PointSet = itk::OrientedPointSet3;
  try
  {
    // 1. Read the segmentation (spacing, origin and direction are kept: mm, LPS).
    LabelImage::Pointer labels = itk::ReadImage<LabelImage>(argv[1]);
    // 2. Boundary voxels with the smoothed mask gradient as inward normal.
    using Boundary = itk::SegmentationToOrientedPointsFilter<LabelImage, PointSet>;
    auto boundary = Boundary::New();
    boundary->SetInput(labels);
    if (argc == 5)
    {
      boundary->SetForegroundMode(Boundary::ForegroundModeEnum::Label);
      boundary->SetLabel(static_cast<unsigned short>(std::atoi(argv[4])));
    }
    // 3. Accumulation, confidence, geodesic graph and clean-up in one filter,
    //    the maps on the image's own grid so that they overlay it.
    auto vote = itk::OrientedPointsToCenterlineGraphFilter<PointSet>::New();
    vote->SetInput(boundary->GetOutput());
    vote->SetMaximumRadius(std::atof(argv[2]));
    vote->GetAccumulationFilter()->SetOutputParametersFromImage(labels);
    vote->Update();
    // 4. Write the graph.
    const itk::CenterlineGraph * graph = vote->GetOutput();
    tubevote::WriteCenterlineGraphJSON(*graph, argv[3]);

    std::cout << "boundary points: " << boundary->GetOutput()->GetNumberOfPoints() << "\n"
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
