/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvPipelineSources.h"

#include "itkMeshToOrientedPointsFilter.h"
#include "itkPointCloudNormalEstimationFilter.h"
#include "itkSegmentationToOrientedPointsFilter.h"
#include "tvInputError.h"
#include "tvMaximumRadiusEstimate.h"
#include "tvPointSpacing.h"

#include <algorithm>
#include <cmath>

namespace tubevote
{
namespace
{
using PointSet = itk::OrientedPointSet3;

/** Whether the normals' signs are voted (auto, winding) rather than given. */
bool
VotesOrientation(const PipelineParameters & p)
{
  return p.orientation == NormalOrientation::Auto || p.orientation == NormalOrientation::Winding;
}
} // namespace

OrientedInput
MeshToPoints(const PipelineInput & input, const PipelineParameters & p, double budget, PipelineSteps & steps)
{
  OrientedInput in;
  in.notes = input.notes;
  in.numberOfFaces = input.mesh->GetNumberOfCells();
  using MeshFilter = itk::MeshToOrientedPointsFilter<PipelineInput::MeshType, PointSet>;
  auto faces = MeshFilter::New();
  faces->SetInput(input.mesh);
  faces->SetOrientation(p.orientation == NormalOrientation::Inward ? MeshFilter::OrientationEnum::Inward
                                                                    : MeshFilter::OrientationEnum::Outward);
  faces->SetNormalSmoothingRadius(0.0); // smoothing runs after the orientation
  faces->SetComputeWindingPatches(p.orientation == NormalOrientation::Winding);
  faces->SetMaximumSampleSpacing(p.sampleSpacing >= 0.0 ? p.sampleSpacing : 0.0);
  // Refuse a sampling whose rays alone would not fit in the memory budget
  // (each costs about 200 bytes through the pipeline).
  faces->SetMaximumNumberOfSamples(static_cast<itk::SizeValueType>(std::max(1.0, budget / 200.0)));
  steps.Watch(faces, "face normals");
  faces->Update();
  // Default sampling: one ray per face (the paper) at the default grid, the
  // mean edge length; rays at most 2 grid steps apart when the grid step is
  // finer than the mesh, where one ray per face leaves too few rays per
  // voxel (Validation.md, case 5). That case runs the faces again.
  if (p.sampleSpacing < 0.0 && p.gridStep > 0.0 && p.gridStep < faces->GetMeanEdgeLength())
  {
    faces->SetMaximumSampleSpacing(2.0 * p.gridStep);
    faces->Update();
  }
  in.points = faces->GetOutput();
  in.faceIds = faces->GetFaceIds();
  in.weights = faces->GetFaceAreas();
  in.oriented = !VotesOrientation(p);
  in.patches = faces->GetWindingPatchIds(); // empty unless winding
  in.gridStep = faces->GetMeanEdgeLength();
  in.sampleSpacing = faces->GetEffectiveSampleSpacing();
  if (faces->GetNumberOfSampledFaces() > 0)
  {
    in.notes.push_back(std::to_string(faces->GetNumberOfSampledFaces()) + " faces larger than the sample spacing (" +
                       std::to_string(faces->GetEffectiveSampleSpacing()) + " mm) cast several rays: " +
                       std::to_string(in.points->GetNumberOfPoints()) + " rays in all");
  }
  // The foreground mask of a mesh (in.mask) would be computed here; RunPipeline
  // gives any in.mask to the graph (SetForegroundMask) with the clean-up.
  return in;
}

OrientedInput
CloudToPoints(const PipelineInput & input, const PipelineParameters & p, PipelineSteps & steps)
{
  OrientedInput in;
  in.notes = input.notes;
  const PointSet * cloud = input.points;
  if (cloud->GetNumberOfPoints() < 3)
  {
    throw InputError(input.name,
                     "a point cloud needs at least 3 points, got " + std::to_string(cloud->GetNumberOfPoints()));
  }
  in.gridStep = MeanNearestNeighbourDistance(cloud);
  if (input.hasNormals)
  {
    // Given normals follow the usual outward convention unless told: the
    // rays go inward. A copy, so that the input stays as given.
    auto copy = PointSet::New();
    copy->SetPoints(const_cast<PointSet::PointsContainer *>(cloud->GetPoints())); // shared, never modified
    auto normals = PointSet::PointDataContainer::New();
    normals->Reserve(cloud->GetNumberOfPoints());
    const bool flip = p.orientation != NormalOrientation::Inward;
    for (auto it = cloud->GetPointData()->Begin(); it != cloud->GetPointData()->End(); ++it)
    {
      normals->InsertElement(it.Index(), flip ? -it.Value() : it.Value());
    }
    copy->SetPointData(normals);
    in.points = copy;
    in.oriented = !VotesOrientation(p);
    in.givenNormals = true;
    if (p.orientation == NormalOrientation::Winding)
    {
      in.notes.push_back("a point cloud has no winding: orientation voted per point (as auto)");
    }
  }
  else
  {
    using Estimator = itk::PointCloudNormalEstimationFilter<PointSet, PointSet>;
    auto pca = Estimator::New();
    pca->SetInput(cloud);
    pca->SetUseInputNormals(false);
    // Default: the filter's k = 16 nearest neighbours (measured best on noisy
    // clouds; a radius of 2 x the nearest-neighbour spacing leaves too few
    // points once noise shrinks that spacing: Documentation/Method.md,
    // "Robust normals"). An explicit normal smoothing R uses the radius R.
    if (p.normalSmoothing > 0.0)
    {
      pca->SetNeighborhoodRadius(p.normalSmoothing);
    }
    steps.Watch(pca, "PCA normals");
    pca->Update();
    in.points = pca->GetOutput();
    // A grid finer than the surface's noise resolves the noise, not the
    // tube: the PCA normals of a densely sampled noisy cloud scatter over
    // several voxels and the confident voxels fragment (a one-sided branching
    // tube with 0.2 mm noise sampled every 0.15 mm: 17 components at its
    // 0.12 mm spacing, one at 0.4 mm). So the default step is at least four
    // median plane residuals (k = 16 neighbours absorb part of the noise:
    // 0.2 mm of noise gave a residual of 0.115 mm), but no coarser than
    // r_max / 6: on a sparse cloud the residual measures the tube's
    // curvature across the neighbourhood, not noise, and a coarser grid lost
    // accuracy there (F1 0.87 -> 0.79 at 0.4 mm spacing).
    in.gridStep = std::max(in.gridStep, std::min(4.0 * pca->GetMedianPlaneResidual(), p.rmax / 6.0));
    in.oriented = false; // the sign of a PCA normal is arbitrary
    if (p.orientation != NormalOrientation::Auto)
    {
      in.notes.push_back("normals estimated by PCA have no sign: orientation chosen automatically");
    }
    if (pca->GetNumberOfSkippedPoints() > 0)
    {
      in.notes.push_back("skipped " + std::to_string(pca->GetNumberOfSkippedPoints()) +
                         " points with too few neighbours for a normal");
    }
  }
  return in;
}

OrientedInput
VolumeToPoints(const PipelineInput & input, const PipelineParameters & p, PipelineSteps & steps)
{
  OrientedInput in;
  in.notes = input.notes;
  using Segmentation = itk::SegmentationToOrientedPointsFilter<VolumeImageType, PointSet>;
  auto boundary = Segmentation::New();
  boundary->SetInput(input.volume);
  if (!std::isnan(p.threshold))
  {
    boundary->SetForegroundMode(Segmentation::ForegroundModeEnum::Threshold);
    boundary->SetThreshold(p.threshold);
    boundary->SetInsideIsBelow(p.insideBelow);
  }
  else if (!std::isnan(p.label))
  {
    boundary->SetForegroundMode(Segmentation::ForegroundModeEnum::Label);
    boundary->SetLabel(static_cast<float>(p.label));
  }
  if (p.sigma > 0.0)
  {
    boundary->SetSigma(p.sigma);
  }
  steps.Watch(boundary, "boundary normals");
  boundary->Update();
  in.points = boundary->GetOutput();
  in.oriented = true;

  // The graph joins its components along the mask, and the automatic r_max
  // measures it.
  in.mask = MakeForegroundMask(input.volume, MakeForegroundRule(p), input.name);
  if (!(p.rmax > 0.0))
  {
    steps.Begin("estimate r_max");
    in.automaticRadius = EstimateMaximumRadius(in.mask);
    steps.End();
  }
  return in;
}
} // namespace tubevote
