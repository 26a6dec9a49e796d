/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvGraphMetrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace tubevote
{
namespace testing
{
namespace
{
double
PointSegmentDistance(const Point3 & p, const Point3 & a, const Point3 & b)
{
  const Vector3 ab = b - a;
  const Vector3 ap = p - a;
  const double  len2 = ab.GetSquaredNorm();
  const double  t = len2 > 0.0 ? std::min(1.0, std::max(0.0, (ap * ab) / len2)) : 0.0;
  return (ap - ab * t).GetNorm();
}

void
Check(bool condition, const char * what, double value)
{
  if (!condition)
  {
    std::ostringstream os;
    os << "EvaluateGraph: " << what << " (got " << value << ")";
    throw std::invalid_argument(os.str());
  }
}
} // namespace

GraphMetrics
EvaluateGraph(const itk::CenterlineGraph & graph, const TubeTree & truth, const MetricOptions & options)
{
  if (truth.GetNumberOfBranches() == 0)
  {
    throw std::invalid_argument("EvaluateGraph: the truth tube tree is empty");
  }
  Check(options.Step >= 0.0 && std::isfinite(options.Step), "Step must be >= 0", options.Step);
  Check(options.Tolerance >= 0.0, "Tolerance must be >= 0", options.Tolerance);
  Check(options.EndMargin >= 0.0, "EndMargin must be >= 0", options.EndMargin);

  GraphMetrics m;
  m.Step = options.Step > 0.0 ? options.Step : 0.25 * truth.GetMinimumRadius();
  m.TruthLength = truth.GetTotalLength();

  const auto & vertices = graph.GetVertices();
  const auto & edges = graph.GetEdges();
  m.NumberOfVertices = vertices.size();
  m.NumberOfEdges = edges.size();
  m.NumberOfJunctions = graph.GetJunctions().size();
  m.NumberOfEndpoints = graph.GetEndpoints().size();
  m.NumberOfComponents = graph.GetNumberOfComponents();
  m.NumberOfCycles = graph.GetNumberOfCycles();
  m.GraphLength = graph.GetTotalLength();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (vertices.empty())
  {
    m.MeanDistance = m.MaxDistance = m.MeanRelativeRadiusError = nan;
  }
  else
  {
    // Graph samples: each vertex once, then the inside of each edge.
    std::vector<Point3> samples;
    for (const auto & v : vertices)
    {
      samples.push_back(v.Position);
    }
    for (const auto & e : edges)
    {
      const Point3 & a = vertices[e.first].Position;
      const Point3 & b = vertices[e.second].Position;
      const auto     n = static_cast<std::size_t>(std::ceil(a.EuclideanDistanceTo(b) / m.Step - 1e-9));
      for (std::size_t i = 1; i < n; ++i)
      {
        const double t = static_cast<double>(i) / static_cast<double>(n);
        samples.push_back(a + (b - a) * t);
      }
    }
    std::size_t matched = 0;
    double      sum = 0.0;
    for (const auto & p : samples)
    {
      const AxisQuery q = truth.FindClosestAxisPoint(p);
      sum += q.Distance;
      m.MaxDistance = std::max(m.MaxDistance, q.Distance);
      matched += q.Distance <= options.Tolerance * q.Point.Radius ? 1 : 0;
    }
    m.NumberOfGraphSamples = samples.size();
    m.Precision = static_cast<double>(matched) / static_cast<double>(samples.size());
    m.MeanDistance = sum / static_cast<double>(samples.size());

    double radiusError = 0.0;
    for (const auto & v : vertices)
    {
      const AxisQuery q = truth.FindClosestAxisPoint(v.Position);
      radiusError += std::abs(v.Radius - q.Point.Radius) / q.Point.Radius;
    }
    m.MeanRelativeRadiusError = radiusError / static_cast<double>(vertices.size());
  }

  // Recall: truth samples against the graph's edges (and isolated vertices).
  std::vector<bool> isolated(vertices.size(), true);
  for (const auto & e : edges)
  {
    isolated[e.first] = isolated[e.second] = false;
  }
  const std::vector<Point3> ends = truth.GetEndpoints();
  std::size_t               kept = 0, recalled = 0;
  for (const AxisPoint & s : truth.SampleAxis(m.Step))
  {
    bool nearEnd = false;
    for (const auto & e : ends)
    {
      nearEnd = nearEnd || s.Position.EuclideanDistanceTo(e) < options.EndMargin;
    }
    if (nearEnd)
    {
      continue;
    }
    ++kept;
    const double limit = options.Tolerance * s.Radius;
    bool         found = false;
    for (std::size_t k = 0; k < edges.size() && !found; ++k)
    {
      found = PointSegmentDistance(s.Position, vertices[edges[k].first].Position, vertices[edges[k].second].Position) <=
              limit;
    }
    for (std::size_t v = 0; v < vertices.size() && !found; ++v)
    {
      found = isolated[v] && s.Position.EuclideanDistanceTo(vertices[v].Position) <= limit;
    }
    recalled += found ? 1 : 0;
  }
  m.NumberOfTruthSamples = kept;
  m.Recall = kept > 0 ? static_cast<double>(recalled) / static_cast<double>(kept) : 0.0;
  return m;
}

itk::CenterlineGraph::Pointer
MakeGraphFromTree(const TubeTree & truth, double step, const Vector3 & offset)
{
  Check(step > 0.0 && std::isfinite(step), "MakeGraphFromTree step must be positive", step);
  using GraphType = itk::CenterlineGraph;
  auto                           graph = GraphType::New();
  const std::vector<AxisNode>    nodes = truth.GetNodes();
  std::vector<GraphType::VertexIdType> nodeVertex(nodes.size());
  auto                           add = [&](const Point3 & p, double r) {
    GraphType::Vertex v;
    v.Position = p + offset;
    v.Radius = r;
    return graph->AddVertex(v);
  };
  for (std::size_t n = 0; n < nodes.size(); ++n)
  {
    nodeVertex[n] = add(nodes[n].Position, nodes[n].Radius);
  }
  auto nodeOf = [&](std::size_t branch, bool last) {
    for (std::size_t n = 0; n < nodes.size(); ++n)
    {
      for (const auto & end : nodes[n].Ends)
      {
        if (end.first == branch && end.second == last)
        {
          return nodeVertex[n];
        }
      }
    }
    throw std::logic_error("MakeGraphFromTree: branch end without a node");
  };
  for (std::size_t b = 0; b < truth.GetNumberOfBranches(); ++b)
  {
    const double len = truth.GetBranchLength(b);
    const bool   closed = truth.GetBranches()[b].Closed;
    const auto   n = std::max<std::size_t>(closed ? 3 : 1, static_cast<std::size_t>(std::ceil(len / step - 1e-9)));
    GraphType::VertexIdType first = 0, previous = 0;
    for (std::size_t i = 0; i <= n; ++i)
    {
      GraphType::VertexIdType id;
      if (!closed && i == 0)
      {
        id = nodeOf(b, false);
      }
      else if (!closed && i == n)
      {
        id = nodeOf(b, true);
      }
      else if (closed && i == n)
      {
        id = first;
      }
      else
      {
        const AxisPoint a = truth.EvaluateBranch(b, len * static_cast<double>(i) / static_cast<double>(n));
        id = add(a.Position, a.Radius);
      }
      if (i == 0)
      {
        first = id;
      }
      else
      {
        graph->AddEdge(previous, id);
      }
      previous = id;
    }
  }
  return graph;
}

std::ostream &
operator<<(std::ostream & os, const GraphMetrics & m)
{
  os << "precision " << m.Precision << ", recall " << m.Recall << ", mean distance " << m.MeanDistance
     << " mm, max distance " << m.MaxDistance << " mm, radius error " << m.MeanRelativeRadiusError << ", "
     << m.NumberOfVertices << " vertices, " << m.NumberOfEdges << " edges, " << m.NumberOfJunctions << " junctions, "
     << m.NumberOfEndpoints << " endpoints, " << m.NumberOfComponents << " components, " << m.NumberOfCycles
     << " cycles";
  return os;
}

} // namespace testing
} // namespace tubevote
