/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphSurfaceCenteringFilter_h
#define itkCenterlineGraphSurfaceCenteringFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"
#include "itkOrientedPointSet.h"

namespace itk
{
/** \class CenterlineGraphSurfaceCenteringFilter
 * \brief Moves each branch vertex whose cross-section the surface closes
 * all around to the centre of the largest circle inscribed in that
 * cross-section: the maximum-inscribed-sphere axis of VMTK, for surfaces
 * that bound no inside.
 *
 * The vote puts a vertex where the rays of its confident voxels converge;
 * on a lumen that is not round (a flattened or bulging vessel, the region
 * before a fork) that is the centroid of the rays' meeting points, up to
 * 0.7 r from the centre of the largest inscribed circle. A closed surface
 * gets its mask steps (CenterlineGraphForegroundCenteringFilter); an open
 * one (open ends, holes) has no inside, but where the surface surrounds a
 * vertex its cross-section is known. For each vertex v of degree 1 or 2:
 *  1. its tangent t: from the previous to the next neighbour (degree 2), or
 *     from its neighbour to v (degree 1);
 *  2. its cross-section: the surface points (the oriented points, e.g.
 *     face centroids) within SearchRadiusFactor x r of v and within
 *     max(SlabFactor x r, GridStep) of the plane through v normal to t,
 *     projected onto that plane; of these, per 5-degree bin around v, the
 *     one nearest to v (the wall a circle about v meets first);
 *  3. when at least MinimumNumberOfPoints of them surround v (each of the 12
 *     sectors of 30 degrees around v holds one: a one-sided scan or a
 *     junction's open side does not), v moves within the plane to the
 *     point farthest from all of them (a pattern search from v, steps from
 *     r / 4 down to r / 100; the clearance is the third smallest distance,
 *     so that one or two inward bumps of a noisy scan do not move the
 *     circle), if that is between MinimumDisplacementFactor x r and
 *     MaximumDisplacementFactor x r away; otherwise v stays;
 *  4. SmoothingIterations Jacobi sweeps average each move with its moved
 *     neighbours' (the axis is smooth; single circles follow the scan's
 *     bumps).
 * Junctions, isolated vertices and radii stay. Every vertex is moved from
 * the input's positions, in parallel (MultiThreaderBase::ParallelizeArray),
 * so the result does not depend on the number of threads. The points are
 * found through a uniform grid of slab-thick cells whose cells off the slab
 * are skipped (O(n) to build; 9 % of the CPU of a 100k-face run less than
 * the k-d tree ball searches it replaced, the same graph).
 *
 * On the cerebral tree against VMTK (open, 0.28 mm grid): precision 0.957
 * -> 0.975, recall 0.958 -> 0.974 (Validation.md).
 *
 * Defaults: GridStep 0 (required, mm); SearchRadiusFactor 2; SlabFactor
 * 0.3; MinimumNumberOfPoints 8; MinimumDisplacementFactor 0.1;
 * MaximumDisplacementFactor 1; SmoothingIterations 2.
 *
 * \sa CenterlineGraphForegroundCenteringFilter, CenterlineGraphRayRefinementFilter
 * \ingroup TubeVoteGraph
 */
template <typename TPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT CenterlineGraphSurfaceCenteringFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphSurfaceCenteringFilter);

  using Self = CenterlineGraphSurfaceCenteringFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphSurfaceCenteringFilter, CenterlineGraphToCenterlineGraphFilter);

  using PointSetType = TPointSet;
  using GraphType = CenterlineGraph;

  /** The surface points (required; their positions only). */
  void
  SetPointSet(const PointSetType * points)
  {
    this->SetNthInput(1, const_cast<PointSetType *>(points));
  }
  const PointSetType *
  GetPointSet() const
  {
    return static_cast<const PointSetType *>(this->ProcessObject::GetInput(1));
  }

  /** Voxel size of the vote, mm (required, > 0): the thinnest slab. */
  itkSetMacro(GridStep, double);
  itkGetConstMacro(GridStep, double);
  /** Surface points within this many radii of v are searched. Default 2. */
  itkSetMacro(SearchRadiusFactor, double);
  itkGetConstMacro(SearchRadiusFactor, double);
  /** Half-thickness of the cross-section, in radii (at least GridStep).
   * Default 0.3. */
  itkSetMacro(SlabFactor, double);
  itkGetConstMacro(SlabFactor, double);
  /** Fewer points in the cross-section: v stays. Default 8. */
  itkSetMacro(MinimumNumberOfPoints, unsigned int);
  itkGetConstMacro(MinimumNumberOfPoints, unsigned int);
  /** Smaller moves, in radii, are not made: within the noise of the circle
   * on a scanned surface (on the cerebral tree the median move is 0.07 r,
   * the moves that change a match at 0.5 r are 0.25-0.7 r). Default 0.1. */
  itkSetMacro(MinimumDisplacementFactor, double);
  itkGetConstMacro(MinimumDisplacementFactor, double);
  /** Largest move, in radii. Default 1. */
  itkSetMacro(MaximumDisplacementFactor, double);
  itkGetConstMacro(MaximumDisplacementFactor, double);

  /** Jacobi sweeps averaging each move with its moved neighbours'. Default 2. */
  itkSetMacro(SmoothingIterations, unsigned int);
  itkGetConstMacro(SmoothingIterations, unsigned int);

  /** After Update(): vertices moved, and the median move (mm). */
  itkGetConstMacro(NumberOfMovedVertices, SizeValueType);
  itkGetConstMacro(MedianDisplacement, double);

protected:
  CenterlineGraphSurfaceCenteringFilter();
  ~CenterlineGraphSurfaceCenteringFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateData() override;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double        m_GridStep{ 0.0 };
  double        m_SearchRadiusFactor{ 2.0 };
  double        m_SlabFactor{ 0.3 };
  unsigned int  m_MinimumNumberOfPoints{ 8 };
  double        m_MinimumDisplacementFactor{ 0.1 };
  double        m_MaximumDisplacementFactor{ 1.0 };
  unsigned int  m_SmoothingIterations{ 2 };
  SizeValueType m_NumberOfMovedVertices{ 0 };
  double        m_MedianDisplacement{ 0.0 };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkCenterlineGraphSurfaceCenteringFilter.hxx"
#endif

#endif
