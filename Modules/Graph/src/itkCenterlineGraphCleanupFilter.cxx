/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphCleanupFilter.h"

namespace itk
{
void
CenterlineGraphCleanupFilter::GenerateData()
{
  m_NumberOfPrunedBranches = 0;
  m_NumberOfMergedJunctions = 0;
  m_NumberOfBridges = 0;
  m_NumberOfDroppedComponents = 0;

  // Each step runs on a private copy, so the input is never touched.
  GraphType::Pointer current = GraphType::New();
  current->DeepCopy(this->GetInput());
  auto run = [&current](CenterlineGraphToCenterlineGraphFilter * step) {
    step->SetInput(current);
    step->Update();
    GraphType::Pointer next = GraphType::New();
    next->DeepCopy(step->GetOutput());
    current = next;
  };
  auto prune = [&]() {
    auto step = CenterlineGraphSpurPruningFilter::New();
    step->SetSpurLengthFactor(m_SpurLengthFactor);
    step->SetMinimumSpurLength(m_MinimumSpurLength);
    run(step);
    m_NumberOfPrunedBranches += step->GetNumberOfPrunedBranches();
  };

  if (m_PruneSpurs)
  {
    prune();
  }
  this->UpdateProgress(0.2f);
  if (m_MergeJunctions)
  {
    auto step = CenterlineGraphJunctionMergingFilter::New();
    step->SetMergeDistanceFactor(m_MergeDistanceFactor);
    run(step);
    m_NumberOfMergedJunctions = step->GetNumberOfMergedJunctions();
  }
  this->UpdateProgress(0.4f);
  if (m_BridgeGaps)
  {
    auto step = CenterlineGraphGapBridgingFilter::New();
    step->SetMaximumGapFactor(m_MaximumGapFactor);
    step->SetMaximumAngle(m_MaximumGapAngle);
    step->SetForegroundMask(this->GetForegroundMask());
    run(step);
    m_NumberOfBridges = step->GetNumberOfBridges();
    if (m_PruneSpurs && m_NumberOfBridges > 0)
    {
      prune();
    }
  }
  this->UpdateProgress(0.6f);
  if (m_MinimumComponentLength > 0.0)
  {
    auto step = CenterlineGraphComponentFilter::New();
    step->SetMinimumLength(m_MinimumComponentLength);
    run(step);
    m_NumberOfDroppedComponents = step->GetNumberOfDroppedComponents();
  }
  this->UpdateProgress(0.8f);
  if (m_Smooth)
  {
    auto step = CenterlineGraphSmoothingFilter::New();
    step->SetNumberOfIterations(m_SmoothingIterations);
    run(step);
  }
  this->GetOutput()->DeepCopy(current);
  this->UpdateProgress(1.0f);
}

void
CenterlineGraphCleanupFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "PruneSpurs: " << m_PruneSpurs << " (factor " << m_SpurLengthFactor << ")" << std::endl;
  os << indent << "MergeJunctions: " << m_MergeJunctions << " (factor " << m_MergeDistanceFactor << ")" << std::endl;
  os << indent << "BridgeGaps: " << m_BridgeGaps << " (factor " << m_MaximumGapFactor << ", angle "
     << m_MaximumGapAngle << " deg)" << std::endl;
  os << indent << "MinimumComponentLength: " << m_MinimumComponentLength << " mm" << std::endl;
  os << indent << "Smooth: " << m_Smooth << " (" << m_SmoothingIterations << " iterations)" << std::endl;
  os << indent << "NumberOfPrunedBranches: " << m_NumberOfPrunedBranches << std::endl;
  os << indent << "NumberOfMergedJunctions: " << m_NumberOfMergedJunctions << std::endl;
  os << indent << "NumberOfBridges: " << m_NumberOfBridges << std::endl;
  os << indent << "NumberOfDroppedComponents: " << m_NumberOfDroppedComponents << std::endl;
}
} // namespace itk
