/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvMaximumRadiusEstimate_h
#define tvMaximumRadiusEstimate_h

#include "itkImage.h"

#include <cstdint>

namespace tubevote
{
/** \brief The automatic r_max of a segmented volume: 1.2 x (the radius of
 * the largest ball inscribed in the foreground + one voxel), mm.
 *
 * The radius is the largest distance (physical spacing) from a foreground
 * voxel of `mask` to the nearest contour voxel (foreground with background
 * among its 26 neighbours, outside the buffer counting as background): the
 * largest value of the signed Maurer distance map, as before, without the
 * map of the box. A k-d tree over the contour voxels and a branch and bound
 * over 8^3 tiles: a tile is measured voxel by voxel only while the distance
 * at its centre plus its half diagonal exceeds the largest distance found,
 * so the work follows the boundary and the thickest tube, not the box (the
 * 480 x 424 x 548 tree mask: 14.7 s -> 0.2 s, Performance.md). That distance
 * is to the centres of the
 * boundary voxels, on average half a voxel inside the surface, and the
 * deepest voxel centre is up to half a voxel off the axis: one voxel (the
 * largest spacing) is added, else r_max falls a voxel short and, on coarse
 * grids, the rays stop before the axis. The result does not depend on the
 * number of threads.
 *
 * \sa MakeForegroundMask, RunPipeline
 * \ingroup TubeVotePipeline
 */
double
EstimateMaximumRadius(const itk::Image<uint8_t, 3> * mask);
} // namespace tubevote

#endif
