/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphToCenterlineGraphFilter.h"

namespace itk
{
CenterlineGraphToCenterlineGraphFilter::CenterlineGraphToCenterlineGraphFilter()
{
  this->SetNumberOfRequiredInputs(1);
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

void
CenterlineGraphToCenterlineGraphFilter::SetInput(const GraphType * input)
{
  // The pipeline stores inputs as non-const; the filter never edits them.
  this->SetNthInput(0, const_cast<GraphType *>(input));
}

const CenterlineGraph *
CenterlineGraphToCenterlineGraphFilter::GetInput() const
{
  return itkDynamicCastInDebugMode<const GraphType *>(this->GetPrimaryInput());
}

CenterlineGraph *
CenterlineGraphToCenterlineGraphFilter::GetOutput()
{
  return itkDynamicCastInDebugMode<GraphType *>(this->GetPrimaryOutput());
}

const CenterlineGraph *
CenterlineGraphToCenterlineGraphFilter::GetOutput() const
{
  return itkDynamicCastInDebugMode<const GraphType *>(this->GetPrimaryOutput());
}

ProcessObject::DataObjectPointer
CenterlineGraphToCenterlineGraphFilter::MakeOutput(DataObjectPointerArraySizeType)
{
  return GraphType::New().GetPointer();
}

void
CenterlineGraphToCenterlineGraphFilter::CopyInputToOutput()
{
  this->GetOutput()->DeepCopy(this->GetInput());
}
} // namespace itk
