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
 * The radius is the largest value of the signed Maurer distance map of
 * `mask` (foreground 1, physical spacing, one square root of the maximum,
 * a parallel max over the rows). That distance is to the centres of the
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
