/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkOrientedPointsToCenterlineGraphFilter_hxx
#define itkOrientedPointsToCenterlineGraphFilter_hxx

#include "itkProgressAccumulator.h"

#include <algorithm>

namespace itk
{
template <typename TPointSet>
OrientedPointsToCenterlineGraphFilter<TPointSet>::OrientedPointsToCenterlineGraphFilter()
{
  this->SetNumberOfRequiredInputs(1);
  this->SetNumberOfRequiredOutputs(6);
  for (unsigned int i = 0; i < 6; ++i)
  {
    this->SetNthOutput(i, this->MakeOutput(i));
  }
}

template <typename TPointSet>
ProcessObject::DataObjectPointer
OrientedPointsToCenterlineGraphFilter<TPointSet>::MakeOutput(DataObjectPointerArraySizeType idx)
{
  switch (idx)
  {
    case 0:
      return GraphType::New().GetPointer();
    case 1:
    case 4:
      return AccumulationImageType::New().GetPointer();
    case 5:
      return RayMaximumObjectType::New().GetPointer();
    default:
      return FloatImageType::New().GetPointer();
  }
}

template <typename TPointSet>
void
OrientedPointsToCenterlineGraphFilter<TPointSet>::SetMaximumRadius(double r)
{
  m_AccumulationFilter->SetMaximumRadius(r);
  m_ConfidenceFilter->SetMaximumRadius(r);
  this->Modified();
}

template <typename TPointSet>
void
OrientedPointsToCenterlineGraphFilter<TPointSet>::SetAccumulationDistance(double d)
{
  m_AccumulationFilter->SetAccumulationDistance(d);
  m_ConfidenceFilter->SetAccumulationDistance(d);
  this->Modified();
}

template <typename TPointSet>
auto
OrientedPointsToCenterlineGraphFilter<TPointSet>::GetRayMaxima() const ->
  const typename ConfidenceFilterType::RayMaximumContainer &
{
  return static_cast<const RayMaximumObjectType *>(this->ProcessObject::GetOutput(5))->Get();
}

template <typename TPointSet>
ModifiedTimeType
OrientedPointsToCenterlineGraphFilter<TPointSet>::GetMTime() const
{
  ModifiedTimeType t = Superclass::GetMTime();
  t = std::max(t, m_AccumulationFilter->GetMTime());
  t = std::max(t, m_ConfidenceFilter->GetMTime());
  t = std::max(t, m_GraphFilter->GetMTime());
  t = std::max(t, m_SheetPruningFilter->GetMTime());
  t = std::max(t, m_ForegroundBridgingFilter->GetMTime());
  t = std::max(t, m_CleanupFilter->GetMTime());
  t = std::max(t, m_SurfaceBridgingFilter->GetMTime());
  t = std::max(t, m_SurfaceCenteringFilter->GetMTime());
  t = std::max(t, m_EndpointExtensionFilter->GetMTime());
  t = std::max(t, m_BranchRecoveryFilter->GetMTime());
  t = std::max(t, m_ForegroundCenteringFilter->GetMTime());
  t = std::max(t, m_JunctionPlacementFilter->GetMTime());
  t = std::max(t, m_FinalSpurPruningFilter->GetMTime());
  t = std::max(t, m_RefinementFilter->GetMTime());
  return t;
}

template <typename TPointSet>
void
OrientedPointsToCenterlineGraphFilter<TPointSet>::GenerateOutputInformation()
{
  m_AccumulationFilter->SetInput(this->GetInput());
  m_AccumulationFilter->UpdateOutputInformation();
  for (unsigned int i = 1; i <= 4; ++i)
  {
    this->ProcessObject::GetOutput(i)->CopyInformation(m_AccumulationFilter->GetOutput());
  }
}

template <typename TPointSet>
void
OrientedPointsToCenterlineGraphFilter<TPointSet>::GenerateData()
{
  auto progress = ProgressAccumulator::New();
  progress->SetMiniPipelineFilter(this);
  progress->RegisterInternalFilter(m_AccumulationFilter, 0.35f);
  progress->RegisterInternalFilter(m_ConfidenceFilter, 0.35f);
  progress->RegisterInternalFilter(m_GraphFilter, 0.24f);
  progress->RegisterInternalFilter(m_CleanupFilter, 0.04f);
  progress->RegisterInternalFilter(m_RefinementFilter, 0.02f);

  // A private copy of the input keeps the internal pipeline apart from the
  // caller's.
  auto points = PointSetType::New();
  points->Graft(this->GetInput());

  m_AccumulationFilter->SetInput(points);
  m_ConfidenceFilter->SetAccumulationImage(m_AccumulationFilter->GetOutput());
  m_ConfidenceFilter->SetPointSet(points);
  m_GraphFilter->SetConfidenceImage(m_ConfidenceFilter->GetConfidenceOutput());
  m_GraphFilter->SetAccumulationImage(m_AccumulationFilter->GetOutput());
  m_GraphFilter->SetRadiusImage(m_ConfidenceFilter->GetRadiusOutput());
  m_GraphFilter->SetRayMaxima(m_ConfidenceFilter->GetRayMaximaOutput());
  m_GraphFilter->Update();

  const GraphType * extracted = m_GraphFilter->GetOutput();
  if (m_Cleanup)
  {
    const auto spacing = m_AccumulationFilter->GetOutput()->GetSpacing();
    m_SheetPruningFilter->SetGridStep(*std::max_element(spacing.Begin(), spacing.End()));
    m_SheetPruningFilter->SetInput(extracted);
    m_SheetPruningFilter->SetPointSet(points);
    m_SheetPruningFilter->SetRayMaxima(m_ConfidenceFilter->GetRayMaximaOutput());
    m_SheetPruningFilter->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    m_SheetPruningFilter->Update();
    extracted = m_SheetPruningFilter->GetOutput();
  }
  if (const MaskImageType * mask = m_Cleanup ? this->GetForegroundMask() : nullptr)
  {
    m_ForegroundBridgingFilter->SetInput(extracted);
    m_ForegroundBridgingFilter->SetMaskImage(mask);
    m_ForegroundBridgingFilter->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    m_ForegroundBridgingFilter->Update();
    extracted = m_ForegroundBridgingFilter->GetOutput();
  }
  if (m_Cleanup)
  {
    // With a mask, tips are extended to their ends and missed branches are
    // traced afterwards: a terminal branch shorter than 3 voxels is a fork
    // of a thin tip (the factor's limit, 2 junction radii, is finer than the
    // grid on 1-voxel branches) and goes.
    const auto spacing = m_AccumulationFilter->GetOutput()->GetSpacing();
    m_CleanupFilter->SetMinimumSpurLength(
      this->GetForegroundMask() ? 3.0 * *std::max_element(spacing.Begin(), spacing.End()) : 0.0);
    m_CleanupFilter->SetForegroundMask(this->GetForegroundMask());
    m_CleanupFilter->SetInput(extracted);
    m_CleanupFilter->Update();
    extracted = m_CleanupFilter->GetOutput();
  }
  if (m_Cleanup && !this->GetForegroundMask() && !m_SurfaceBridgingFilter->GetSurfaceLabels().empty())
  {
    // Without a mask, the surface's own connectivity joins the pieces.
    const auto spacing = m_AccumulationFilter->GetOutput()->GetSpacing();
    m_SurfaceBridgingFilter->SetGridStep(*std::max_element(spacing.Begin(), spacing.End()));
    m_SurfaceBridgingFilter->SetInput(extracted);
    m_SurfaceBridgingFilter->SetPointSet(points);
    m_SurfaceBridgingFilter->SetRayMaxima(m_ConfidenceFilter->GetRayMaximaOutput());
    m_SurfaceBridgingFilter->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    m_SurfaceBridgingFilter->Update();
    extracted = m_SurfaceBridgingFilter->GetOutput();
  }
  if (const MaskImageType * mask = m_Cleanup ? this->GetForegroundMask() : nullptr)
  {
    m_EndpointExtensionFilter->SetInput(extracted);
    m_EndpointExtensionFilter->SetMaskImage(mask);
    m_EndpointExtensionFilter->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    m_EndpointExtensionFilter->Update();
    extracted = m_EndpointExtensionFilter->GetOutput();
    m_BranchRecoveryFilter->SetInput(extracted);
    m_BranchRecoveryFilter->SetMaskImage(mask);
    m_BranchRecoveryFilter->SetSurfacePoints(points);
    m_BranchRecoveryFilter->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    m_BranchRecoveryFilter->Update();
    extracted = m_BranchRecoveryFilter->GetOutput();
  }
  if (m_Refinement)
  {
    const auto spacing = m_AccumulationFilter->GetOutput()->GetSpacing();
    m_RefinementFilter->SetGridStep(*std::max_element(spacing.Begin(), spacing.End()));
    m_RefinementFilter->SetInput(extracted);
    m_RefinementFilter->SetPointSet(points);
    m_RefinementFilter->SetRayMaxima(m_ConfidenceFilter->GetRayMaximaOutput());
    m_RefinementFilter->Update();
    extracted = m_RefinementFilter->GetOutput();
  }
  if (const MaskImageType * mask = m_Cleanup ? this->GetForegroundMask() : nullptr)
  {
    m_ForegroundCenteringFilter->SetInput(extracted);
    m_ForegroundCenteringFilter->SetMaskImage(mask);
    m_ForegroundCenteringFilter->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    m_ForegroundCenteringFilter->Update();
    extracted = m_ForegroundCenteringFilter->GetOutput();
  }
  if (m_Cleanup)
  {
    // Branches centred on a mask give reliable axes (the filter's comment).
    m_JunctionPlacementFilter->SetMaximumDisplacementFactor(this->GetForegroundMask() ? 4.0 : 0.5);
    m_JunctionPlacementFilter->SetAxisWindowStart(this->GetForegroundMask() ? 1.5 : 1.0);
    m_JunctionPlacementFilter->SetForegroundMask(this->GetForegroundMask());
    m_JunctionPlacementFilter->SetInput(extracted);
    m_JunctionPlacementFilter->Update();
    extracted = m_JunctionPlacementFilter->GetOutput();
  }
  if (m_Cleanup && this->GetForegroundMask() != nullptr)
  {
    // The tips extended to the mask's end and the junctions moved onto the
    // axes can leave a fork at a junction as short as a spur (a 12.6 mm arm
    // at a 6.9 mm junction of the VMTK aorta level set): pruned by the
    // clean-up's rule once more.
    const auto spacing = m_AccumulationFilter->GetOutput()->GetSpacing();
    m_FinalSpurPruningFilter->SetSpurLengthFactor(m_CleanupFilter->GetSpurLengthFactor());
    m_FinalSpurPruningFilter->SetMinimumSpurLength(3.0 * *std::max_element(spacing.Begin(), spacing.End()));
    m_FinalSpurPruningFilter->SetInput(extracted);
    m_FinalSpurPruningFilter->Update();
    extracted = m_FinalSpurPruningFilter->GetOutput();
  }
  if (m_Cleanup && m_SurfaceCentering && !this->GetForegroundMask())
  {
    const auto spacing = m_AccumulationFilter->GetOutput()->GetSpacing();
    m_SurfaceCenteringFilter->SetGridStep(*std::max_element(spacing.Begin(), spacing.End()));
    m_SurfaceCenteringFilter->SetInput(extracted);
    m_SurfaceCenteringFilter->SetPointSet(points);
    m_SurfaceCenteringFilter->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    m_SurfaceCenteringFilter->Update();
    extracted = m_SurfaceCenteringFilter->GetOutput();
  }
  this->GetOutput()->DeepCopy(extracted);
  this->ProcessObject::GetOutput(1)->Graft(m_AccumulationFilter->GetOutput());
  this->ProcessObject::GetOutput(2)->Graft(m_ConfidenceFilter->GetConfidenceOutput());
  this->ProcessObject::GetOutput(3)->Graft(m_ConfidenceFilter->GetRadiusOutput());
  this->ProcessObject::GetOutput(4)->Graft(m_ConfidenceFilter->GetVotesOutput());
  static_cast<RayMaximumObjectType *>(this->ProcessObject::GetOutput(5))->Set(m_ConfidenceFilter->GetRayMaxima());
}

template <typename TPointSet>
void
OrientedPointsToCenterlineGraphFilter<TPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Cleanup: " << (m_Cleanup ? "On" : "Off") << std::endl;
  os << indent << "Refinement: " << (m_Refinement ? "On" : "Off") << std::endl;
  os << indent << "AccumulationFilter:" << std::endl;
  m_AccumulationFilter->Print(os, indent.GetNextIndent());
  os << indent << "ConfidenceFilter:" << std::endl;
  m_ConfidenceFilter->Print(os, indent.GetNextIndent());
  os << indent << "GraphFilter:" << std::endl;
  m_GraphFilter->Print(os, indent.GetNextIndent());
  os << indent << "ForegroundBridgingFilter:" << std::endl;
  m_ForegroundBridgingFilter->Print(os, indent.GetNextIndent());
  os << indent << "CleanupFilter:" << std::endl;
  m_CleanupFilter->Print(os, indent.GetNextIndent());
  os << indent << "SurfaceCentering: " << (m_SurfaceCentering ? "On" : "Off") << std::endl;
  os << indent << "SurfaceBridgingFilter:" << std::endl;
  m_SurfaceBridgingFilter->Print(os, indent.GetNextIndent());
  os << indent << "EndpointExtensionFilter:" << std::endl;
  m_EndpointExtensionFilter->Print(os, indent.GetNextIndent());
  os << indent << "BranchRecoveryFilter:" << std::endl;
  m_BranchRecoveryFilter->Print(os, indent.GetNextIndent());
  os << indent << "RefinementFilter:" << std::endl;
  m_RefinementFilter->Print(os, indent.GetNextIndent());
}
} // namespace itk

#endif
