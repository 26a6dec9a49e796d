/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvPipelineSources.h"

#include "itkDisjointSets.h"
#include "itkMeshToOrientedPointsFilter.h"
#include "itkPointCloudNormalEstimationFilter.h"
#include "itkSegmentationToOrientedPointsFilter.h"
#include "itkTriangleMeshToInsideMaskImageFilter.h"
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

/** The face-connected piece of the surface (faces sharing a vertex, in the
 * order of their smallest point id) of each point's face. */
std::vector<itk::IdentifierType>
SurfacePieces(const PipelineInput::MeshType & mesh, const std::vector<itk::IdentifierType> & faceIds)
{
  const auto *                                       cells = mesh.GetCells();
  itk::TubeVoteDetail::DisjointSets<itk::IdentifierType> pieces(mesh.GetNumberOfPoints());
  for (auto it = cells->Begin(); it != cells->End(); ++it)
  {
    const auto * cell = it.Value();
    for (auto id = cell->PointIdsBegin(); id != cell->PointIdsEnd(); ++id)
    {
      if (id != cell->PointIdsBegin())
        pieces.Union(*cell->PointIdsBegin(), *id);
    }
  }
  std::vector<itk::IdentifierType> labels(faceIds.size());
  for (std::size_t i = 0; i < faceIds.size(); ++i)
    labels[i] = pieces.Find(*cells->ElementAt(faceIds[i])->PointIdsBegin());
  return labels;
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
  in.surfacePieces = SurfacePieces(*input.mesh, in.faceIds);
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
  return in;
}

/** Meshes: the inside of a closed surface as a mask on a grid of step h,
 * for the mask steps of the graph (bridging, tip extension, centering).
 * None (with a note saying why) when the surface has a border (an open end
 * or a hole gives no reliable inside), when the mask would not fit in the
 * memory left, or when the oriented normals do not point into it (the
 * surface is, e.g., the inner wall of a pipe). */
ForegroundMaskImageType::Pointer
MeshInsideMask(const PipelineInput::MeshType & mesh, const itk::OrientedPointSet3 & points, double h, double bytesLeft,
               std::vector<std::string> & notes)
{
  using Filter = itk::TriangleMeshToInsideMaskImageFilter<PipelineInput::MeshType, ForegroundMaskImageType>;
  if (!Filter::IsClosed(&mesh))
    return nullptr;
  auto inside = Filter::New();
  inside->SetInput(&mesh);
  inside->SetSpacing(h);
  const auto   size = inside->ComputeOutputSize();
  const double voxels = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  if (!(voxels <= bytesLeft))
  {
    notes.push_back("closed surface: its inside mask (" + std::to_string(static_cast<long long>(voxels / 1e6)) +
                    " MB) exceeds the memory budget left, so the mask steps are skipped");
    return nullptr;
  }
  inside->Update();
  auto mask = inside->GetOutput();
  // The inward normals must point into the inside: sample one grid step in.
  std::size_t agree = 0, total = 0;
  for (auto it = points.GetPoints()->Begin(); it != points.GetPoints()->End(); ++it)
  {
    const auto &          n = points.GetPointData()->ElementAt(it.Index());
    itk::Point<double, 3> q;
    for (int k = 0; k < 3; ++k)
      q[k] = static_cast<double>(it.Value()[k]) + h * static_cast<double>(n[k]);
    itk::Index<3> idx;
    if (mask->TransformPhysicalPointToIndex(q, idx))
      agree += mask->GetPixel(idx) != 0;
    ++total;
  }
  if (inside->GetNumberOfOddRows() > 0 || 4 * agree < 3 * total)
  {
    notes.push_back("closed surface, but its inside does not match the inward normals (" +
                    std::to_string(total > 0 ? (100 * agree) / total : 0) + " % agree): the mask steps are skipped");
    return nullptr;
  }
  const auto s = mask->GetLargestPossibleRegion().GetSize();
  notes.push_back("closed surface: its inside (" + std::to_string(s[0]) + " x " + std::to_string(s[1]) + " x " +
                  std::to_string(s[2]) + " voxels) guides the bridging, tip extension and centering");
  return mask;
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

/** The points of a boundary filter, its sigma from the parameters. */
template <typename TFilter>
PointSet::Pointer
RunBoundaryFilter(TFilter * boundary, const PipelineParameters & p, PipelineSteps & steps)
{
  if (p.sigma > 0.0)
  {
    boundary->SetSigma(p.sigma);
  }
  steps.Watch(boundary, "boundary normals");
  boundary->Update();
  return boundary->GetOutput();
}

OrientedInput
VolumeToPoints(const PipelineInput & input, const PipelineParameters & p, PipelineSteps & steps)
{
  OrientedInput in;
  in.notes = input.notes;
  in.oriented = true;
  if (input.mask)
  {
    // The foreground is already the mask's (MakeMaskVolumeInput): its
    // non-zero voxels, and the same mask for the graph and r_max.
    auto boundary = itk::SegmentationToOrientedPointsFilter<ForegroundMaskImageType, PointSet>::New();
    boundary->SetInput(input.mask);
    in.points = RunBoundaryFilter(boundary.GetPointer(), p, steps);
    in.mask = input.mask;
  }
  else
  {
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
    in.points = RunBoundaryFilter(boundary.GetPointer(), p, steps);
    // The graph joins its components along the mask, and the automatic
    // r_max measures it.
    in.mask = MakeForegroundMask(input.volume.GetPointer(), MakeForegroundRule(p), input.name);
  }
  if (!(p.rmax > 0.0))
  {
    steps.Begin("estimate r_max");
    in.automaticRadius = EstimateMaximumRadius(in.mask);
    steps.End();
  }
  return in;
}
} // namespace tubevote
