/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphSpurPruningFilter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace itk
{
void
CenterlineGraphSpurPruningFilter::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_WideningFactor >= 1.0) || !std::isfinite(m_WideningFactor))
  {
    itkExceptionMacro("WideningFactor must be finite and >= 1, got " << m_WideningFactor << ".");
  }
  if (!(m_SpurLengthFactor >= 0.0) || !std::isfinite(m_SpurLengthFactor))
  {
    itkExceptionMacro("SpurLengthFactor must be finite and >= 0, got " << m_SpurLengthFactor << ".");
  }
  if (!(m_MinimumSpurLength >= 0.0) || !std::isfinite(m_MinimumSpurLength))
  {
    itkExceptionMacro("MinimumSpurLength must be finite and >= 0, got " << m_MinimumSpurLength << ".");
  }
  if (m_MaximumNumberOfIterations < 1)
  {
    itkExceptionMacro("MaximumNumberOfIterations must be >= 1, got " << m_MaximumNumberOfIterations << ".");
  }
}

std::size_t
CenterlineGraphSpurPruningFilter::PruneOnce(GraphType * graph) const
{
  const auto adjacency = graph->GetAdjacency();
  const auto branches = graph->GetBranches();

  // Spurs grouped by junction: (length, branch index).
  std::map<VertexIdType, std::vector<std::pair<double, std::size_t>>> spursAtJunction;
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    const VertexIdList & branch = branches[b];
    const VertexIdType   first = branch.front();
    const VertexIdType   last = branch.back();
    const std::size_t    degFirst = adjacency[first].size();
    const std::size_t    degLast = adjacency[last].size();
    VertexIdType         junction;
    if (degFirst == 1 && degLast >= 3)
    {
      junction = last;
    }
    else if (degLast == 1 && degFirst >= 3)
    {
      junction = first;
    }
    else
    {
      continue;
    }
    const double length = graph->GetPathLength(branch);
    // The junction's radius, or the widest along the branch if the branch
    // widens by WideningFactor or more towards its free end, which a vessel
    // does not: such a branch reaches into a cavity (the inside of a tight
    // bend).
    double radius = graph->GetVertex(junction).Radius;
    double widest = radius;
    for (const VertexIdType v : branch)
    {
      widest = std::max(widest, graph->GetVertex(v).Radius);
    }
    if (radius > 0.0 && widest >= m_WideningFactor * radius)
    {
      radius = widest;
    }
    if (length < std::max(m_SpurLengthFactor * radius, m_MinimumSpurLength))
    {
      spursAtJunction[junction].emplace_back(length, b);
    }
  }

  std::vector<bool> remove(graph->GetNumberOfVertices(), false);
  std::size_t       pruned = 0;
  for (auto & entry : spursAtJunction)
  {
    auto & spurs = entry.second;
    std::sort(spurs.begin(), spurs.end());
    std::size_t degree = adjacency[entry.first].size();
    for (const auto & spur : spurs)
    {
      if (degree <= 2)
      {
        break;
      }
      const VertexIdList & branch = branches[spur.second];
      for (const VertexIdType v : branch)
      {
        if (v != entry.first)
        {
          remove[v] = true;
        }
      }
      --degree;
      ++pruned;
    }
  }
  if (pruned > 0)
  {
    graph->RemoveVertices(remove);
  }
  return pruned;
}

void
CenterlineGraphSpurPruningFilter::GenerateData()
{
  this->CopyInputToOutput();
  GraphType * output = this->GetOutput();
  m_NumberOfPrunedBranches = 0;
  m_NumberOfIterations = 0;
  for (unsigned int it = 0; it < m_MaximumNumberOfIterations; ++it)
  {
    const std::size_t pruned = this->PruneOnce(output);
    if (pruned == 0)
    {
      break;
    }
    m_NumberOfPrunedBranches += pruned;
    ++m_NumberOfIterations;
    this->UpdateProgress(static_cast<float>(it + 1) / static_cast<float>(m_MaximumNumberOfIterations));
  }
  this->UpdateProgress(1.0f);
}

void
CenterlineGraphSpurPruningFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "SpurLengthFactor: " << m_SpurLengthFactor << std::endl;
  os << indent << "WideningFactor: " << m_WideningFactor << std::endl;
  os << indent << "MinimumSpurLength: " << m_MinimumSpurLength << std::endl;
  os << indent << "MaximumNumberOfIterations: " << m_MaximumNumberOfIterations << std::endl;
  os << indent << "NumberOfPrunedBranches: " << m_NumberOfPrunedBranches << std::endl;
  os << indent << "NumberOfIterations: " << m_NumberOfIterations << std::endl;
}
} // namespace itk
