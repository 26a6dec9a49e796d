/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkOrientedPointsToCenterlineGraphFilter_h
#define itkOrientedPointsToCenterlineGraphFilter_h

#include "itkAccumulationConfidenceImageFilter.h"
#include "itkCenterlineGraphCleanupFilter.h"
#include "itkCenterlineGraphBranchRecoveryFilter.h"
#include "itkCenterlineGraphEndpointExtensionFilter.h"
#include "itkCenterlineGraphForegroundBridgingFilter.h"
#include "itkCenterlineGraphForegroundCenteringFilter.h"
#include "itkCenterlineGraphJunctionPlacementFilter.h"
#include "itkCenterlineGraphRayRefinementFilter.h"
#include "itkCenterlineGraphSheetPruningFilter.h"
#include "itkCenterlineGraphSpurPruningFilter.h"
#include "itkCenterlineGraphSurfaceBridgingFilter.h"
#include "itkCenterlineGraphSurfaceCenteringFilter.h"
#include "itkConfidenceToCenterlineGraphFilter.h"
#include "itkNormalAccumulationImageFilter.h"
#include "itkProcessObject.h"

namespace itk
{
/** \class OrientedPointsToCenterlineGraphFilter
 * \brief The whole vote in one filter: oriented points in, centerline graph
 * and maps out.
 *
 * A mini-pipeline, in the spirit of CGAL's one-call skeletonization:
 * NormalAccumulationImageFilter -> AccumulationConfidenceImageFilter ->
 * ConfidenceToCenterlineGraphFilter -> then, when Cleanup is on (the
 * default): CenterlineGraphSheetPruningFilter (the waist where two tubes
 * touch) -> [CenterlineGraphForegroundBridgingFilter] ->
 * CenterlineGraphCleanupFilter -> [CenterlineGraphEndpointExtensionFilter ->
 * CenterlineGraphBranchRecoveryFilter], or without a mask
 * CenterlineGraphSurfaceBridgingFilter (components that one connected piece
 * of the surface votes for are joined; it joins nothing unless given the
 * points' surface labels through GetSurfaceBridgingFilter());
 * CenterlineGraphRayRefinementFilter (when Refinement is on, the default;
 * its GridStep is set from the accumulation grid); and, with Cleanup,
 * [CenterlineGraphForegroundCenteringFilter], or without a mask and with
 * SurfaceCentering on, CenterlineGraphSurfaceCenteringFilter (vertices the
 * surface surrounds moved to the centre of their largest inscribed circle)
 * ->
 * CenterlineGraphJunctionPlacementFilter (up to 4 junction radii with a
 * mask, 0.5 without) -> [CenterlineGraphSpurPruningFilter again, with the
 * clean-up's SpurLengthFactor: the end extension and the junction placement
 * can leave a fork at a junction short enough to be a spur]. The steps in brackets run only when a foreground
 * mask is set (SetForegroundMask: the segmented volume the points came
 * from, or the inside of a closed surface), so that components the mask
 * connects are joined inside it, free ends reach the end of their tube,
 * branches the vote missed are traced from the uncovered surface points, and
 * thin branches are centred on it.
 * SetMaximumRadius() / SetAccumulationDistance() set the ray length of both ray-casting steps, so they always agree. Every
 * other parameter is set on the step itself, reached through
 * GetAccumulationFilter(), GetConfidenceFilter(), GetGraphFilter(),
 * GetCleanupFilter() and GetRefinementFilter(); a user who needs another wiring can build the same
 * pipeline by hand from those classes.
 *
 * Outputs: 0 the (cleaned) CenterlineGraph, 1 the accumulation image,
 * 2 the confidence image, 3 the radius image, 4 the vote counts, 5 the
 * per-point ray maxima (thickness).
 *
 * \sa NormalAccumulationImageFilter, AccumulationConfidenceImageFilter,
 *     ConfidenceToCenterlineGraphFilter, CenterlineGraphCleanupFilter,
 *     CenterlineGraphRayRefinementFilter
 * \ingroup TubeVoteGraph
 */
template <typename TPointSet = OrientedPointSet3>
class ITK_TEMPLATE_EXPORT OrientedPointsToCenterlineGraphFilter : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(OrientedPointsToCenterlineGraphFilter);

  using Self = OrientedPointsToCenterlineGraphFilter;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(OrientedPointsToCenterlineGraphFilter, ProcessObject);

