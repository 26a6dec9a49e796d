/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkOrientedPointSet_h
#define itkOrientedPointSet_h

#include "itkCovariantVector.h"
#include "itkDefaultStaticMeshTraits.h"
#include "itkPointSet.h"

namespace itk
{
/** \brief An oriented point set: surface samples in physical space whose point
 * data are unit normals pointing *into* the object.
 *
 * This is the input of every TubeVote filter that casts rays
 * (NormalAccumulationImageFilter, AccumulationConfidenceImageFilter). It is an
 * ordinary itk::PointSet, so an itk::Mesh with the same traits (the mesh type
 * derives from PointSet) can be passed directly.
 *
 * \tparam TCoordinate coordinate and normal component type (float by default:
 *         24 bytes per point, the same as ITK's default mesh traits).
 * \tparam VDimension  space dimension (3).
 *
 * Normals are CovariantVector because they transform like gradients; the
 * filters do not require them to be normalised exactly, but they must be
 * finite and non-zero (see each filter's VerifyPreconditions()).
 *
 * \ingroup TubeVoteCore
 */
template <typename TCoordinate = float, unsigned int VDimension = 3>
using OrientedPointSet =
  PointSet<CovariantVector<TCoordinate, VDimension>,
           VDimension,
           DefaultStaticMeshTraits<CovariantVector<TCoordinate, VDimension>, VDimension, VDimension, TCoordinate, TCoordinate>>;

/** The default 3D oriented point set, float coordinates. */
using OrientedPointSet3 = OrientedPointSet<float, 3>;

} // namespace itk

#endif
