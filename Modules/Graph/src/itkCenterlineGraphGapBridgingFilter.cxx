/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphGapBridgingFilter.h"
#include "itkDisjointSets.h"
#include "itkNearForeground.h"

#include "itkMath.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace itk
{
namespace
{
using GraphType = CenterlineGraph;
using IdType = GraphType::VertexIdType;
using PointType = GraphType::PointType;
using VectorType = PointType::VectorType;
using CellType = std::array<std::int64_t, 3>;

struct CellHash
{
  std::size_t
  operator()(const CellType & c) const noexcept
  {
    std::uint64_t h = 1469598103934665603ULL;
    for (const std::int64_t v : c)
    {
      h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ULL;
    }
    return static_cast<std::size_t>(h);
  }
};

/** Fixed-radius neighbour search on a uniform grid hash.
 *
 * A local grid rather than nanoflann: the Graph module depends on ITK only
 * (DESIGN.md), the queries are fixed-radius balls whose size is set by the tube
 * radius, so cells of about one search radius give O(1) cells per query, and
 * the answer is exact and independent of any tree-building order. */
class UniformGrid
{
public:
  UniformGrid(const GraphType::VertexContainer & vertices, double cellSize)
    : m_Vertices(vertices)
    , m_CellSize(cellSize)
  {
    m_Origin.Fill(0.0);
    if (!vertices.empty())
    {
      m_Origin = vertices[0].Position;
      for (const auto & v : vertices)
      {
        for (unsigned int d = 0; d < 3; ++d)
        {
          m_Origin[d] = std::min(m_Origin[d], v.Position[d]);
        }
      }
    }
    std::vector<std::pair<CellType, IdType>> keyed(vertices.size());
    for (IdType i = 0; i < vertices.size(); ++i)
    {
      keyed[i] = { this->Cell(vertices[i].Position), i };
    }
    std::sort(keyed.begin(), keyed.end());
    m_Ids.resize(keyed.size());
    for (std::size_t i = 0; i < keyed.size(); ++i)
    {
      m_Ids[i] = keyed[i].second;
      if (i == 0 || keyed[i].first != keyed[i - 1].first)
      {
        m_Cells.emplace(keyed[i].first, std::make_pair(i, i));
      }
      m_Cells[keyed[i].first].second = i + 1;
    }
  }

  /** Calls visit(id) for every vertex within `radius` of p (in no set order). */
  void
  Visit(const PointType & p, double radius, const std::function<void(IdType)> & visit) const
  {
    const double r2 = radius * radius;
    CellType     lo;
    CellType     hi;
    double       cells = 1.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      lo[d] = this->Coordinate(p[d] - radius, d);
      hi[d] = this->Coordinate(p[d] + radius, d);
      cells *= static_cast<double>(hi[d] - lo[d] + 1);
    }
    if (cells > static_cast<double>(m_Cells.size()))
    {
      // A ball larger than the occupied grid: scanning the cells is cheaper.
      for (const auto & cell : m_Cells)
      {
        this->VisitRange(cell.second, p, r2, visit);
      }
      return;
    }
    CellType c;
    for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
    {
      for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
      {
        for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
        {
          const auto it = m_Cells.find(c);
          if (it != m_Cells.end())
          {
            this->VisitRange(it->second, p, r2, visit);
          }
        }
      }
    }
  }

private:
  std::int64_t
  Coordinate(double x, unsigned int d) const
  {
    return static_cast<std::int64_t>(std::floor((x - m_Origin[d]) / m_CellSize));
  }
  CellType
  Cell(const PointType & p) const
  {
    return { this->Coordinate(p[0], 0), this->Coordinate(p[1], 1), this->Coordinate(p[2], 2) };
  }
  void
  VisitRange(const std::pair<std::size_t, std::size_t> & range,
             const PointType &                           p,
             double                                      r2,
             const std::function<void(IdType)> &         visit) const
  {
    for (std::size_t k = range.first; k < range.second; ++k)
    {
      if (m_Vertices[m_Ids[k]].Position.SquaredEuclideanDistanceTo(p) <= r2)
      {
        visit(m_Ids[k]);
      }
    }
  }

  const GraphType::VertexContainer &                                          m_Vertices;
  double                                                                      m_CellSize;
  PointType                                                                   m_Origin;
  std::vector<IdType>                                                         m_Ids;
  std::unordered_map<CellType, std::pair<std::size_t, std::size_t>, CellHash> m_Cells;
};

using DisjointSets = TubeVoteDetail::DisjointSets<IdType>;

/** Vertices whose distance from `source` along the graph is at most `limit`. */
std::unordered_set<IdType>
GeodesicBall(const GraphType::VertexContainer &         vertices,
             const std::vector<GraphType::VertexIdList> & adjacency,
             IdType                                     source,
             double                                     limit)
{
  std::unordered_map<IdType, double> distance{ { source, 0.0 } };
  using Item = std::pair<double, IdType>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  queue.emplace(0.0, source);
  std::unordered_set<IdType> done;
  while (!queue.empty())
  {
    const auto [dist, v] = queue.top();
    queue.pop();
    if (!done.insert(v).second)
    {
      continue;
    }
    for (const IdType w : adjacency[v])
    {
      const double nd = dist + vertices[v].Position.EuclideanDistanceTo(vertices[w].Position);
      if (nd > limit)
      {
        continue;
      }
      const auto it = distance.find(w);
      if (it == distance.end() || nd < it->second)
      {
        distance[w] = nd;
        queue.emplace(nd, w);
      }
    }
  }
  return done;
}
} // namespace

