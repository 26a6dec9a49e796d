/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvMaskTools_h
#define tvMaskTools_h

#include "tvTriangleMesh.h"
#include "tvVoxelize.h"

#include <cstddef>
#include <cstdint>

namespace tubevote
{
namespace testing
{
/** What AddBoundaryNoise changed. The boundary layer is the inner layer
 * (foreground voxels with a background face neighbour) plus the outer layer
 * (background voxels with a foreground face neighbour). */
struct BoundaryNoiseStatistics
{
  std::size_t InnerLayer{ 0 };  ///< foreground voxels with a background face neighbour
  std::size_t OuterLayer{ 0 };  ///< background voxels with a foreground face neighbour
  std::size_t Removable{ 0 };   ///< inner-layer voxels allowed to flip (see AddBoundaryNoise)
  std::size_t Addable{ 0 };     ///< outer-layer voxels allowed to flip
  std::size_t Removed{ 0 };     ///< in the result (after the repairs)
  std::size_t Added{ 0 };
};

/** \brief Segmentation-like boundary noise: flips voxels of the boundary
 * layer of a binary mask (0 / non-zero) with probability `probability`,
 * keeping its face-connected components.
 *
 * Every voxel of the boundary layer draws one RandomSource(seed) number, in
 * index order, so the result depends only on the mask and the seed. A voxel
 * flips when its draw is below `probability` and:
 * - inner layer (removal): it has a face neighbour in the interior
 *   (foreground, not in the inner layer, never removed), so a tube with no
 *   interior (about one voxel thick) loses nothing;
 * - outer layer (addition): it has a face neighbour that stays foreground,
 *   its foreground face neighbours all belong to one component of the mask,
 *   and no outer-layer face neighbour touches another component, so no
 *   island appears and two components never join (an artery and a vein two
 *   voxels apart stay apart).
 * Then, while a component of the mask has broken into pieces, the removed
 * voxels next to its smaller pieces are put back. So the result has exactly
 * the mask's face-connected components (each a noisy version of one), and
 * the flipped fraction is about `probability` of the Removable + Addable
 * voxels (slightly less after the repairs). p = 0.3 gives a boundary rough
 * by about one voxel. Output values are 0 / 1, with the input's geometry.
 *
 * Throws std::invalid_argument on a null mask or a probability outside
 * [0, 1].
 */
MaskImageType::Pointer
AddBoundaryNoise(const MaskImageType * mask,
                 double                probability,
                 std::uint32_t         seed,
                 BoundaryNoiseStatistics * statistics = nullptr);

/** Number of connected components of the non-zero voxels (ITK's
 * ConnectedComponentImageFilter); face connectivity (6) by default, full
 * connectivity (26) when fullyConnected. Throws on a null mask. */
std::size_t
CountConnectedComponents(const MaskImageType * mask, bool fullyConnected = false);

/** \brief The marching-cubes surface of a binary mask (ITK's
 * BinaryMask3DMeshSource, object value 1), in physical coordinates (the
 * filter honours origin, spacing and direction), wound so that the face
 * normals (v1 - v0) x (v2 - v0) point outward (the whole mesh is flipped if
 * its signed volume is negative, e.g. for a left-handed direction).
 *
 * @pre the mask holds 0 / 1 and no foreground voxel on the image border
 * (Voxelize's margin ensures it); otherwise the surface is open there.
 * Throws std::invalid_argument on a null or empty mask.
 */
TriangleMesh
MakeMarchingCubesMesh(const MaskImageType * mask);

/** Signed volume of a triangle mesh (mm^3): positive for a closed mesh
 * wound outward. */
double
SignedVolume(const TriangleMesh & mesh);

/** Number of undirected edges used by other than exactly two faces (0 for a
 * closed 2-manifold mesh), and, if `consistent` is given, whether every
 * edge shared by two faces is traversed in opposite directions by them. */
std::size_t
CountNonManifoldEdges(const TriangleMesh & mesh, bool * consistent = nullptr);

} // namespace testing
} // namespace tubevote

#endif
