/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphJunctionMergingFilter.h"
#include "itkDisjointSets.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace itk
{
void
CenterlineGraphJunctionMergingFilter::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_MergeDistanceFactor >= 0.0) || !std::isfinite(m_MergeDistanceFactor))
  {
    itkExceptionMacro("MergeDistanceFactor must be finite and >= 0, got " << m_MergeDistanceFactor << ".");
  }
}

std::size_t
CenterlineGraphJunctionMergingFilter::MergeOnce(GraphType * graph) const
{
  const std::size_t n = graph->GetNumberOfVertices();
  const auto        adjacency = graph->GetAdjacency();
  const auto        branches = graph->GetBranches();

  // Union-find over vertex ids; the root is always the smallest id.
  TubeVoteDetail::DisjointSets<VertexIdType> sets(n);
  const auto find = [&sets](VertexIdType v) { return sets.Find(v); };

  std::vector<bool> inner(n, false); // inner vertices of collapsed branches
  bool              any = false;
  for (const VertexIdList & branch : branches)
  {
    const VertexIdType a = branch.front();
    const VertexIdType b = branch.back();
    if (a == b || adjacency[a].size() < 3 || adjacency[b].size() < 3)
    {
      continue;
    }
    const double radius = std::max(graph->GetVertex(a).Radius, graph->GetVertex(b).Radius);
    if (!(graph->GetPathLength(branch) < m_MergeDistanceFactor * radius))
    {
      continue;
    }
    any = true;
    for (std::size_t i = 1; i + 1 < branch.size(); ++i)
    {
      inner[branch[i]] = true;
    }
    sets.Union(a, b);
  }
  if (!any)
  {
    return 0;
  }

  // Attributes of every group, accumulated at its root.
  struct Accumulator
  {
    GraphType::PointType::VectorType sum{ 0.0 };
    double                           radius{ 0.0 };
    double                           accumulation{ 0.0 };
    double                           confidence{ 0.0 };
    std::size_t                      count{ 0 };
  };
  std::vector<Accumulator> groups(n);
  for (VertexIdType v = 0; v < n; ++v)
  {
    if (inner[v])
    {
      continue;
    }
    const VertexIdType root = find(v);
    const auto &       vertex = graph->GetVertex(v);
    Accumulator & acc = groups[root];
    acc.sum += vertex.Position.GetVectorFromOrigin();
    acc.radius = std::max(acc.radius, vertex.Radius);
    acc.accumulation += vertex.Accumulation;
    acc.confidence += vertex.Confidence;
    ++acc.count;
  }

  auto              result = GraphType::New();
  std::vector<bool> remove(n, false);
  std::size_t       merged = 0;
  for (VertexIdType v = 0; v < n; ++v)
  {
    GraphType::Vertex vertex = graph->GetVertex(v);
    const VertexIdType root = find(v);
    if (inner[v])
    {
      remove[v] = true;
    }
    else if (root != v)
    {
      remove[v] = true;
      ++merged;
    }
    else if (groups[v].count > 1)
    {
      const Accumulator & acc = groups[v];
      const double        k = static_cast<double>(acc.count);
      for (unsigned int d = 0; d < 3; ++d)
      {
        vertex.Position[d] = acc.sum[d] / k;
      }
      vertex.Radius = acc.radius;
      vertex.Accumulation = acc.accumulation / k;
      vertex.Confidence = acc.confidence / k;
    }
    result->AddVertex(vertex);
  }
  for (const auto & e : graph->GetEdges())
  {
    if (inner[e.first] || inner[e.second])
    {
      continue;
    }
    result->AddEdge(find(e.first), find(e.second)); // self loops, duplicates ignored
  }
  result->RemoveVertices(remove);
  graph->DeepCopy(result);
  return merged;
}

void
CenterlineGraphJunctionMergingFilter::GenerateData()
{
  this->CopyInputToOutput();
  GraphType * output = this->GetOutput();
  m_NumberOfMergedJunctions = 0;
  while (true)
  {
    const std::size_t merged = this->MergeOnce(output);
    if (merged == 0)
    {
      break;
    }
    m_NumberOfMergedJunctions += merged;
  }
  this->UpdateProgress(1.0f);
}

void
CenterlineGraphJunctionMergingFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MergeDistanceFactor: " << m_MergeDistanceFactor << std::endl;
  os << indent << "NumberOfMergedJunctions: " << m_NumberOfMergedJunctions << std::endl;
}
} // namespace itk