void
CenterlineGraphGapBridgingFilter::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_MaximumGapFactor > 0.0) || !std::isfinite(m_MaximumGapFactor))
  {
    itkExceptionMacro("MaximumGapFactor must be finite and > 0, got " << m_MaximumGapFactor << ".");
  }
  if (!(m_MaximumAngle >= 0.0 && m_MaximumAngle <= 180.0))
  {
    itkExceptionMacro("MaximumAngle must be in [0, 180] degrees, got " << m_MaximumAngle << ".");
  }
  if (!(m_EndpointPreferenceFactor >= 1.0) || !std::isfinite(m_EndpointPreferenceFactor))
  {
    itkExceptionMacro("EndpointPreferenceFactor must be finite and >= 1, got " << m_EndpointPreferenceFactor << ".");
  }
  if (m_DirectionSampleCount < 1)
  {
    itkExceptionMacro("DirectionSampleCount must be >= 1, got " << m_DirectionSampleCount << ".");
  }
}

void
CenterlineGraphGapBridgingFilter::GenerateData()
{
  this->CopyInputToOutput();
  GraphType *       output = this->GetOutput();
  const std::size_t n = output->GetNumberOfVertices();
  const auto &      vertices = output->GetVertices(); // positions never change here
  auto              adjacency = output->GetAdjacency();
  m_NumberOfBridges = 0;

  // Endpoint directions, from the input topology.
  const IdType            none = static_cast<IdType>(-1);
  std::vector<VectorType> direction(n, VectorType(0.0));
  std::vector<bool>       hasDirection(n, false);
  std::vector<IdType>     endpoints;
  for (IdType e = 0; e < n; ++e)
  {
    if (adjacency[e].size() != 1)
    {
      continue;
    }
    IdType previous = e;
    IdType current = adjacency[e][0];
    for (unsigned int step = 1; step < m_DirectionSampleCount && adjacency[current].size() == 2; ++step)
    {
      const IdType next = adjacency[current][0] == previous ? adjacency[current][1] : adjacency[current][0];
      previous = current;
      current = next;
    }
    VectorType d = vertices[e].Position - vertices[current].Position;
    const double norm = d.GetNorm();
    if (norm > 0.0 && vertices[e].Radius > 0.0)
    {
      direction[e] = d / norm;
      hasDirection[e] = true;
      endpoints.push_back(e);
    }
  }
  if (endpoints.empty())
  {
    this->UpdateProgress(1.0f);
    return;
  }

  // Cells of about one (median) search radius.
  std::vector<double> radii;
  radii.reserve(endpoints.size());
  for (const IdType e : endpoints)
  {
    radii.push_back(m_MaximumGapFactor * vertices[e].Radius);
  }
  std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
  const UniformGrid grid(vertices, radii[radii.size() / 2]);

  DisjointSets components(n);
  for (const auto & edge : output->GetEdges())
  {
    components.Union(edge.first, edge.second);
  }
  std::vector<unsigned int> degree(n);
  for (IdType v = 0; v < n; ++v)
  {
    degree[v] = static_cast<unsigned int>(adjacency[v].size());
  }
  const double cosMax = std::cos(m_MaximumAngle * Math::pi / 180.0);
  // Whether the angle between unit d and offset (of length len) is <= MaximumAngle.
  const auto within = [cosMax](const VectorType & d, const VectorType & offset, double len) {
    return len == 0.0 || d * offset >= cosMax * len;
  };

  struct Proposal
  {
    double distance;
    IdType endpoint;
    IdType target;
    bool   mutual{ false }; // the target is an end facing back (not part of the order)
    bool
    operator<(const Proposal & o) const
    {
      return std::tie(distance, endpoint, target) < std::tie(o.distance, o.endpoint, o.target);
    }
  };

  std::vector<std::pair<IdType, IdType>> bridges;
  // Ends already joined: those that made a bridge and those that a facing
  // end joined (a mutual pair is one bridge). An end that another end's
  // bridge merely reached goes on to close its own gap.
  std::vector<bool>                      joined(n, false);
  std::vector<IdType>                    active = endpoints;
  const MaskImageType *                  mask = this->GetForegroundMask();
  while (!active.empty())
  {
    std::vector<Proposal> proposals;
    for (const IdType e : active)
    {
      if (joined[e])
      {
        continue;
      }
      const double                 radius = m_MaximumGapFactor * vertices[e].Radius;
      const IdType                 ce = components.Find(e);
      std::unordered_set<IdType>   near;
      if (m_BridgeWithinComponent)
      {
        near = GeodesicBall(vertices, adjacency, e, 2.0 * radius);
      }
      Proposal best{ 0.0, e, none };
      Proposal bestMutual{ 0.0, e, none };
      Proposal bestEnd{ 0.0, e, none };
      grid.Visit(vertices[e].Position, radius, [&](IdType v) {
        if (v == e)
        {
          return;
        }
        if (components.Find(v) == ce && (!m_BridgeWithinComponent || near.count(v) > 0))
        {
          return;
        }
        const VectorType offset = vertices[v].Position - vertices[e].Position;
        const double     len = offset.GetNorm();
        if (!within(direction[e], offset, len))
        {
          return;
        }
        if (mask != nullptr && !TubeVoteDetail::SegmentNearForeground(mask, vertices[e].Position, vertices[v].Position))
        {
          return;
        }
        const Proposal candidate{ len, e, v };
        if (best.target == none || candidate < best)
        {
          best = candidate;
        }
        if (degree[v] == 1 && (bestEnd.target == none || candidate < bestEnd))
        {
          bestEnd = candidate;
        }
        if (degree[v] == 1 && hasDirection[v] && within(direction[v], -offset, len) &&
            (bestMutual.target == none || candidate < bestMutual))
        {
          bestMutual = candidate;
          bestMutual.mutual = true;
        }
      });
      if (bestMutual.target != none)
      {
        proposals.push_back(bestMutual);
      }
      else if (bestEnd.target != none && bestEnd.distance <= m_EndpointPreferenceFactor * best.distance)
      {
        proposals.push_back(bestEnd);
      }
      else if (best.target != none)
      {
        proposals.push_back(best);
      }
    }
    std::sort(proposals.begin(), proposals.end());

    std::vector<IdType> rejected;
    std::size_t         added = 0;
    for (const Proposal & p : proposals)
    {
      const IdType e = p.endpoint;
      const IdType v = p.target;
      if (joined[e])
      {
        continue; // already bridged (as the target of a mutual pair)
      }
      bool ok = components.Find(e) != components.Find(v);
      if (!ok && m_BridgeWithinComponent)
      {
        ok = GeodesicBall(vertices, adjacency, e, 2.0 * m_MaximumGapFactor * vertices[e].Radius).count(v) == 0;
      }
      if (!ok)
      {
        rejected.push_back(e);
        continue;
      }
      bridges.emplace_back(e, v);
      joined[e] = true;
      joined[v] = joined[v] || p.mutual;
      adjacency[e].push_back(v);
      adjacency[v].push_back(e);
      ++degree[e];
      ++degree[v];
      components.Union(e, v);
      ++m_NumberOfBridges;
      ++added;
    }
    if (added == 0)
    {
      break; // nothing added: the same proposals would come back
    }
    std::sort(rejected.begin(), rejected.end());
    active.swap(rejected);
  }
  this->AddBridges(bridges);
  this->UpdateProgress(1.0f);
}

