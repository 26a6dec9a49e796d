// Only the accumulation and confidence maps of a mesh, written as NRRD.
//   tvExampleMaps MESH RMAX OUTPUT_DIR
// MESH: a closed or open surface wound outward (counter-clockwise seen from
// outside); RMAX: largest tube radius, mm. Writes accumulation.nrrd,
// confidence.nrrd and radius.nrrd into OUTPUT_DIR (which must exist).
#include "itkAccumulationConfidenceImageFilter.h"
#include "itkMeshToOrientedPointsFilter.h"
#include "itkMinimumMaximumImageCalculator.h"
#include "itkNormalAccumulationImageFilter.h"
#include "tvImageIO.h"
#include "tvMeshIO.h"

#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  if (argc != 4)
  {
    std::cerr << "usage: " << argv[0] << " MESH RMAX OUTPUT_DIR" << std::endl;
    return EXIT_FAILURE;
  }
  using PointSet = itk::OrientedPointSet3;
  const double      rmax = std::atof(argv[2]);
  const std::string dir = argv[3];
  try
  {
    // 1. Face centroids with inward normals, smoothed over 2 mean edge lengths.
    auto faces = itk::MeshToOrientedPointsFilter<tubevote::TriangleMeshType, PointSet>::New();
    faces->SetInput(tubevote::ReadTriangleMesh(argv[1]));
    faces->Update();
    // 2. Accumulation map on a grid of one mean edge length.
    auto accumulation = itk::NormalAccumulationImageFilter<PointSet>::New();
    accumulation->SetInput(faces->GetOutput());
    accumulation->SetMaximumRadius(rmax);
    itk::NormalAccumulationImageFilter<PointSet>::SpacingType spacing;
    spacing.Fill(faces->GetMeanEdgeLength());
    accumulation->SetSpacing(spacing);
    // 3. Confidence and radius maps on the same grid.
    auto confidence = itk::AccumulationConfidenceImageFilter<PointSet>::New();
    confidence->SetAccumulationImage(accumulation->GetOutput());
    confidence->SetPointSet(faces->GetOutput());
    confidence->SetMaximumRadius(rmax);
    confidence->Update();
    // 4. Write the maps (gzip-compressed NRRD, physical grid kept).
    tubevote::WriteImageFile(accumulation->GetOutput(), dir + "/accumulation.nrrd");
    tubevote::WriteImageFile(confidence->GetConfidenceOutput(), dir + "/confidence.nrrd");
    tubevote::WriteImageFile(confidence->GetRadiusOutput(), dir + "/radius.nrrd");

    auto acc = itk::MinimumMaximumImageCalculator<itk::Image<uint32_t, 3>>::New();
    acc->SetImage(accumulation->GetOutput());
    acc->ComputeMaximum();
    auto conf = itk::MinimumMaximumImageCalculator<itk::Image<float, 3>>::New();
    conf->SetImage(confidence->GetConfidenceOutput());
    conf->ComputeMaximum();
    const auto size = accumulation->GetOutput()->GetLargestPossibleRegion().GetSize();
    std::cout << "grid: " << size[0] << " x " << size[1] << " x " << size[2] << "\n"
              << "max accumulation: " << acc->GetMaximum() << "\n"
              << "max confidence: " << conf->GetMaximum() << std::endl;
    // A tube makes many rays meet on its axis, and some voxels there are confident.
    return acc->GetMaximum() >= 10 && conf->GetMaximum() > 0.5f ? EXIT_SUCCESS : EXIT_FAILURE;
  }
  catch (const std::exception & e)
  {
    std::cerr << "error: " << e.what() << std::endl;
    return EXIT_FAILURE;
  }
}
