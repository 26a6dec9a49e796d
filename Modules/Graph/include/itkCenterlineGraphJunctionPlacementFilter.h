/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphJunctionPlacementFilter_h
#define itkCenterlineGraphJunctionPlacementFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"
#include "itkImage.h"

namespace itk
{
/** \class CenterlineGraphJunctionPlacementFilter
 * \brief Moves every junction to where the axes of its branches meet, and
 * the vertices between it and the branches' well-placed parts onto those
 * axes.
 *
 * The geodesic extraction puts a junction at the barycentre of the region
 * where the front splits, which lies downstream of the true branching point
 * by about the parent's radius, and the first vertices of a thin daughter
 * inside its parent's lumen at barycentres of mixed regions: the edges there
 * cut the corner. The axes of the branches, a few radii away from the
 * junction, are well placed; they meet at the branching point. For every
 * junction J (degree >= 3) of radius R = the largest radius of J and its
 * neighbours:
 *  1. each branch leaving J is walked to its other node; its *axis* is the
 *     line through the centroid of its vertices at path distance s from J in
 *     [W R, W R + 3 L] (W = AxisWindowStart, L the mean edge length of the
 *     graph), along the direction
 *     from the first to the last of them; at least 2 vertices are needed,
 *     else (a short branch) that branch gives no axis;
 *  2. with at least 2 axes, J moves to the point nearest to them in the
 *     least-squares sense, sum_b |(I - d_b d_b^T)(x - c_b)|^2 + eps |x - J|^2
 *     (eps = 1e-3: two nearly parallel axes leave J where it is along them),
 *     by at most MaximumDisplacementFactor x radius(J);
 *  3. the vertices of each branch at s < W R are moved onto its axis (their
 *     projection on it), by at most as much.
 * MaximumDisplacementFactor defaults to 0.5: on curved vessels (the
 * cerebral mesh of Documentation/Validation.md) the extrapolated axes meet
 * up to a radius away from where a VMTK centerline branches, and moving the
 * whole way lowered its precision from 0.955 to 0.931; half a radius keeps
 * it (0.957). When the branches' vertices were centred on a segmentation
 * (OrientedPointsToCenterlineGraphFilter with a foreground mask), their
 * axes are reliable and 4 is used: on the Murray-tree phantoms (seeds 1
 * and 2, clean and noisy masks) F1 rises from 0.92-0.93 at 1 radius to
 * 0.95-0.97 (small junctions sit up to two radii downstream of the node).
 * Vertices shared by two junctions' windows take the move of the nearer
 * junction. With a foreground mask (SetForegroundMask, optional), a move
 * whose target lies more than one voxel outside the foreground (no
 * foreground voxel among the target's voxel and its 26 neighbours) is not
 * made: nearly parallel
 * axes (two touching tubes joined at their ends) meet far from anything the
 * segmentation holds. Every junction is computed from the input positions, so the
 * order of the junctions does not matter.
 *
 * \sa CenterlineGraphJunctionMergingFilter, CenterlineGraphCleanupFilter
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphJunctionPlacementFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphJunctionPlacementFilter);

  using Self = CenterlineGraphJunctionPlacementFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphJunctionPlacementFilter, CenterlineGraphToCenterlineGraphFilter);

  /** Start of the axis window, in radii R (>= 0). Default 1. */
  itkSetMacro(AxisWindowStart, double);
  itkGetConstMacro(AxisWindowStart, double);

  /** Largest move of a junction, in its radii (>= 0). Default 0.5. */
  itkSetMacro(MaximumDisplacementFactor, double);
  itkGetConstMacro(MaximumDisplacementFactor, double);

  using MaskImageType = Image<unsigned char, 3>;
  /** Optional: the segmentation; no vertex is moved more than one voxel
   * out of its non-zero voxels (physical space). */
  void
  SetForegroundMask(const MaskImageType * mask)
  {
    this->SetNthInput(1, const_cast<MaskImageType *>(mask));
  }
  const MaskImageType *
  GetForegroundMask() const
  {
    return static_cast<const MaskImageType *>(this->ProcessObject::GetInput(1));
  }

  /** After Update(): junctions moved, and their median move (mm). */
  itkGetConstMacro(NumberOfMovedJunctions, std::size_t);
  itkGetConstMacro(MedianJunctionDisplacement, double);

protected:
  CenterlineGraphJunctionPlacementFilter() = default;
  ~CenterlineGraphJunctionPlacementFilter() override = default;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

  void
  VerifyPreconditions() ITKv5_CONST override;

private:
  double      m_AxisWindowStart{ 1.0 };
  double      m_MaximumDisplacementFactor{ 0.5 };
  std::size_t m_NumberOfMovedJunctions{ 0 };
  double      m_MedianJunctionDisplacement{ 0.0 };
};
} // namespace itk

#endif
