/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraph.h"

#include <algorithm>
#include <queue>

namespace itk
{
namespace
{
CenterlineGraph::EdgeType
MakeEdge(CenterlineGraph::VertexIdType a, CenterlineGraph::VertexIdType b)
{
  return a < b ? CenterlineGraph::EdgeType(a, b) : CenterlineGraph::EdgeType(b, a);
}
} // namespace

void
CenterlineGraph::CheckId(VertexIdType id) const
{
  if (id >= m_Vertices.size())
  {
    itkExceptionMacro("Vertex id " << id << " is out of range: the graph has " << m_Vertices.size()
                                   << " vertices.");
  }
}

void
CenterlineGraph::RebuildEdgeIndex()
{
  m_EdgeIndex.clear();
  m_EdgeIndex.reserve(m_Edges.size());
  for (std::size_t i = 0; i < m_Edges.size(); ++i)
  {
    m_EdgeIndex.emplace(m_Edges[i], i);
  }
}

CenterlineGraph::VertexIdType
CenterlineGraph::AddVertex(const Vertex & vertex)
{
  m_Vertices.push_back(vertex);
  this->Modified();
  return m_Vertices.size() - 1;
}

bool
CenterlineGraph::AddEdge(VertexIdType a, VertexIdType b)
{
  this->CheckId(a);
  this->CheckId(b);
  if (a == b)
  {
    return false;
  }
  const EdgeType edge = MakeEdge(a, b);
  if (!m_EdgeIndex.emplace(edge, m_Edges.size()).second)
  {
    return false;
  }
  m_Edges.push_back(edge);
  this->Modified();
  return true;
}

bool
CenterlineGraph::RemoveEdge(VertexIdType a, VertexIdType b)
{
  const auto it = m_EdgeIndex.find(MakeEdge(a, b));
  if (it == m_EdgeIndex.end())
  {
    return false;
  }
  const std::size_t slot = it->second;
  m_EdgeIndex.erase(it);
  if (slot + 1 != m_Edges.size())
  {
    m_Edges[slot] = m_Edges.back();
    m_EdgeIndex[m_Edges[slot]] = slot;
  }
  m_Edges.pop_back();
  this->Modified();
  return true;
}

bool
CenterlineGraph::HasEdge(VertexIdType a, VertexIdType b) const
{
  return m_EdgeIndex.find(MakeEdge(a, b)) != m_EdgeIndex.end();
}

const CenterlineGraph::Vertex &
CenterlineGraph::GetVertex(VertexIdType id) const
{
  this->CheckId(id);
  return m_Vertices[id];
}

void
CenterlineGraph::SetVertex(VertexIdType id, const Vertex & vertex)
{
  this->CheckId(id);
  m_Vertices[id] = vertex;
  this->Modified();
}

void
CenterlineGraph::RemoveVertices(const std::vector<bool> & remove)
{
  if (remove.size() != m_Vertices.size())
  {
    itkExceptionMacro("RemoveVertices: the mask has " << remove.size() << " entries but the graph has "
                                                      << m_Vertices.size() << " vertices.");
  }
  constexpr VertexIdType removed = static_cast<VertexIdType>(-1);
  std::vector<VertexIdType> newId(m_Vertices.size(), removed);
  VertexContainer           vertices;
  vertices.reserve(m_Vertices.size());
  for (VertexIdType i = 0; i < m_Vertices.size(); ++i)
  {
    if (!remove[i])
    {
      newId[i] = vertices.size();
      vertices.push_back(m_Vertices[i]);
    }
  }
  EdgeContainer edges;
  edges.reserve(m_Edges.size());
  for (const EdgeType & e : m_Edges)
  {
    if (newId[e.first] != removed && newId[e.second] != removed)
    {
      // The renumbering is monotone, so the pair stays ordered.
      edges.emplace_back(newId[e.first], newId[e.second]);
    }
  }
  m_Vertices.swap(vertices);
  m_Edges.swap(edges);
  this->RebuildEdgeIndex();
  this->Modified();
}

void
CenterlineGraph::Initialize()
{
  Superclass::Initialize();
  m_Vertices.clear();
  m_Edges.clear();
  m_EdgeIndex.clear();
}

void
CenterlineGraph::Graft(const DataObject * data)
{
  if (data == nullptr)
  {
    return;
  }
  const auto * other = dynamic_cast<const Self *>(data);
  if (other == nullptr)
  {
    itkExceptionMacro("Cannot graft a " << data->GetNameOfClass() << " onto a CenterlineGraph.");
  }
  this->DeepCopy(other);
}

void
CenterlineGraph::Append(const Self & other)
{
  const std::size_t offset = m_Vertices.size();
  for (const auto & v : other.m_Vertices)
  {
    this->AddVertex(v);
  }
  for (const auto & e : other.m_Edges)
  {
    this->AddEdge(e.first + offset, e.second + offset);
  }
}

void
CenterlineGraph::DeepCopy(const Self * other)
{
  if (other == nullptr)
  {
    itkExceptionMacro("DeepCopy: the source graph is null.");
  }
  if (other == this)
  {
    return;
  }
  m_Vertices = other->m_Vertices;
  m_Edges = other->m_Edges;
  m_EdgeIndex = other->m_EdgeIndex;
  this->Modified();
}

std::vector<CenterlineGraph::VertexIdList>
CenterlineGraph::GetAdjacency() const
{
  std::vector<VertexIdList> adjacency(m_Vertices.size());
  for (const EdgeType & e : m_Edges)
  {
    adjacency[e.first].push_back(e.second);
    adjacency[e.second].push_back(e.first);
  }
  for (VertexIdList & list : adjacency)
  {
    std::sort(list.begin(), list.end());
  }
  return adjacency;
}

unsigned int
CenterlineGraph::GetDegree(VertexIdType id) const
{
  this->CheckId(id);
  unsigned int degree = 0;
  for (const EdgeType & e : m_Edges)
  {
    degree += (e.first == id) + (e.second == id);
  }
  return degree;
}

std::vector<std::size_t>
CenterlineGraph::GetConnectedComponents(std::size_t * numberOfComponents) const
{
  constexpr std::size_t     unset = static_cast<std::size_t>(-1);
  std::vector<std::size_t>  component(m_Vertices.size(), unset);
  const auto                adjacency = this->GetAdjacency();
  std::size_t               count = 0;
  std::vector<VertexIdType> stack;
  for (VertexIdType seed = 0; seed < m_Vertices.size(); ++seed)
  {
    if (component[seed] != unset)
    {
      continue;
    }
    component[seed] = count;
    stack.assign(1, seed);
    while (!stack.empty())
    {
      const VertexIdType v = stack.back();
      stack.pop_back();
      for (const VertexIdType w : adjacency[v])
      {
        if (component[w] == unset)
        {
          component[w] = count;
          stack.push_back(w);
        }
      }
    }
    ++count;
  }
  if (numberOfComponents != nullptr)
  {
    *numberOfComponents = count;
  }
  return component;
}

std::size_t
CenterlineGraph::GetNumberOfComponents() const
{
  std::size_t count = 0;
  this->GetConnectedComponents(&count);
  return count;
}

CenterlineGraph::VertexIdList
CenterlineGraph::GetEndpoints() const
{
  std::vector<unsigned int> degree(m_Vertices.size(), 0);
  for (const EdgeType & e : m_Edges)
  {
    ++degree[e.first];
    ++degree[e.second];
  }
  VertexIdList result;
  for (VertexIdType i = 0; i < degree.size(); ++i)
  {
    if (degree[i] == 1)
    {
      result.push_back(i);
    }
  }
  return result;
}

CenterlineGraph::VertexIdList
CenterlineGraph::GetJunctions() const
{
  std::vector<unsigned int> degree(m_Vertices.size(), 0);
  for (const EdgeType & e : m_Edges)
  {
    ++degree[e.first];
    ++degree[e.second];
  }
  VertexIdList result;
  for (VertexIdType i = 0; i < degree.size(); ++i)
  {
    if (degree[i] >= 3)
    {
      result.push_back(i);
    }
  }
  return result;
}

std::size_t
CenterlineGraph::GetNumberOfCycles() const
{
  // E - V + C >= 0 for any simple graph.
  return m_Edges.size() + this->GetNumberOfComponents() - m_Vertices.size();
}

std::vector<CenterlineGraph::VertexIdList>
CenterlineGraph::GetBranches() const
{
  // Adjacency with edge slots, sorted by neighbour id, so that each edge can
  // be marked as walked.
  using Incidence = std::pair<VertexIdType, std::size_t>; // (neighbour, edge slot)
  std::vector<std::vector<Incidence>> incidence(m_Vertices.size());
  for (std::size_t k = 0; k < m_Edges.size(); ++k)
  {
    incidence[m_Edges[k].first].emplace_back(m_Edges[k].second, k);
    incidence[m_Edges[k].second].emplace_back(m_Edges[k].first, k);
  }
  for (auto & list : incidence)
  {
    std::sort(list.begin(), list.end());
  }
  std::vector<bool>         walked(m_Edges.size(), false);
  std::vector<VertexIdList> branches;

  // Follows the chain that leaves `start` through edge `slot` to `next`, until
  // it reaches a vertex of degree != 2 or comes back to `start`.
  const auto walk = [&](VertexIdType start, VertexIdType next, std::size_t slot) {
    VertexIdList branch{ start };
    walked[slot] = true;
    VertexIdType current = next;
    while (incidence[current].size() == 2 && current != start)
    {
      branch.push_back(current);
      const auto & inc = incidence[current];
      const Incidence & out = (inc[0].second == slot) ? inc[1] : inc[0];
      slot = out.second;
      walked[slot] = true;
      current = out.first;
    }
    branch.push_back(current);
    return branch;
  };

  for (VertexIdType v = 0; v < m_Vertices.size(); ++v)
  {
    if (incidence[v].size() == 2)
    {
      continue;
    }
    for (const Incidence & inc : incidence[v])
    {
      if (!walked[inc.second])
      {
        branches.push_back(walk(v, inc.first, inc.second));
      }
    }
  }
  // What is left are cycles made only of degree-2 vertices.
  for (VertexIdType v = 0; v < m_Vertices.size(); ++v)
  {
    if (incidence[v].size() == 2 && !walked[incidence[v][0].second])
    {
      branches.push_back(walk(v, incidence[v][0].first, incidence[v][0].second));
    }
  }
  return branches;
}

double
CenterlineGraph::GetPathLength(const VertexIdList & path) const
{
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
  {
    length += this->GetVertex(path[i - 1]).Position.EuclideanDistanceTo(this->GetVertex(path[i]).Position);
  }
  return length;
}

double
CenterlineGraph::GetEdgeLength(const EdgeType & edge) const
{
  return this->GetVertex(edge.first).Position.EuclideanDistanceTo(this->GetVertex(edge.second).Position);
}

double
CenterlineGraph::GetTotalLength() const
{
  double length = 0.0;
  for (const EdgeType & e : m_Edges)
  {
    length += m_Vertices[e.first].Position.EuclideanDistanceTo(m_Vertices[e.second].Position);
  }
  return length;
}

void
CenterlineGraph::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfVertices: " << m_Vertices.size() << std::endl;
  os << indent << "NumberOfEdges: " << m_Edges.size() << std::endl;
}
} // namespace itk