  using PointSetType = TPointSet;
  using AccumulationFilterType = NormalAccumulationImageFilter<TPointSet>;
  using AccumulationImageType = typename AccumulationFilterType::OutputImageType;
  using ConfidenceFilterType = AccumulationConfidenceImageFilter<TPointSet, AccumulationImageType>;
  using FloatImageType = typename ConfidenceFilterType::OutputImageType;
  using GraphFilterType = ConfidenceToCenterlineGraphFilter<FloatImageType, AccumulationImageType, FloatImageType>;
  using MaskImageType = Image<unsigned char, 3>;
  using ForegroundBridgingFilterType = CenterlineGraphForegroundBridgingFilter<MaskImageType>;
  using EndpointExtensionFilterType = CenterlineGraphEndpointExtensionFilter<MaskImageType>;
  using BranchRecoveryFilterType = CenterlineGraphBranchRecoveryFilter<MaskImageType, PointSetType>;
  using ForegroundCenteringFilterType = CenterlineGraphForegroundCenteringFilter<MaskImageType>;
  using JunctionPlacementFilterType = CenterlineGraphJunctionPlacementFilter;
  using CleanupFilterType = CenterlineGraphCleanupFilter;
  using RefinementFilterType = CenterlineGraphRayRefinementFilter<TPointSet>;
  using SheetPruningFilterType = CenterlineGraphSheetPruningFilter<TPointSet>;
  using SurfaceBridgingFilterType = CenterlineGraphSurfaceBridgingFilter<TPointSet>;
  using SurfaceCenteringFilterType = CenterlineGraphSurfaceCenteringFilter<TPointSet>;
  using GraphType = CenterlineGraph;
  using RayMaximumObjectType = typename ConfidenceFilterType::RayMaximumObjectType;

  void
  SetInput(const PointSetType * points)
  {
    this->SetNthInput(0, const_cast<PointSetType *>(points));
  }
  const PointSetType *
  GetInput() const
  {
    return static_cast<const PointSetType *>(this->ProcessObject::GetInput(0));
  }

  /** Optional foreground (nonzero voxels) of the object the points came
   * from, e.g. the segmented volume: graph components that it connects are
   * joined along it (CenterlineGraphForegroundBridgingFilter). Default none. */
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

  /** r_max, mm, for both ray-casting steps. */
  void
  SetMaximumRadius(double r);
  double
  GetMaximumRadius() const
  {
    return m_AccumulationFilter->GetMaximumRadius();
  }
  /** d_acc, mm (default 0: 1.2 r_max), for both ray-casting steps. */
  void
  SetAccumulationDistance(double d);

  /** Run the clean-up step. Default on. */
  itkSetMacro(Cleanup, bool);
  itkGetConstMacro(Cleanup, bool);
  /** With clean-up and no mask: centre the vertices on the largest circle
   * inscribed in their cross-section of the input points (for points that
   * sample a surface, e.g. a mesh's faces). Default off. */
  itkSetMacro(SurfaceCentering, bool);
  itkGetConstMacro(SurfaceCentering, bool);
  itkBooleanMacro(Cleanup);

  /** Move the vertices across their branches to the rays' least-squares
   * centre, finer than the grid (CenterlineGraphRayRefinementFilter), as the
   * last step. Default on. */
  itkSetMacro(Refinement, bool);
  itkGetConstMacro(Refinement, bool);
  itkBooleanMacro(Refinement);

