/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphGapBridgingFilter_h
#define itkCenterlineGraphGapBridgingFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"

namespace itk
{
/** \class CenterlineGraphGapBridgingFilter
 * \brief Joins the fragments of a CenterlineGraph across small gaps, along
 * the direction of the tube.
 *
 * Every endpoint e (degree 1) gets a direction d: the unit vector from the
 * vertex DirectionSampleCount steps back along its branch (or the branch's
 * other end, if nearer) to e. A vertex v of another component is a candidate
 * when |v - e| <= MaximumGapFactor * radius(e) and the angle between d and
 * v - e is at most MaximumAngle. A candidate that is itself an endpoint whose
 * own direction points back at e within MaximumAngle is *mutual* (the two tube
 * ends face each other). Rule: e proposes its closest mutual candidate if it
 * has one, else its closest candidate (ties: lower vertex id). Proposals are
 * accepted shortest first (ties: lower endpoint id, then lower target id); one
 * whose two ends are already in the same component (through an earlier bridge)
 * is dropped, and its endpoint proposes again among the remaining components,
 * until no proposal is left. The edge (e, v) is added; nothing moves.
 *
 * Directions are taken from the input graph. Endpoints with radius 0 or a
 * zero-length direction do not propose. The search uses a uniform grid, so a
 * pass costs O(n + m k) for n vertices, m endpoints and k vertices per search
 * ball. BridgeWithinComponent also lets an endpoint reach vertices of its own
 * component, but only those whose distance along the graph from e is more than
 * twice the search radius (so it closes real loops, not its own neighbours).
 *
 * \sa CenterlineGraphSpurPruningFilter, CenterlineGraphComponentFilter
 * \ingroup TubeVoteGraph
 */
class CenterlineGraphGapBridgingFilter : public CenterlineGraphToCenterlineGraphFilter
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraphGapBridgingFilter);

  using Self = CenterlineGraphGapBridgingFilter;
  using Superclass = CenterlineGraphToCenterlineGraphFilter;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraphGapBridgingFilter, CenterlineGraphToCenterlineGraphFilter);

  /** Search radius as a multiple of the endpoint radius (dimensionless, > 0;
   * the distance in mm is factor * radius). Default: 4.0. */
  itkSetMacro(MaximumGapFactor, double);
  itkGetConstMacro(MaximumGapFactor, double);

  /** Largest angle between the endpoint direction and the bridge, in degrees,
   * in [0, 180]. Default: 45. */
  itkSetMacro(MaximumAngle, double);
  itkGetConstMacro(MaximumAngle, double);

  /** Number of vertices (steps) back along the branch used for the endpoint
   * direction (>= 1). Default: 3. */
  itkSetMacro(DirectionSampleCount, unsigned int);
  itkGetConstMacro(DirectionSampleCount, unsigned int);

  /** Also bridge to far-away (along the graph) vertices of the endpoint's own
   * component. Default: off. */
  itkSetMacro(BridgeWithinComponent, bool);
  itkGetConstMacro(BridgeWithinComponent, bool);
  itkBooleanMacro(BridgeWithinComponent);

  /** Number of edges added by the last Update(). */
  itkGetConstMacro(NumberOfBridges, std::size_t);

protected:
  CenterlineGraphGapBridgingFilter() = default;
  ~CenterlineGraphGapBridgingFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;
  void
  GenerateData() override;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  double       m_MaximumGapFactor{ 4.0 };
  double       m_MaximumAngle{ 45.0 };
  unsigned int m_DirectionSampleCount{ 3 };
  bool         m_BridgeWithinComponent{ false };
  std::size_t  m_NumberOfBridges{ 0 };
};
} // namespace itk

#endif
