/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphComponentFilter.h"

#include <cmath>

namespace itk
{
void
CenterlineGraphComponentFilter::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_MinimumLength >= 0.0) || !std::isfinite(m_MinimumLength))
  {
    itkExceptionMacro("MinimumLength must be finite and >= 0 mm, got " << m_MinimumLength << ".");
  }
}

void
CenterlineGraphComponentFilter::GenerateData()
{
  this->CopyInputToOutput();
  GraphType * output = this->GetOutput();
  m_NumberOfDroppedComponents = 0;

  std::size_t         count = 0;
  const auto          component = output->GetConnectedComponents(&count);
  std::vector<double> length(count, 0.0);
  for (const auto & e : output->GetEdges())
  {
    length[component[e.first]] += output->GetEdgeLength(e);
  }
  std::vector<bool> dropComponent(count, false);
  for (std::size_t c = 0; c < count; ++c)
  {
    dropComponent[c] = length[c] < m_MinimumLength;
    m_NumberOfDroppedComponents += dropComponent[c];
  }
  if (m_NumberOfDroppedComponents > 0)
  {
    std::vector<bool> remove(component.size());
    for (std::size_t v = 0; v < component.size(); ++v)
    {
      remove[v] = dropComponent[component[v]];
    }
    output->RemoveVertices(remove);
  }
  this->UpdateProgress(1.0f);
}

void
CenterlineGraphComponentFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MinimumLength: " << m_MinimumLength << std::endl;
  os << indent << "NumberOfDroppedComponents: " << m_NumberOfDroppedComponents << std::endl;
}
} // namespace itk
