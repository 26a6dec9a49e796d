/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphMeasurements.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <ostream>

namespace itk
{
namespace
{
using PointType = CenterlineGraph::PointType;
using VectorType = Vector<double, 3>;

constexpr double Pi = 3.14159265358979323846;

BranchEndType
EndTypeOf(std::size_t degree)
{
  if (degree == 1)
  {
    return BranchEndType::Endpoint;
  }
  return degree == 2 ? BranchEndType::Cycle : BranchEndType::Junction;
}

/** kappa_i = 2 sin(theta_i) / |next - previous|; false when undefined. */
bool
DiscreteCurvature(const PointType & previous, const PointType & here, const PointType & next, double & kappa)
{
  const VectorType a = here - previous;
  const VectorType b = next - here;
  const double     la = a.GetNorm();
  const double     lb = b.GetNorm();
  const double     span = (next - previous).GetNorm();
  if (!(la > 0.0) || !(lb > 0.0) || !(span > 0.0))
  {
    return false;
  }
  const double sinTheta = std::min(1.0, CrossProduct(a, b).GetNorm() / (la * lb));
  kappa = 2.0 * sinTheta / span;
  return true;
}

BranchMeasurement
MeasureOneBranch(const CenterlineGraph &              graph,
                 const CenterlineGraph::VertexIdList & path,
                 const std::vector<std::size_t> &      degree,
                 const VectorType &                    unitAxis)
{
  const auto &      vertices = graph.GetVertices();
  BranchMeasurement m;
  m.StartVertex = path.front();
  m.EndVertex = path.back();
  m.Closed = m.StartVertex == m.EndVertex;
  m.StartType = EndTypeOf(degree[m.StartVertex]);
  m.EndType = EndTypeOf(degree[m.EndVertex]);
  // Distinct vertices: a closed path repeats its seam vertex at the end.
  const std::size_t count = m.Closed ? path.size() - 1 : path.size();
  m.NumberOfVertices = count;
  m.StartRadius = vertices[m.StartVertex].Radius;
  m.EndRadius = vertices[m.EndVertex].Radius;

  m.MinimumRadius = std::numeric_limits<double>::infinity();
  m.MaximumRadius = -std::numeric_limits<double>::infinity();
  double radiusSum = 0.0;
  for (std::size_t k = 0; k < count; ++k)
  {
    const double r = vertices[path[k]].Radius;
    m.MinimumRadius = std::min(m.MinimumRadius, r);
    m.MaximumRadius = std::max(m.MaximumRadius, r);
    radiusSum += r;
  }

  // Length and trapezoid radius integral over the edges.
  std::vector<double> edgeLength(path.size() - 1);
  double              radiusIntegral = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const auto & a = vertices[path[k - 1]];
    const auto & b = vertices[path[k]];
    edgeLength[k - 1] = a.Position.EuclideanDistanceTo(b.Position);
    m.Length += edgeLength[k - 1];
    radiusIntegral += edgeLength[k - 1] * 0.5 * (a.Radius + b.Radius);
  }
  m.MeanRadius = m.Length > 0.0 ? radiusIntegral / m.Length : radiusSum / static_cast<double>(count);

  // Curvature at the interior vertices p_i, 1 <= i < n; a closed branch
  // (p_n == p_0) also has p_0, whose previous vertex is p_{n-1}. Edge j joins
  // p_j and p_{j+1}.
  const std::size_t edges = edgeLength.size();
  double            weightedCurvature = 0.0;
  double            weightSum = 0.0;
  for (std::size_t i = m.Closed ? 0 : 1; i < edges; ++i)
  {
    const std::size_t before = (i == 0) ? edges - 1 : i - 1;
    double            kappa = 0.0;
    if (!DiscreteCurvature(vertices[path[before]].Position, vertices[path[i]].Position,
                           vertices[path[i + 1]].Position, kappa))
    {
      continue;
    }
    const double w = 0.5 * (edgeLength[before] + edgeLength[i]);
    weightedCurvature += w * kappa;
    weightSum += w;
    m.MaximumCurvature = std::max(m.MaximumCurvature, kappa);
  }
  m.MeanCurvature = weightSum > 0.0 ? weightedCurvature / weightSum : 0.0;

  // Chord and its orientation.
  const VectorType chord = vertices[m.EndVertex].Position - vertices[m.StartVertex].Position;
  m.ChordLength = m.Closed ? 0.0 : chord.GetNorm();
  if (m.ChordLength > 0.0)
  {
    m.Tortuosity = m.Length / m.ChordLength;
    m.ChordDirection = chord / m.ChordLength;
    const double c = std::min(1.0, std::abs(m.ChordDirection * unitAxis));
    m.AngleToReferenceAxis = std::acos(c) * 180.0 / Pi;
  }
  else
  {
    m.Tortuosity = std::numeric_limits<double>::quiet_NaN();
    m.ChordDirection.Fill(0.0);
    m.AngleToReferenceAxis = std::numeric_limits<double>::quiet_NaN();
  }
  return m;
}
} // namespace

std::ostream &
operator<<(std::ostream & os, BranchEndType type)
{
  switch (type)
  {
    case BranchEndType::Endpoint:
      return os << "Endpoint";
    case BranchEndType::Junction:
      return os << "Junction";
    case BranchEndType::Cycle:
      return os << "Cycle";
  }
  return os << "Unknown";
}

CenterlineGraphMeasurements::CenterlineGraphMeasurements()
{
  m_ReferenceAxis.Fill(0.0);
  m_ReferenceAxis[2] = 1.0;
}

