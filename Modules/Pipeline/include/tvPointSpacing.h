/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPointSpacing_h
#define tvPointSpacing_h

#include "itkOrientedPointSet.h"

namespace tubevote
{
/** \brief Mean distance of each point to its nearest distinct neighbour, mm
 * (nanoflann k-d tree, k = 2): the default grid step of a point cloud.
 *
 * Points whose nearest neighbour coincides with them are not counted.
 * Throws InputError when no two points are distinct.
 *
 * \sa RunPipeline
 * \ingroup TubeVotePipeline
 */
double
MeanNearestNeighbourDistance(const itk::OrientedPointSet3 * points);
} // namespace tubevote

#endif
