/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvVoxelize_h
#define tvVoxelize_h

#include "itkImage.h"
#include "tvTubeTree.h"

namespace tubevote
{
namespace testing
{
using MaskImageType = itk::Image<unsigned char, 3>;

/** Options of Voxelize. */
struct VoxelizeOptions
{
  /** Voxel spacing per image axis (mm). Default 0.25 mm isotropic. */
  itk::Vector<double, 3> Spacing{ 0.25 };
  /** Image direction (columns: the image axes in physical space). Default
   * identity. Must be orthonormal unless the geometry is explicit. */
  itk::Matrix<double, 3, 3> Direction{ itk::Matrix<double, 3, 3>::GetIdentity() };
  /** Empty space kept around the object on every side (mm), when the
   * geometry is automatic. Default 2 mm. */
  double Margin{ 2.0 };
  /** Use Origin and Size below instead of fitting the object. Default off. */
  bool              ExplicitGeometry{ false };
  itk::Point<double, 3> Origin{ 0.0 };
  itk::Size<3>      Size{ { 0, 0, 0 } };
};

/** \brief A binary mask of a TubeTree: 1 where the voxel centre (physical
 * point, honouring spacing, origin and direction) lies in the closed union of
 * balls, 0 elsewhere.
 *
 * Automatic geometry: the extent of the object along each image axis plus
 * Margin on both sides; the origin is the centre of the first voxel and the
 * size is rounded up. Each segment fills only the voxels of its own bounding
 * box (in index space), so the cost is about (object volume x segments per
 * voxel), not (image x segments).
 *
 * Throws std::invalid_argument on an empty tree, a non-positive spacing, a
 * negative margin, a non-orthonormal direction (automatic geometry), a
 * singular direction or a zero size (explicit geometry).
 */
MaskImageType::Pointer
Voxelize(const TubeTree & tree, const VoxelizeOptions & options = VoxelizeOptions());

/** Convenience: automatic geometry with the given spacing, direction and margin. */
MaskImageType::Pointer
Voxelize(const TubeTree &                  tree,
         const itk::Vector<double, 3> &    spacing,
         const itk::Matrix<double, 3, 3> & direction = itk::Matrix<double, 3, 3>::GetIdentity(),
         double                            margin = 2.0);

/** Number of voxels equal to 1, times the voxel volume (mm^3). */
double
MaskVolume(const MaskImageType * mask);

} // namespace testing
} // namespace tubevote

#endif