  AccumulationFilterType *
  GetAccumulationFilter()
  {
    return m_AccumulationFilter;
  }
  ConfidenceFilterType *
  GetConfidenceFilter()
  {
    return m_ConfidenceFilter;
  }
  GraphFilterType *
  GetGraphFilter()
  {
    return m_GraphFilter;
  }
  ForegroundBridgingFilterType *
  GetForegroundBridgingFilter()
  {
    return m_ForegroundBridgingFilter;
  }
  EndpointExtensionFilterType *
  GetEndpointExtensionFilter()
  {
    return m_EndpointExtensionFilter;
  }
  BranchRecoveryFilterType *
  GetBranchRecoveryFilter()
  {
    return m_BranchRecoveryFilter;
  }
  ForegroundCenteringFilterType *
  GetForegroundCenteringFilter()
  {
    return m_ForegroundCenteringFilter;
  }
  JunctionPlacementFilterType *
  GetJunctionPlacementFilter()
  {
    return m_JunctionPlacementFilter;
  }
  /** The spur pruning after the junction placement (with a mask). */
  CenterlineGraphSpurPruningFilter *
  GetFinalSpurPruningFilter()
  {
    return m_FinalSpurPruningFilter;
  }
  SheetPruningFilterType *
  GetSheetPruningFilter()
  {
    return m_SheetPruningFilter;
  }
  SurfaceCenteringFilterType *
  GetSurfaceCenteringFilter()
  {
    return m_SurfaceCenteringFilter;
  }
  SurfaceBridgingFilterType *
  GetSurfaceBridgingFilter()
  {
    return m_SurfaceBridgingFilter;
  }
  CleanupFilterType *
  GetCleanupFilter()
  {
    return m_CleanupFilter;
  }
  RefinementFilterType *
  GetRefinementFilter()
  {
    return m_RefinementFilter;
  }

  GraphType *
  GetOutput()
  {
    return static_cast<GraphType *>(this->ProcessObject::GetOutput(0));
  }
  AccumulationImageType *
  GetAccumulationOutput()
  {
    return static_cast<AccumulationImageType *>(this->ProcessObject::GetOutput(1));
  }
  FloatImageType *
  GetConfidenceOutput()
  {
    return static_cast<FloatImageType *>(this->ProcessObject::GetOutput(2));
  }
  FloatImageType *
  GetRadiusOutput()
  {
    return static_cast<FloatImageType *>(this->ProcessObject::GetOutput(3));
  }
  AccumulationImageType *
  GetVotesOutput()
  {
    return static_cast<AccumulationImageType *>(this->ProcessObject::GetOutput(4));
  }
  const typename ConfidenceFilterType::RayMaximumContainer &
  GetRayMaxima() const;

  using Superclass::MakeOutput;
  DataObjectPointer
  MakeOutput(DataObjectPointerArraySizeType idx) override;

  /** Includes the steps' modification times. */
  ModifiedTimeType
  GetMTime() const override;

protected:
  OrientedPointsToCenterlineGraphFilter();
  ~OrientedPointsToCenterlineGraphFilter() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;
  /** The image outputs take the accumulation grid. */
  void
  GenerateOutputInformation() override;
  void
  GenerateData() override;

private:
  typename AccumulationFilterType::Pointer m_AccumulationFilter{ AccumulationFilterType::New() };
  typename ConfidenceFilterType::Pointer   m_ConfidenceFilter{ ConfidenceFilterType::New() };
  typename GraphFilterType::Pointer        m_GraphFilter{ GraphFilterType::New() };
  typename SheetPruningFilterType::Pointer m_SheetPruningFilter{ SheetPruningFilterType::New() };
  typename ForegroundBridgingFilterType::Pointer m_ForegroundBridgingFilter{ ForegroundBridgingFilterType::New() };
  typename CleanupFilterType::Pointer      m_CleanupFilter{ CleanupFilterType::New() };
  typename SurfaceBridgingFilterType::Pointer m_SurfaceBridgingFilter{ SurfaceBridgingFilterType::New() };
  typename SurfaceCenteringFilterType::Pointer m_SurfaceCenteringFilter{ SurfaceCenteringFilterType::New() };
  typename EndpointExtensionFilterType::Pointer m_EndpointExtensionFilter{ EndpointExtensionFilterType::New() };
  typename BranchRecoveryFilterType::Pointer m_BranchRecoveryFilter{ BranchRecoveryFilterType::New() };
  typename ForegroundCenteringFilterType::Pointer m_ForegroundCenteringFilter{ ForegroundCenteringFilterType::New() };
  typename JunctionPlacementFilterType::Pointer m_JunctionPlacementFilter{ JunctionPlacementFilterType::New() };
  CenterlineGraphSpurPruningFilter::Pointer     m_FinalSpurPruningFilter{ CenterlineGraphSpurPruningFilter::New() };
  typename RefinementFilterType::Pointer   m_RefinementFilter{ RefinementFilterType::New() };
  bool                                     m_Cleanup{ true };
  bool                                     m_SurfaceCentering{ false };
  bool                                     m_Refinement{ true };
};
} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkOrientedPointsToCenterlineGraphFilter.hxx"
#endif

#endif
