/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvVoxelize_h
#define tvVoxelize_h

#include "itkImage.h"
#include "tvTubeTree.h"

#include <cmath>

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

/** The rotation by ax, then ay, then az radians about x, y and z
 * (Rz Ry Rx): an image direction for rotated-grid phantoms. */
inline itk::Matrix<double, 3, 3>
MakeRotation(double ax, double ay, double az)
{
  itk::Matrix<double, 3, 3> rx, ry, rz;
  rx.SetIdentity();
  ry.SetIdentity();
  rz.SetIdentity();
  rx(1, 1) = std::cos(ax), rx(1, 2) = -std::sin(ax), rx(2, 1) = std::sin(ax), rx(2, 2) = std::cos(ax);
  ry(0, 0) = std::cos(ay), ry(0, 2) = std::sin(ay), ry(2, 0) = -std::sin(ay), ry(2, 2) = std::cos(ay);
  rz(0, 0) = std::cos(az), rz(0, 1) = -std::sin(az), rz(1, 0) = std::sin(az), rz(1, 1) = std::cos(az);
  return rz * ry * rx;
}

/** Number of voxels equal to 1, times the voxel volume (mm^3). */
double
MaskVolume(const MaskImageType * mask);

} // namespace testing
} // namespace tubevote

#endif
