/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvBranchLabelMap_h
#define tvBranchLabelMap_h

#include "itkCenterlineGraph.h"
#include "tvForegroundRule.h"

#include <cstddef>
#include <cstdint>

namespace tubevote
{
using BranchLabelImageType = itk::Image<uint16_t, 3>;

/** \brief The branch label map of a run on a segmented volume (the CLI's
 * `--labelmap-out`): an image on the volume's grid (same size, spacing,
 * origin, direction) where each foreground voxel holds 1 + the id of the
 * branch it belongs to (ids in CenterlineGraph::GetBranches() order, as in
 * centerline.json "branches"), and 0 elsewhere.
 *
 * "Belongs to": each branch is its polyline of graph vertices, a chain of
 * segments whose radius goes linearly from one vertex radius to the next. A
 * voxel centre p goes to the segment minimising d(p) - r(t), its distance to
 * the segment minus the interpolated radius there (its distance to that
 * segment's canal surface, so at a junction a voxel of a thick trunk stays
 * with the trunk), among the segments with d(p) <= reachFactor x r(t) + one
 * voxel diagonal. Foreground voxels out of reach of every branch (e.g. parts
 * the graph missed) stay 0. Work: every segment visits the voxels of its
 * reach box only.
 *
 * A function of the Pipeline module rather than an ITK filter of the Graph
 * module: the foreground is the volume as read under the run's
 * ForegroundRule (a label map or a level set, not a mask), so it sits next
 * to that rule, and it needs no mask image of its own.
 *
 * - volume: the segmented volume (or its ForegroundBox crop);
 * - rule: which voxels of it are the foreground;
 * - graph: the run's centerline graph, in physical space;
 * - reachFactor: how many radii from a branch a voxel may lie (default 2);
 * - unlabelled: when given, receives the number of foreground voxels left 0.
 * Throws std::length_error over 65534 branches.
 *
 * \sa ForegroundRule, itk::CenterlineGraph::GetBranches
 * \ingroup TubeVotePipeline */
BranchLabelImageType::Pointer
MakeBranchLabelMap(const VolumeImageType *      volume,
                   const ForegroundRule &       rule,
                   const itk::CenterlineGraph & graph,
                   double                       reachFactor = 2.0,
                   std::size_t *                unlabelled = nullptr);
} // namespace tubevote

#endif
