/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphSpurPruningFilter_h
#define itkCenterlineGraphSpurPruningFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"

namespace itk
{
/** \class CenterlineGraphSpurPruningFilter
 * \brief Removes short terminal branches (spurs) of a CenterlineGraph.
 *
 * A terminal branch runs from an endpoint (degree 1) to a junction (degree
 * >= 3). It is a spur when its length is shorter than SpurLengthFactor times
 * its junction's radius (the widest radius along it instead, if that is
 * WideningFactor times the junction's or more), or than MinimumSpurLength. The spur's vertices are removed, except
 * the junction. At one junction the spurs go shortest first (ties: lower branch
 * index in CenterlineGraph::GetBranches() order), and never below degree 2, so a
 * component always keeps at least one branch (a junction with only short arms
 * keeps its two longest as one chain). A branch from endpoint to endpoint (an
 * isolated tube) is never a spur. After a pass the former junctions may have
 * degree 2, which joins chains and may expose new spurs, so passes repeat until
 * nothing changes or MaximumNumberOfIterations is reached.
 *
 * The default factor 2.0 follows METHOD.md ("prune spurs shorter than about the
 * local radius"): a spurious spur made by surface noise reaches from the axis
 * to at most the wall, about one radius, and the junction vertex itself may sit
 * up to about one more radius off (it is a barycentre of a geodesic slab). A
 * real side branch has to leave the parent tube and then go on, so it is longer.
 * A vessel does not widen towards its end; a terminal branch that does reaches
 * into a cavity (the inside of a tight bend, where the rays of both of its
 * arms meet), so its reach is measured against its widest radius. The
 * widening must be clear (half as wide again by default) for a radius that
 * merely wobbles along a short arm not to count.
 * A junction with radius 0 (unknown) prunes nothing.
 *
 * \sa CenterlineGraphJunctionMergingFilter, CenterlineGraph::GetBranches
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphSpurPruningFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphSpurPruningFilter);

  using Self = CenterlineGraphSpurPruningFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphSpurPruningFilter, CenterlineGraphToCenterlineGraphFilter);

  /** A terminal branch shorter than this factor times its junction's radius
   * (or its widest, see WideningFactor) is removed (dimensionless, >= 0). Default: 2.0. */
  itkSetMacro(SpurLengthFactor, double);
  itkGetConstMacro(SpurLengthFactor, double);

  /** A terminal branch whose widest radius is at least this many times its
   * junction's is measured against its widest radius (dimensionless, >= 1).
   * Default: 1.5. */
  itkSetMacro(WideningFactor, double);
  itkGetConstMacro(WideningFactor, double);

  /** A terminal branch shorter than this is removed whatever the junction's
   * radius (mm, >= 0): a floor in voxels, where radii of a voxel or less make
   * the factor's limit finer than the grid. Default: 0. */
  itkSetMacro(MinimumSpurLength, double);
  itkGetConstMacro(MinimumSpurLength, double);

  /** Maximum number of prune passes (>= 1). Default: 10. */
  itkSetMacro(MaximumNumberOfIterations, unsigned int);
  itkGetConstMacro(MaximumNumberOfIterations, unsigned int);

  /** Number of branches removed by the last Update(). */
  itkGetConstMacro(NumberOfPrunedBranches, std::size_t);

  /** Number of passes that removed something in the last Update(). */
  itkGetConstMacro(NumberOfIterations, unsigned int);

protected:
  CenterlineGraphSpurPruningFilter() = default;
  ~CenterlineGraphSpurPruningFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  /** One pass; returns the number of branches removed. */
  std::size_t
  PruneOnce(GraphType * graph) const;

  double       m_SpurLengthFactor{ 2.0 };
  double       m_WideningFactor{ 1.5 };
  double       m_MinimumSpurLength{ 0.0 };
  unsigned int m_MaximumNumberOfIterations{ 10 };
  std::size_t  m_NumberOfPrunedBranches{ 0 };
  unsigned int m_NumberOfIterations{ 0 };
};
} // namespace itk

#endif
