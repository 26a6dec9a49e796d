/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphGapBridgingFilter_h
#define itkCenterlineGraphGapBridgingFilter_h

#include "itkCenterlineGraphToCenterlineGraphFilter.h"
#include "itkImage.h"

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
 * has one, else its closest candidate endpoint if that is at most
 * EndpointPreferenceFactor times as far as its closest candidate, else its
 * closest candidate (ties: lower vertex id). Proposals are
 * accepted shortest first (ties: lower endpoint id, then lower target id); one
 * whose two ends are already in the same component (through an earlier bridge)
 * is dropped, and its endpoint proposes again among the remaining components,
 * until no proposal is left. An end joined by a mutual bridge proposes no
 * more; an end that another end's bridge merely reached still closes its own
 * gap. The bridge (e, v) is added as one edge, or as a chain of vertices on
 * the segment (SubdivideBridges); existing vertices do not move.
 *
 * With a foreground mask (SetForegroundMask, optional), a candidate whose
 * bridge would cross more than about two voxels of background (a point of
 * the segment with no foreground voxel among its voxel and its 26
 * neighbours) is no candidate: the mask says the two pieces are apart (two
 * knots that come close near the pith, an artery beside a vein), and
 * pieces that the foreground connects are joined along it later
 * (CenterlineGraphForegroundBridgingFilter).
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

  /** A candidate endpoint (degree 1, facing anywhere) is proposed instead of
   * the closest candidate when it is at most this many times as far
   * (dimensionless, >= 1; 1 turns the preference off). Joining an end keeps
   * the other piece a path where joining its inside would make a junction and
   * a spur: at a tight bend whose apex was cut off, the apex piece's end is
   * barely farther than its middle. Default: 1.25. */
  itkSetMacro(EndpointPreferenceFactor, double);
  itkGetConstMacro(EndpointPreferenceFactor, double);

  /** Lay each bridge as a chain of vertices about the graph's median edge
   * length apart (positions and radii interpolated along the straight line)
   * rather than one edge, so that the steps after the bridging (smoothing,
   * refinement, centring) bend it onto the tube one vertex at a time instead
   * of one long edge pulling its ends across the lumen. Default: on. */
  itkSetMacro(SubdivideBridges, bool);
  itkGetConstMacro(SubdivideBridges, bool);
  itkBooleanMacro(SubdivideBridges);

  using MaskImageType = Image<unsigned char, 3>;
  /** Optional: the segmentation; no bridge crosses more than about two
   * voxels of its background (physical space). */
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

  /** Number of bridges added by the last Update() (a subdivided bridge counts
   * once). */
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
  /** Adds the accepted bridges {endpoint, target} to the output. */
  void
  AddBridges(const std::vector<std::pair<VertexIdType, VertexIdType>> & bridges);

  double       m_MaximumGapFactor{ 4.0 };
  double       m_MaximumAngle{ 45.0 };
  unsigned int m_DirectionSampleCount{ 3 };
  bool         m_BridgeWithinComponent{ false };
  double       m_EndpointPreferenceFactor{ 1.25 };
  bool         m_SubdivideBridges{ true };
  std::size_t  m_NumberOfBridges{ 0 };
};
} // namespace itk

#endif