void
CenterlineGraphGapBridgingFilter::AddBridges(const std::vector<std::pair<IdType, IdType>> & bridges)
{
  GraphType * output = this->GetOutput();
  double      spacing = 0.0;
  if (m_SubdivideBridges && !bridges.empty() && output->GetNumberOfEdges() > 0)
  {
    // The graph's own vertex spacing: the median edge length before the bridges.
    std::vector<double> lengths;
    lengths.reserve(output->GetNumberOfEdges());
    for (const auto & edge : output->GetEdges())
    {
      lengths.push_back(output->GetVertices()[edge.first].Position.EuclideanDistanceTo(output->GetVertices()[edge.second].Position));
    }
    std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
    spacing = lengths[lengths.size() / 2];
  }
  for (const auto & bridge : bridges)
  {
    // Copies: AddVertex may move the vertex container.
    const GraphType::Vertex a = output->GetVertices()[bridge.first];
    const GraphType::Vertex b = output->GetVertices()[bridge.second];
    const double            length = a.Position.EuclideanDistanceTo(b.Position);
    const auto              pieces = spacing > 0.0 ? std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(length / spacing - 1e-9))) : 1;
    IdType                  previous = bridge.first;
    for (std::size_t k = 1; k < pieces; ++k)
    {
      const double      t = static_cast<double>(k) / static_cast<double>(pieces);
      GraphType::Vertex w = t < 0.5 ? a : b;
      for (unsigned int d = 0; d < 3; ++d)
      {
        w.Position[d] = a.Position[d] + t * (b.Position[d] - a.Position[d]);
      }
      w.Radius = (1.0 - t) * a.Radius + t * b.Radius;
      const IdType id = output->AddVertex(w);
      output->AddEdge(previous, id);
      previous = id;
    }
    output->AddEdge(previous, bridge.second);
  }
}

void
CenterlineGraphGapBridgingFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumGapFactor: " << m_MaximumGapFactor << std::endl;
  os << indent << "MaximumAngle: " << m_MaximumAngle << std::endl;
  os << indent << "DirectionSampleCount: " << m_DirectionSampleCount << std::endl;
  os << indent << "BridgeWithinComponent: " << (m_BridgeWithinComponent ? "On" : "Off") << std::endl;
  os << indent << "SubdivideBridges: " << (m_SubdivideBridges ? "On" : "Off") << std::endl;
  os << indent << "EndpointPreferenceFactor: " << m_EndpointPreferenceFactor << std::endl;
  os << indent << "NumberOfBridges: " << m_NumberOfBridges << std::endl;
}
} // namespace itk