void
CenterlineGraphMeasurements::VerifyPreconditions() const
{
  if (m_Graph.IsNull())
  {
    itkExceptionMacro("No graph: call SetGraph() before Compute().");
  }
  const double norm = m_ReferenceAxis.GetNorm();
  if (!(norm > 0.0) || !std::isfinite(norm))
  {
    itkExceptionMacro("ReferenceAxis must be non-zero and finite, got " << m_ReferenceAxis << ".");
  }
  const auto & vertices = m_Graph->GetVertices();
  for (std::size_t v = 0; v < vertices.size(); ++v)
  {
    const PointType & p = vertices[v].Position;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    {
      itkExceptionMacro("Vertex " << v << " has a non-finite position " << p << ".");
    }
  }
}

void
CenterlineGraphMeasurements::Compute()
{
  this->VerifyPreconditions();
  m_BranchMeasurements.clear();
  m_ComponentSummaries.clear();

  const GraphType & graph = *m_Graph;
  const auto &      vertices = graph.GetVertices();
  std::vector<std::size_t> degree(vertices.size(), 0);
  for (const auto & e : graph.GetEdges())
  {
    ++degree[e.first];
    ++degree[e.second];
  }
  std::size_t componentCount = 0;
  const auto  component = graph.GetConnectedComponents(&componentCount);
  const VectorType unitAxis = m_ReferenceAxis / m_ReferenceAxis.GetNorm();

  // Branches.
  const auto branches = graph.GetBranches();
  m_BranchMeasurements.reserve(branches.size());
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    BranchMeasurement m = MeasureOneBranch(graph, branches[b], degree, unitAxis);
    m.Id = b;
    m.ComponentId = component[branches[b].front()];
    m_BranchMeasurements.push_back(m);
  }

  // Components.
  m_ComponentSummaries.resize(componentCount);
  std::vector<std::map<int, std::size_t>> labelCounts(componentCount);
  std::vector<bool>                       seen(componentCount, false);
  for (std::size_t c = 0; c < componentCount; ++c)
  {
    m_ComponentSummaries[c].Id = c;
  }
  for (std::size_t v = 0; v < vertices.size(); ++v)
  {
    ComponentSummary & s = m_ComponentSummaries[component[v]];
    const PointType &  p = vertices[v].Position;
    ++s.NumberOfVertices;
    s.NumberOfEndpoints += degree[v] == 1;
    s.NumberOfJunctions += degree[v] >= 3;
    ++labelCounts[component[v]][vertices[v].Label];
    for (unsigned int d = 0; d < 3; ++d)
    {
      s.BoundingBoxMinimum[d] = seen[component[v]] ? std::min(s.BoundingBoxMinimum[d], p[d]) : p[d];
      s.BoundingBoxMaximum[d] = seen[component[v]] ? std::max(s.BoundingBoxMaximum[d], p[d]) : p[d];
    }
    seen[component[v]] = true;
  }
  for (const auto & e : graph.GetEdges())
  {
    ComponentSummary & s = m_ComponentSummaries[component[e.first]];
    const double       l = graph.GetEdgeLength(e);
    const double       r = 0.5 * (vertices[e.first].Radius + vertices[e.second].Radius);
    ++s.NumberOfEdges;
    s.TotalLength += l;
    s.Volume += Pi * r * r * l;
  }
  for (const auto & m : m_BranchMeasurements)
  {
    ++m_ComponentSummaries[m.ComponentId].NumberOfBranches;
  }
  for (std::size_t c = 0; c < componentCount; ++c)
  {
    ComponentSummary & s = m_ComponentSummaries[c];
    s.NumberOfCycles = s.NumberOfEdges + 1 - s.NumberOfVertices; // connected: E - V + 1 >= 0
    std::size_t best = 0;
    for (const auto & lc : labelCounts[c]) // increasing label, so ties keep the smallest
    {
      if (lc.second > best)
      {
        best = lc.second;
        s.Label = lc.first;
      }
    }
  }
  for (auto & m : m_BranchMeasurements)
  {
    m.Label = m_ComponentSummaries[m.ComponentId].Label;
  }
}

void
CenterlineGraphMeasurements::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Graph: " << m_Graph.GetPointer() << std::endl;
  os << indent << "ReferenceAxis: " << m_ReferenceAxis << std::endl;
  os << indent << "NumberOfBranchMeasurements: " << m_BranchMeasurements.size() << std::endl;
  os << indent << "NumberOfComponentSummaries: " << m_ComponentSummaries.size() << std::endl;
}

std::vector<BranchMeasurement>
MeasureBranches(const CenterlineGraph * graph, const Vector<double, 3> & referenceAxis)
{
  auto measurements = CenterlineGraphMeasurements::New();
  measurements->SetGraph(graph);
  measurements->SetReferenceAxis(referenceAxis);
  measurements->Compute();
  return measurements->GetBranchMeasurements();
}

std::vector<BranchMeasurement>
MeasureBranches(const CenterlineGraph * graph)
{
  auto measurements = CenterlineGraphMeasurements::New();
  measurements->SetGraph(graph);
  measurements->Compute();
  return measurements->GetBranchMeasurements();
}

std::vector<ComponentSummary>
SummarizeComponents(const CenterlineGraph * graph)
{
  auto measurements = CenterlineGraphMeasurements::New();
  measurements->SetGraph(graph);
  measurements->Compute();
  return measurements->GetComponentSummaries();
}
} // namespace itk
