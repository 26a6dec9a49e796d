/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphSurfaceBridgingFilter_hxx
#define itkCenterlineGraphSurfaceBridgingFilter_hxx

#include "itkDisjointSets.h"
#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace itk
{
template <typename TPointSet>
void
CenterlineGraphSurfaceBridgingFilter<TPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_GridStep > 0.0) || !std::isfinite(m_GridStep))
  {
    itkExceptionMacro("GridStep must be a positive length (mm), got " << m_GridStep << ".");
  }
  if (!(m_MaximumGapFactor > 0.0) || !std::isfinite(m_MaximumGapFactor))
  {
    itkExceptionMacro("MaximumGapFactor must be finite and > 0, got " << m_MaximumGapFactor << ".");
  }
  const PointSetType * points = this->GetPointSet();
  if (!m_SurfaceLabels.empty() && points && m_SurfaceLabels.size() != points->GetNumberOfPoints())
  {
    itkExceptionMacro("SurfaceLabels holds " << m_SurfaceLabels.size() << " labels for " << points->GetNumberOfPoints()
                                             << " points.");
  }
}

template <typename TPointSet>
std::vector<IdentifierType>
CenterlineGraphSurfaceBridgingFilter<TPointSet>::LabelComponents(const GraphType &                graph,
                                                                 const std::vector<std::size_t> & component,
                                                                 std::size_t numberOfComponents) const
{
  const PointSetType *           points = this->GetPointSet();
  const std::vector<std::size_t> owner = this->AssignRaysToVertices(points, graph.GetVertices(), 1.5 * m_GridStep);
  // Ray counts per (component, label), in ray order: serial, so the counts
  // and the majority do not depend on the threads.
  std::vector<std::map<IdentifierType, SizeValueType>> counts(numberOfComponents);
  for (SizeValueType i = 0; i < owner.size(); ++i)
  {
    if (owner[i] != Superclass::NoVertex)
    {
      ++counts[component[owner[i]]][m_SurfaceLabels[i]];
    }
  }
  std::vector<IdentifierType> label(numberOfComponents, NoLabel);
  for (std::size_t c = 0; c < numberOfComponents; ++c)
  {
    SizeValueType most = 0;
    for (const auto & [value, count] : counts[c]) // increasing labels: the smallest wins a tie
    {
      if (count > most)
      {
        most = count;
        label[c] = value;
      }
    }
  }
  return label;
}

template <typename TPointSet>
auto
CenterlineGraphSurfaceBridgingFilter<TPointSet>::FindCandidates(const GraphType &                   graph,
                                                                const std::vector<std::size_t> &    component,
                                                                const std::vector<IdentifierType> & componentLabel)
  const -> std::vector<Candidate>
{
  const auto &      vertices = graph.GetVertices();
  const std::size_t n = vertices.size();
  std::vector<double> coordinates(3 * n);
  for (std::size_t v = 0; v < n; ++v)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      coordinates[3 * v + k] = vertices[v].Position[k];
    }
  }
  TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &coordinates };
  TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  // One slot per vertex: its nearest vertex of another component of the
  // same surface piece (b == a: none).
  std::vector<Candidate> nearest(n);
  MultiThreaderBase *    threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(
    0,
    n,
    [&](SizeValueType v) {
      nearest[v] = { 0.0, v, v };
      const IdentifierType label = componentLabel[component[v]];
      const double         reach = m_MaximumGapFactor * vertices[v].Radius;
      if (label == NoLabel || !(reach > 0.0))
      {
        return;
      }
      std::vector<std::pair<std::size_t, double>> matches;
      const nanoflann::SearchParams               params(32, 0.0F, true); // sorted by distance
      tree.radiusSearch(&coordinates[3 * v], reach * reach, matches, params);
      for (const auto & [w, d2] : matches)
      {
        if (component[w] != component[v] && componentLabel[component[w]] == label)
        {
          nearest[v] = { std::sqrt(d2), std::min<CenterlineGraph::VertexIdType>(v, w),
                         std::max<CenterlineGraph::VertexIdType>(v, w) };
          return;
        }
      }
    },
    nullptr);
  std::vector<Candidate> candidates;
  for (const auto & c : nearest)
  {
    if (c.a != c.b)
    {
      candidates.push_back(c);
    }
  }
  return candidates;
}

template <typename TPointSet>
void
CenterlineGraphSurfaceBridgingFilter<TPointSet>::GenerateData()
{
  const PointSetType * points = this->GetPointSet();
  this->CheckInputContents(points);
  this->CopyInputToOutput();
  GraphType * output = this->GetOutput();
  m_NumberOfBridges = 0;
  std::size_t                    numberOfComponents = 0;
  const std::vector<std::size_t> component = output->GetConnectedComponents(&numberOfComponents);
  if (m_SurfaceLabels.empty() || numberOfComponents < 2)
  {
    this->UpdateProgress(1.0f);
    return;
  }
  const std::vector<IdentifierType> label = this->LabelComponents(*output, component, numberOfComponents);
  this->UpdateProgress(0.3f);
  std::vector<Candidate> candidates = this->FindCandidates(*output, component, label);
  this->UpdateProgress(0.8f);

  // Kruskal over the components: shortest first, ties by their ends.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate & x, const Candidate & y) {
    return std::tie(x.length, x.a, x.b) < std::tie(y.length, y.a, y.b);
  });
  TubeVoteDetail::DisjointSets<std::size_t> joined(numberOfComponents);
  for (const auto & c : candidates)
  {
    const std::size_t ca = joined.Find(component[c.a]);
    const std::size_t cb = joined.Find(component[c.b]);
    if (ca != cb)
    {
      joined.Union(ca, cb);
      output->AddEdge(c.a, c.b);
      ++m_NumberOfBridges;
    }
  }
  this->UpdateProgress(1.0f);
}

template <typename TPointSet>
void
CenterlineGraphSurfaceBridgingFilter<TPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "GridStep: " << m_GridStep << '\n';
  os << indent << "MaximumGapFactor: " << m_MaximumGapFactor << '\n';
  os << indent << "SurfaceLabels: " << m_SurfaceLabels.size() << " labels\n";
  os << indent << "NumberOfBridges: " << m_NumberOfBridges << '\n';
}
} // namespace itk

#endif
