/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraph_h
#define itkCenterlineGraph_h

#include "itkDataObject.h"
#include "itkObjectFactory.h"
#include "itkPoint.h"

#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace itk
{
/** \class CenterlineGraph
 * \brief An undirected centerline graph in physical space, with a radius at
 * every vertex.
 *
 * Vertices carry a position (double, physical coordinates of the image or
 * mesh they came from: LPS for ITK images), the local tube radius (same unit),
 * and the accumulation and confidence measured where the vertex was made, plus
 * an integer label (0 unless the caller tags components, e.g. per input label).
 * Edges are undirected and stored once, as (smaller id, larger id); self loops
 * and duplicate edges are never stored.
 *
 * Topology queries (degree, neighbours, connected components, branches) are
 * computed from the vertex and edge lists when asked; nothing derived is
 * cached, so the graph is always consistent after an edit. The only extra
 * state is an edge index (edge -> position in the edge list) kept in step with
 * the edge list, so that AddEdge, HasEdge and RemoveEdge take O(1) expected
 * time. RemoveEdge moves the last edge into the freed slot, so the edge order
 * may change; nothing here depends on it. GetDegree scans the edges: use
 * GetAdjacency() when you need the degree of many vertices.
 *
 * A *node* is a vertex whose degree is not 2 (endpoint: 1, junction: >= 3,
 * isolated: 0). A *branch* is a maximal chain of edges between two nodes; a
 * cycle without any node is one closed branch whose first and last vertex are
 * the same.
 *
 * This class uses no VTK or JSON; file formats live in the TubeVoteIO module.
 *
 * \sa ConfidenceToCenterlineGraphFilter
 * \ingroup TubeVoteGraph
 */
class CenterlineGraph : public DataObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CenterlineGraph);

  using Self = CenterlineGraph;
  using Superclass = DataObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  itkNewMacro(Self);
  itkTypeMacro(CenterlineGraph, DataObject);

  using PointType = Point<double, 3>;
  using VertexIdType = std::size_t;
  using EdgeType = std::pair<VertexIdType, VertexIdType>;
  using VertexIdList = std::vector<VertexIdType>;

  struct Vertex
  {
    PointType Position{ 0.0 };
    double    Radius{ 0.0 };
    double    Accumulation{ 0.0 };
    double    Confidence{ 0.0 };
    int       Label{ 0 };
  };
  using VertexContainer = std::vector<Vertex>;
  using EdgeContainer = std::vector<EdgeType>;

  /** Adds a vertex and returns its id (ids are 0, 1, 2, ... in order). */
  VertexIdType
  AddVertex(const Vertex & vertex);

  /** Adds the undirected edge {a, b}. Self loops and existing edges are
   * ignored (returns false); an out-of-range id throws. */
  bool
  AddEdge(VertexIdType a, VertexIdType b);

  /** Removes the edge {a, b} if present; returns whether it was there. */
  bool
  RemoveEdge(VertexIdType a, VertexIdType b);

  bool
  HasEdge(VertexIdType a, VertexIdType b) const;

  std::size_t
  GetNumberOfVertices() const
  {
    return m_Vertices.size();
  }
  std::size_t
  GetNumberOfEdges() const
  {
    return m_Edges.size();
  }

  const Vertex &
  GetVertex(VertexIdType id) const;
  void
  SetVertex(VertexIdType id, const Vertex & vertex);

  const VertexContainer &
  GetVertices() const
  {
    return m_Vertices;
  }
  const EdgeContainer &
  GetEdges() const
  {
    return m_Edges;
  }

  /** Removes every vertex i with remove[i] true, and the edges touching them.
   * The remaining vertices keep their order and are renumbered densely. */
  void
  RemoveVertices(const std::vector<bool> & remove);

  /** Removes everything. */
  void
  Initialize() override;

  /** Copies the contents of another CenterlineGraph (pipeline grafting). */
  void
  Graft(const DataObject * data) override;

  /** Appends the vertices and edges of another graph, its ids shifted by
   * the number of vertices already here (fields, Label included, kept):
   * the union of disjoint graphs, e.g. one per label of a label map. */
  void
  Append(const Self & other);

  /** Deep copy of another graph. */
  void
  DeepCopy(const Self * other);

  /** Adjacency lists, one per vertex, sorted by neighbour id. */
  std::vector<VertexIdList>
  GetAdjacency() const;

  unsigned int
  GetDegree(VertexIdType id) const;

  /** Component id of every vertex, numbered 0.. in order of first vertex. */
  std::vector<std::size_t>
  GetConnectedComponents(std::size_t * numberOfComponents = nullptr) const;

  std::size_t
  GetNumberOfComponents() const;

  /** Vertices of degree 1 / degree >= 3. */
  VertexIdList
  GetEndpoints() const;
  VertexIdList
  GetJunctions() const;

  /** The cyclomatic number E - V + C: the number of independent cycles. */
  std::size_t
  GetNumberOfCycles() const;

  /** Branches: maximal chains between nodes (see class comment), each as the
   * ordered list of its vertex ids. Deterministic order: nodes are visited in
   * increasing id and each of their unvisited edges, in increasing neighbour
   * id, starts a branch that begins at that node; then every remaining cycle
   * (no node on it) becomes one closed branch starting and ending at its
   * lowest vertex id, walked towards the lower of its two neighbours. Every
   * edge belongs to exactly one branch. Isolated vertices have no branch. */
  std::vector<VertexIdList>
  GetBranches() const;

  /** Sum of the edge lengths along a vertex path such as a branch (consecutive
   * vertices need not be joined by an edge; ids are checked). */
  double
  GetPathLength(const VertexIdList & path) const;

  /** Euclidean length of one edge, and the sum over all edges. */
  double
  GetEdgeLength(const EdgeType & edge) const;
  double
  GetTotalLength() const;

protected:
  CenterlineGraph() = default;
  ~CenterlineGraph() override = default;
  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  void
  CheckId(VertexIdType id) const;
  void
  RebuildEdgeIndex();

  /** Hash of an edge (a < b) for the edge index. */
  struct EdgeHash
  {
    std::size_t
    operator()(const EdgeType & e) const noexcept
    {
      const auto a = static_cast<std::uint64_t>(e.first);
      const auto b = static_cast<std::uint64_t>(e.second);
      return static_cast<std::size_t>((a * 0x9E3779B97F4A7C15ULL) ^ (b + 0x7F4A7C159E3779B9ULL + (a << 6) + (a >> 2)));
    }
  };

  VertexContainer                                   m_Vertices;
  EdgeContainer                                     m_Edges;
  std::unordered_map<EdgeType, std::size_t, EdgeHash> m_EdgeIndex;
};
} // namespace itk

#endif
