/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphForegroundCenteringFilter_h
#define itkCenterlineGraphForegroundCenteringFilter_h

#include "itkCenterlineGraphMaskFilter.h"
#include "itkImage.h"

namespace itk
{
/** \class CenterlineGraphForegroundCenteringFilter
 * \brief Moves the vertices of thin branches to the centroid of the mask's
 * cross-section, finer than the grid.
 *
 * On a branch one to three voxels wide, the confident voxels are the few
 * voxels nearest the axis, and their barycentre sits up to a voxel off it;
 * the cross-section of the segmentation itself, a disc of a dozen or more
 * voxels, has its centroid much closer to the axis. For each vertex v of
 * degree 1 or 2 with radius r <= MaximumRadius (voxels):
 *  1. its tangent t: from the previous to the next neighbour (degree 2), or
 *     from its neighbour to v (degree 1);
 *  2. its cross-section: the foreground voxels x connected to v's voxel
 *     (ForegroundVoxelSearch) inside the slab |(x - v) . t| <= 2 h (h the
 *     largest spacing; a thinner slab holds too few voxels of a thin tube
 *     for its centroid to be finer than the grid: 1/3 voxel off on a
 *     2-voxel tube against 1/5 at 2 h) and within 2 r + 2 h of the line
 *     v + s t;
 *  3. when the cross-section reaches that limit (it is not a closed disc: a
 *     junction, a tube touching another, or a radius estimate far too
 *     small), v stays; otherwise v moves, within the plane normal to t, to
 *     the centroid of the cross-section's voxel centres, by at most
 *     max(r, h).
 * Junctions (degree >= 3) and isolated vertices stay. Every vertex is moved
 * from the input's positions (the order does not matter), in parallel
 * (MultiThreaderBase::ParallelizeArray), so the result does not depend on
 * the number of threads.
 *
 * Defaults: MaximumRadius 5 (in voxels of the largest spacing; thicker
 * branches are left to the vote, whose rays are many there).
 *
 * \sa CenterlineGraphRayRefinementFilter, CenterlineGraphForegroundBridgingFilter
 * \ingroup TubeVoteGraph
 */
template <typename TMaskImage = Image<unsigned char, 3>>
class ITK_TEMPLATE_EXPORT CenterlineGraphForegroundCenteringFilter : public CenterlineGraphMaskFilter<TMaskImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphForegroundCenteringFilter);

  using Self = CenterlineGraphForegroundCenteringFilter;
  using Superclass = CenterlineGraphMaskFilter<TMaskImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphForegroundCenteringFilter, CenterlineGraphMaskFilter);

  using MaskImageType = TMaskImage;


  /** Vertices up to this radius (in voxels of the largest spacing, > 0)
   * are centred. Default 5. */
  itkSetMacro(MaximumRadius, double);
  itkGetConstMacro(MaximumRadius, double);

  /** After Update(): vertices moved, and the median move (mm). */
  itkGetConstMacro(NumberOfMovedVertices, std::size_t);
  itkGetConstMacro(MedianDisplacement, double);

protected:
  CenterlineGraphForegroundCenteringFilter();
  ~CenterlineGraphForegroundCenteringFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double m_MaximumRadius{ 5.0 };

  std::size_t m_NumberOfMovedVertices{ 0 };
  double      m_MedianDisplacement{ 0.0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphForegroundCenteringFilter.hxx"
#endif

#endif
