/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphSmoothingFilter.h"

#include <cmath>

namespace itk
{
void
CenterlineGraphSmoothingFilter::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_Relaxation >= 0.0 && m_Relaxation <= 1.0))
  {
    itkExceptionMacro("Relaxation must be in [0, 1], got " << m_Relaxation << ".");
  }
}

void
CenterlineGraphSmoothingFilter::GenerateData()
{
  this->CopyInputToOutput();
  GraphType *       output = this->GetOutput();
  const auto        adjacency = output->GetAdjacency();
  const std::size_t n = output->GetNumberOfVertices();

  GraphType::VertexContainer current = output->GetVertices();
  GraphType::VertexContainer next = current;
  for (unsigned int it = 0; it < m_NumberOfIterations; ++it)
  {
    for (VertexIdType v = 0; v < n; ++v)
    {
      if (adjacency[v].size() != 2)
      {
        continue;
      }
      const auto & a = current[adjacency[v][0]];
      const auto & b = current[adjacency[v][1]];
      auto &       out = next[v];
      for (unsigned int d = 0; d < 3; ++d)
      {
        const double mid = 0.5 * (a.Position[d] + b.Position[d]);
        out.Position[d] = current[v].Position[d] + m_Relaxation * (mid - current[v].Position[d]);
      }
      if (m_SmoothRadius)
      {
        out.Radius = current[v].Radius + m_Relaxation * (0.5 * (a.Radius + b.Radius) - current[v].Radius);
      }
    }
    current.swap(next);
    next = current;
    this->UpdateProgress(static_cast<float>(it + 1) / static_cast<float>(m_NumberOfIterations));
  }
  for (VertexIdType v = 0; v < n; ++v)
  {
    if (adjacency[v].size() == 2)
    {
      output->SetVertex(v, current[v]);
    }
  }
  this->UpdateProgress(1.0f);
}

void
CenterlineGraphSmoothingFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfIterations: " << m_NumberOfIterations << std::endl;
  os << indent << "Relaxation: " << m_Relaxation << std::endl;
  os << indent << "SmoothRadius: " << (m_SmoothRadius ? "On" : "Off") << std::endl;
}
} // namespace itk
