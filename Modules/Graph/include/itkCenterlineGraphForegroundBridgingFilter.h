/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphForegroundBridgingFilter_h
#define itkCenterlineGraphForegroundBridgingFilter_h

#include "itkCenterlineGraphMaskFilter.h"
#include "itkImage.h"

namespace itk
{
/** \class CenterlineGraphForegroundBridgingFilter
 * \brief Joins the components of a CenterlineGraph that the foreground of a
 * mask connects, along geodesic paths inside the mask.
 *
 * The vote finds the axis of thin branches, but a branch about one voxel
 * wide often loses its confident voxels where it leaves a thick parent (the
 * parent's rays dominate there), so it comes out as a fragment a few voxels
 * from its parent: a gap that a straight bridge along the tube (the
 * Euclidean CenterlineGraphGapBridgingFilter) may not span, and one it cannot
 * tell from a gap through the background. Here the mask decides: two
 * components are joined only through foreground voxels.
 *
 * Rounds of Boruvka's minimum spanning forest over the components:
 *  1. every group of components already joined, except the one with the
 *     most vertices, runs a Dijkstra search over the foreground voxels
 *     (26-connected, step cost the physical step length) from the voxels of
 *     its vertices and of points every half voxel along its edges;
 *  2. the search ends at the first voxel x, in order of geodesic distance d,
 *     that lies in the lumen of a vertex u of another group:
 *     |x - u| <= max(radius(u), h), h the largest spacing. The bridge is the
 *     geodesic path back to the group's own vertex a nearest its seed, then
 *     the straight segment x -> u inside u's lumen; its length is d + |x - u|.
 *     No bridge when d would exceed MaximumGapLength;
 *  3. the bridges are accepted shortest first (ties: lower vertex ids), one
 *     per pair of groups that are still apart (disjoint sets), so a contact
 *     between two trees gets at most one bridge and no cycle is made;
 *  4. repeat until a round accepts nothing.
 * A bridge adds a chain of vertices a -> path voxels (one vertex per voxel
 * step of at least h, the path's voxel centres) -> u, with radius(a), zero
 * accumulation and confidence, and a's label. Nothing else moves; the
 * clean-up's smoothing and spur pruning then treat the bridge like any branch
 * (a noise fragment at the wall of a thick vessel becomes a short spur and is
 * pruned).
 *
 * The searches run in parallel (one per group, MultiThreaderBase::
 * ParallelizeArray) and are accepted in a fixed order, so the result does not
 * depend on the number of threads. Each search allocates 5 bytes per voxel of
 * its box: the group's vertices' bounding box grown by MaximumGapLength plus
 * the largest radius, clipped to the mask.
 *
 * Defaults: MaximumGapLength 0, meaning 20 h (the geodesic length, inside the
 * foreground, of the gap between a fragment and the lumen of the nearest
 * other component). The mask is required; its nonzero voxels are foreground;
 * vertices are mapped to voxels with the mask's origin, spacing and direction.
 * A vertex outside the mask's foreground seeds from its nearest foreground
 * voxel among its 26 neighbours, or not at all.
 *
 * \sa CenterlineGraphGapBridgingFilter, CenterlineGraphCleanupFilter
 * \ingroup TubeVoteGraph
 */
template <typename TMaskImage = Image<unsigned char, 3>>
class ITK_TEMPLATE_EXPORT CenterlineGraphForegroundBridgingFilter : public CenterlineGraphMaskFilter<TMaskImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphForegroundBridgingFilter);

  using Self = CenterlineGraphForegroundBridgingFilter;
  using Superclass = CenterlineGraphMaskFilter<TMaskImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphForegroundBridgingFilter, CenterlineGraphMaskFilter);

  using MaskImageType = TMaskImage;


  /** Longest geodesic gap bridged, mm (>= 0). Default 0: 20 times the
   * largest spacing of the mask. */
  itkSetMacro(MaximumGapLength, double);
  itkGetConstMacro(MaximumGapLength, double);

  /** The gap length in use (mm), after the default is resolved. */
  double
  GetEffectiveMaximumGapLength() const;

  /** After Update(): bridges added, and vertices added along them. */
  itkGetConstMacro(NumberOfBridges, std::size_t);
  itkGetConstMacro(NumberOfBridgeVertices, std::size_t);

protected:
  CenterlineGraphForegroundBridgingFilter();
  ~CenterlineGraphForegroundBridgingFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double m_MaximumGapLength{ 0.0 };

  std::size_t m_NumberOfBridges{ 0 };
  std::size_t m_NumberOfBridgeVertices{ 0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphForegroundBridgingFilter.hxx"
#endif

#endif
