/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphBranchRecoveryFilter_h
#define itkCenterlineGraphBranchRecoveryFilter_h

#include "itkCenterlineGraphMaskFilter.h"
#include "itkImage.h"
#include "itkOrientedPointSet.h"

namespace itk
{
/** \class CenterlineGraphBranchRecoveryFilter
 * \brief Adds the branches of a mask that the graph does not reach: the
 * surface left uncovered by the graph's tubes is traced back to the graph
 * through the foreground.
 *
 * On a vessel tree the vote gives too few confident voxels on the thinnest
 * terminal branches (radius about one voxel) where they leave their parent:
 * a twig of 8 voxels may keep only one or two voxels of confidence >= 0.5,
 * too few for the geodesic graph, so the branch and its junction are
 * missing (Documentation/Validation.md, vessel trees). The surface points
 * (the vote's input: boundary voxels of a mask, face centroids of a mesh)
 * show where they are:
 *  1. a surface point p is covered when its nearest graph vertex v is within
 *     CoverageFactor * r(v) + h of it (h the mask's largest spacing, r(v) =
 *     max(radius(v), h): the radii of extended tips shrink to their cap);
 *  2. the uncovered points are grouped (points within 2 h of each other);
 *  3. a group's reach is the largest distance of its points beyond the
 *     radius of their nearest vertex, |p - v| - r(v); a group is a
 *     missing branch when its reach is at least MinimumReach voxels and at
 *     least the radius of the vertex nearest to its farthest point (as a
 *     side branch must leave its parent's tube before it is a branch, the
 *     rule of the spur pruning); boundary noise and the crotches of
 *     junctions reach a voxel or two;
 *  4. from the group's farthest point, a Dijkstra search over the foreground
 *     (ForegroundVoxelSearch) runs to the first voxel in the lumen of a graph
 *     vertex u (|x - u| <= max(radius(u), h)), within 3 (reach + radius) + 4 h
 *     of path length; the path's voxel centres become a new branch joined to
 *     u, with u's label and the group's half-width as radius (the median
 *     distance of its points to the path, at least h / 2), unless u is a
 *     free end (beyond a free end, the tip extension decides) or the branch
 *     is shorter than MinimumReach voxels or MinimumLengthFactor * radius(u)
 *     (it would be a spur: the ends of tubes, whose caps stay uncovered
 *     beside the last vertex, give such forks).
 * The new branches cover part of the uncovered points; up to
 * MaximumNumberOfRounds rounds repeat 1-4 with them (a group may hold
 * several twigs). Run it after the tip extension and before the centering
 * (CenterlineGraphForegroundCenteringFilter puts the new voxel paths on
 * their cross-section's centroid, CenterlineGraphJunctionPlacementFilter
 * places the new junctions).
 *
 * Defaults: CoverageFactor 1.25, MinimumReach 3 voxels, MinimumLengthFactor 2
 * (the spur pruning's factor), MaximumNumberOfRounds 3. The groups of a round are traced in parallel
 * (MultiThreaderBase::ParallelizeArray) and added in the order of their
 * lowest point id, so the result does not depend on the number of threads.
 *
 * \sa CenterlineGraphEndpointExtensionFilter, ForegroundVoxelSearch
 * \ingroup TubeVoteGraph
 */
template <typename TMaskImage = Image<unsigned char, 3>, typename TPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT CenterlineGraphBranchRecoveryFilter : public CenterlineGraphMaskFilter<TMaskImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphBranchRecoveryFilter);

  using Self = CenterlineGraphBranchRecoveryFilter;
  using Superclass = CenterlineGraphMaskFilter<TMaskImage>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphBranchRecoveryFilter, CenterlineGraphMaskFilter);

  using MaskImageType = TMaskImage;
  using PointSetType = TPointSet;


  /** The surface points (only their positions are used). Required. */
  void
  SetSurfacePoints(const PointSetType * points)
  {
    this->SetNthInput(2, const_cast<PointSetType *>(points));
  }
  const PointSetType *
  GetSurfacePoints() const
  {
    return static_cast<const PointSetType *>(this->ProcessObject::GetInput(2));
  }

  /** Coverage of a vertex, in its radii (> 0; plus one voxel). Default 1.25. */
  itkSetMacro(CoverageFactor, double);
  itkGetConstMacro(CoverageFactor, double);

  /** Shortest reach of a missing branch beyond its parent's wall, voxels
   * (> 0). Default 3. */
  itkSetMacro(MinimumReach, double);
  itkGetConstMacro(MinimumReach, double);

  /** Shortest new branch, in radii of the vertex it joins (>= 0). Default 2. */
  itkSetMacro(MinimumLengthFactor, double);
  itkGetConstMacro(MinimumLengthFactor, double);

  /** Rounds of coverage and tracing (>= 1). Default 3. */
  itkSetMacro(MaximumNumberOfRounds, unsigned int);
  itkGetConstMacro(MaximumNumberOfRounds, unsigned int);

  /** After Update(): branches added. */
  itkGetConstMacro(NumberOfRecoveredBranches, std::size_t);

protected:
  CenterlineGraphBranchRecoveryFilter();
  ~CenterlineGraphBranchRecoveryFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double       m_CoverageFactor{ 1.25 };
  double       m_MinimumReach{ 3.0 };
  double       m_MinimumLengthFactor{ 2.0 };
  unsigned int m_MaximumNumberOfRounds{ 3 };

  std::size_t m_NumberOfRecoveredBranches{ 0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphBranchRecoveryFilter.hxx"
#endif

#endif
