/*=========================================================================
 *  TubeVote command line: the branch label map (`tubevote centerline
 *  --labelmap-out FILE`) and the foreground rule of the options (the rule
 *  itself: tvForegroundRule.h, Modules/Pipeline).
 *=========================================================================*/
#ifndef tvBranchLabelMap_h
#define tvBranchLabelMap_h

#include "itkCenterlineGraph.h"
#include "tvForegroundRule.h"
#include "itkImage.h"
#include "itkImageScanlineConstIterator.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <limits>
#include <mutex>

#include <cstdint>

namespace tubevote
{
struct CenterlineOptions;
/** The rule of --label / --threshold / --inside (--label must be a number). */
ForegroundRule
ForegroundRuleFromOptions(const CenterlineOptions & options);

using BranchLabelImageType = itk::Image<uint16_t, 3>;
/** \brief The branch label map: an image on the volume's grid (same size,
 * spacing, origin, direction) where each foreground voxel holds 1 + the id of
 * the branch it belongs to (ids in CenterlineGraph::GetBranches() order, as in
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
 * \param unlabelled when given, receives the number of foreground voxels left 0.
 * Throws std::length_error over 65535 branches. */
BranchLabelImageType::Pointer
MakeBranchLabelMap(const VolumeImageType *      volume,
                   const ForegroundRule &       rule,
                   const itk::CenterlineGraph & graph,
                   double                       reachFactor = 2.0,
                   std::size_t *                unlabelled = nullptr);
} // namespace tubevote

#endif
