/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPipelineSources_h
#define tvPipelineSources_h

#include "tvPipeline.h"
#include "tvPipelineSteps.h"

namespace tubevote
{
/** \brief The input as oriented points (internal to RunPipeline), plus what
 * the later steps need.
 *
 * `mask`: the foreground that the graph is joined along, centred in and
 * extended to (OrientedPointsToCenterlineGraphFilter::SetForegroundMask);
 * set for volumes; for closed meshes, the inside (MeshInsideMask, once the
 * normals are oriented).
 *
 * \ingroup TubeVotePipeline
 */
struct OrientedInput
{
  itk::OrientedPointSet3::Pointer  points;           // normals of any sign unless `oriented`
  bool                             oriented{ false };
  bool                             givenNormals{ false }; // clouds: normals came with the input
  std::vector<itk::IdentifierType> faceIds;          // meshes: the face of each point
  std::vector<itk::IdentifierType> surfacePieces;    // meshes: the face-connected piece of the surface of each point
  std::vector<double>              weights;          // meshes: face areas, for the normal smoothing
  std::vector<itk::IdentifierType> patches;          // meshes: winding patch of each point (--orientation winding)
  std::size_t                      numberOfFaces{ 0 };
  double                           sampleSpacing{ 0.0 }; // meshes: the face sampling in use
  double                           gridStep{ 0.0 };      // the default grid step
  ForegroundMaskImageType::Pointer mask;
  double                           automaticRadius{ 0.0 }; // volumes without r_max
  std::vector<std::string>         notes;
};

/** Face normals (and samples) of a triangle mesh. `budget`: bytes. */
OrientedInput
MeshToPoints(const PipelineInput & input, const PipelineParameters & p, double budget, PipelineSteps & steps);

/** Meshes: the inside of a closed surface as a mask on a grid of step h
 * (TriangleMeshToInsideMaskImageFilter), for the mask steps of the graph;
 * none, with a note in `notes`, when the surface has a border, the mask
 * would need more than `bytesLeft`, or the oriented `points` do not point
 * into it. */
ForegroundMaskImageType::Pointer
MeshInsideMask(const PipelineInput::MeshType & mesh, const itk::OrientedPointSet3 & points, double h,
               double bytesLeft, std::vector<std::string> & notes);

/** A point cloud: its normals (flipped inward unless told), or PCA normals
 * and the noise-aware default grid step. */
OrientedInput
CloudToPoints(const PipelineInput & input, const PipelineParameters & p, PipelineSteps & steps);

/** A volume's foreground box: boundary points with gradient normals, the
 * foreground mask and, without r_max, its estimate. */
OrientedInput
VolumeToPoints(const PipelineInput & input, const PipelineParameters & p, PipelineSteps & steps);
} // namespace tubevote

#endif
