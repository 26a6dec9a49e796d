/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvGraphMetrics.h"
#include "tvMaskTools.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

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
Check(bool condition, const char * what, double value, const char * who = "EvaluateGraph")
{
  if (!condition)
  {
    std::ostringstream os;
    os << who << ": " << what << " (got " << value << ")";
    throw std::invalid_argument(os.str());
  }
}

/** A uniform grid over segments: each segment is listed in every cell its
 * bounding box touches. AnyWithin(p, d) answers "is some segment within d
 * of p" by looking at the cells of the box p +/- d. */
class SegmentGrid
{
public:
  SegmentGrid(std::vector<std::pair<Point3, Point3>> segments, double cell)
    : m_Segments(std::move(segments))
    , m_Cell(cell)
  {
    for (std::size_t k = 0; k < m_Segments.size(); ++k)
    {
      const auto lo = this->CellOf(Lower(m_Segments[k]));
      const auto hi = this->CellOf(Upper(m_Segments[k]));
      for (long long x = lo[0]; x <= hi[0]; ++x)
        for (long long y = lo[1]; y <= hi[1]; ++y)
          for (long long z = lo[2]; z <= hi[2]; ++z)
            m_Cells[Key(x, y, z)].push_back(k);
    }
  }

  bool
  AnyWithin(const Point3 & p, double d) const
  {
    Point3 a = p, b = p;
    for (unsigned i = 0; i < 3; ++i)
    {
      a[i] -= d;
      b[i] += d;
    }
    const auto lo = this->CellOf(a);
    const auto hi = this->CellOf(b);
    for (long long x = lo[0]; x <= hi[0]; ++x)
      for (long long y = lo[1]; y <= hi[1]; ++y)
        for (long long z = lo[2]; z <= hi[2]; ++z)
        {
          const auto it = m_Cells.find(Key(x, y, z));
          if (it == m_Cells.end())
            continue;
          for (std::size_t k : it->second)
          {
            if (PointSegmentDistance(p, m_Segments[k].first, m_Segments[k].second) <= d)
              return true;
          }
        }
    return false;
  }

private:
  static Point3
  Lower(const std::pair<Point3, Point3> & s)
  {
    Point3 p;
    for (unsigned i = 0; i < 3; ++i)
      p[i] = std::min(s.first[i], s.second[i]);
    return p;
  }
  static Point3
  Upper(const std::pair<Point3, Point3> & s)
  {
    Point3 p;
    for (unsigned i = 0; i < 3; ++i)
      p[i] = std::max(s.first[i], s.second[i]);
    return p;
  }
  std::array<long long, 3>
  CellOf(const Point3 & p) const
  {
    return { { static_cast<long long>(std::floor(p[0] / m_Cell)), static_cast<long long>(std::floor(p[1] / m_Cell)),
               static_cast<long long>(std::floor(p[2] / m_Cell)) } };
  }
  static std::uint64_t
  Key(long long x, long long y, long long z)
  {
    const auto h = [](long long v) { return static_cast<std::uint64_t>(v) & 0x1FFFFFu; };
    return (h(x) << 42) | (h(y) << 21) | h(z);
  }

  std::vector<std::pair<Point3, Point3>>                     m_Segments;
  double                                                     m_Cell;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> m_Cells;
};

/** Greedy one-to-one matching of truth points to graph points: pairs closer
 * than the truth point's limit, by increasing distance. Returns the count. */
std::size_t
GreedyMatch(const std::vector<Point3> & truth, const std::vector<double> & limit, const std::vector<Point3> & graph)
{
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t t = 0; t < truth.size(); ++t)
    for (std::size_t g = 0; g < graph.size(); ++g)
    {
      const double d = truth[t].EuclideanDistanceTo(graph[g]);
      if (d <= limit[t])
        pairs.emplace_back(d, t, g);
    }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> usedT(truth.size(), false), usedG(graph.size(), false);
  std::size_t       matched = 0;
  for (const auto & p : pairs)
  {
    if (!usedT[std::get<1>(p)] && !usedG[std::get<2>(p)])
    {
      usedT[std::get<1>(p)] = usedG[std::get<2>(p)] = true;
      ++matched;
    }
  }
  return matched;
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

TreeMetrics
EvaluateTree(const itk::CenterlineGraph & graph,
             const TubeTree &             truth,
             const TreeMetricOptions &    options,
             const MaskImageType *        mask)
{
  if (truth.GetNumberOfBranches() == 0)
  {
    throw std::invalid_argument("EvaluateTree: the truth tube tree is empty");
  }
  Check(options.VoxelSize > 0.0 && std::isfinite(options.VoxelSize), "VoxelSize must be positive", options.VoxelSize, "EvaluateTree");
  Check(options.Step >= 0.0 && std::isfinite(options.Step), "Step must be >= 0", options.Step, "EvaluateTree");
  Check(options.Tolerance >= 0.0, "Tolerance must be >= 0", options.Tolerance, "EvaluateTree");
  Check(options.MinimumTolerance >= 0.0, "MinimumTolerance must be >= 0", options.MinimumTolerance, "EvaluateTree");
  Check(options.MatchVoxels >= 0.0, "MatchVoxels must be >= 0", options.MatchVoxels, "EvaluateTree");
  Check(options.JunctionRadii >= 0.0, "JunctionRadii must be >= 0", options.JunctionRadii, "EvaluateTree");

  const double voxel = options.VoxelSize;
  TreeMetrics  m;
  m.VoxelSize = voxel;
  m.Step = options.Step > 0.0 ? options.Step : std::min(0.25 * truth.GetMinimumRadius(), 0.25 * voxel);
  const double toleranceFloor = options.MinimumTolerance * voxel;
  auto         limitOf = [&](double r) { return std::max(options.Tolerance * r, toleranceFloor); };

  const auto & vertices = graph.GetVertices();
  const auto & edges = graph.GetEdges();
  m.Components = graph.GetNumberOfComponents();
  m.MaskComponents = mask != nullptr ? CountConnectedComponents(mask) : 0;

  // Precision: graph samples against the truth axis.
  if (!vertices.empty())
  {
    std::vector<Point3> samples;
    for (const auto & v : vertices)
      samples.push_back(v.Position);
    for (const auto & e : edges)
    {
      const Point3 & a = vertices[e.first].Position;
      const Point3 & b = vertices[e.second].Position;
      const auto     n = static_cast<std::size_t>(std::ceil(a.EuclideanDistanceTo(b) / m.Step - 1e-9));
      for (std::size_t i = 1; i < n; ++i)
        samples.push_back(a + (b - a) * (static_cast<double>(i) / static_cast<double>(n)));
    }
    std::size_t matched = 0;
    const std::vector<AxisNode> nodes = truth.GetNodes();
    for (const auto & p : samples)
    {
      const AxisQuery q = truth.FindClosestAxisPoint(p);
      const bool      ok = q.Distance <= limitOf(q.Point.Radius);
      matched += ok ? 1 : 0;
      if (!ok)
      {
        double nearestJunction = std::numeric_limits<double>::infinity(), nearestEnd = nearestJunction;
        for (const AxisNode & node : nodes)
        {
          double & nearest = node.GetDegree() >= 3 ? nearestJunction : nearestEnd;
          nearest = std::min(nearest, q.Point.Position.EuclideanDistanceTo(node.Position));
        }
        ++m.FalseSamples[nearestJunction <= 3.0 * voxel ? 0 : nearestEnd <= 3.0 * voxel ? 1 : 2];
      }
    }
    m.NumberOfGraphSamples = samples.size();
    m.Precision = static_cast<double>(matched) / static_cast<double>(samples.size());
  }

  // Recall: truth samples against the graph's edges (grid) and isolated vertices.
  std::vector<std::pair<Point3, Point3>> segments;
  std::vector<bool>                      isolated(vertices.size(), true);
  for (const auto & e : edges)
  {
    segments.emplace_back(vertices[e.first].Position, vertices[e.second].Position);
    isolated[e.first] = isolated[e.second] = false;
  }
  for (std::size_t v = 0; v < vertices.size(); ++v)
    if (isolated[v])
      segments.emplace_back(vertices[v].Position, vertices[v].Position);
  const SegmentGrid                   grid(std::move(segments), std::max(limitOf(truth.GetMaximumRadius()), 4.0 * voxel));
  std::array<std::size_t, 4>          classRecalled{ { 0, 0, 0, 0 } };
  std::size_t                         recalled = 0;
  const std::vector<AxisNode>         nodes = truth.GetNodes();
  for (const AxisPoint & s : truth.SampleAxis(m.Step))
  {
    const double rv = s.Radius / voxel;
    std::size_t  c = 0;
    while (c < 3 && (c < 2 ? rv >= TreeMetrics::ClassBounds[c] : rv > TreeMetrics::ClassBounds[c]))
      ++c;
    const bool found = grid.AnyWithin(s.Position, limitOf(s.Radius));
    if (!found && c == 0)
    {
      // Where the thin class's misses lie: near a junction, near a free end,
      // or along a branch (3 voxels, Euclidean, from the truth node).
      double nearestJunction = std::numeric_limits<double>::infinity(), nearestEnd = nearestJunction;
      for (const AxisNode & node : nodes)
      {
        double & nearest = node.GetDegree() >= 3 ? nearestJunction : nearestEnd;
        nearest = std::min(nearest, s.Position.EuclideanDistanceTo(node.Position));
      }
      ++m.ThinMisses[nearestJunction <= 3.0 * voxel ? 0 : nearestEnd <= 3.0 * voxel ? 1 : 2];
    }
    ++m.NumberOfTruthSamples;
    ++m.ClassSamples[c];
    recalled += found ? 1 : 0;
    classRecalled[c] += found ? 1 : 0;
  }
  m.Recall = static_cast<double>(recalled) / static_cast<double>(m.NumberOfTruthSamples);
  for (std::size_t c = 0; c < 4; ++c)
  {
    m.ClassRecall[c] = m.ClassSamples[c] > 0 ? static_cast<double>(classRecalled[c]) / static_cast<double>(m.ClassSamples[c])
                                             : std::numeric_limits<double>::quiet_NaN();
  }
  m.F1 = m.Precision + m.Recall > 0.0 ? 2.0 * m.Precision * m.Recall / (m.Precision + m.Recall) : 0.0;

  // Truth nodes.
  std::vector<Point3> truthJunctions, truthEnds;
  std::vector<double> junctionLimit, endLimit;
  for (const AxisNode & node : truth.GetNodes())
  {
    const double matchFloor = options.MatchVoxels * voxel;
    if (node.GetDegree() >= 3)
    {
      truthJunctions.push_back(node.Position);
      junctionLimit.push_back(std::max(matchFloor, options.JunctionRadii * node.Radius));
    }
    else if (node.GetDegree() == 1)
    {
      truthEnds.push_back(node.Position);
      endLimit.push_back(std::max(matchFloor, node.Radius));
    }
  }
  m.TruthJunctions = truthJunctions.size();
  m.TruthEndpoints = truthEnds.size();

  // Junction clusters: single linkage within the larger local radius.
  const auto          junctionIds = graph.GetJunctions();
  std::vector<Point3> jp;
  std::vector<double> jr;
  for (const auto id : junctionIds)
  {
    const Point3 & p = vertices[id].Position;
    jp.push_back(p);
    jr.push_back(std::max(truth.FindClosestAxisPoint(p).Point.Radius, -truth.CanalDistance(p)));
  }
  std::vector<std::size_t> parent(jp.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](std::size_t i) {
    while (parent[i] != i)
      i = parent[i] = parent[parent[i]];
    return i;
  };
  for (std::size_t i = 0; i < jp.size(); ++i)
    for (std::size_t j = i + 1; j < jp.size(); ++j)
      if (jp[i].EuclideanDistanceTo(jp[j]) <= std::max(jr[i], jr[j]))
        parent[find(i)] = find(j);
  std::vector<Vector3>     sum(jp.size(), Vector3(0.0));
  std::vector<std::size_t> count(jp.size(), 0);
  for (std::size_t i = 0; i < jp.size(); ++i)
  {
    sum[find(i)] += jp[i].GetVectorFromOrigin();
    ++count[find(i)];
  }
  std::vector<Point3> clusters;
  for (std::size_t i = 0; i < jp.size(); ++i)
  {
    if (count[i] > 0)
    {
      Point3 c(0.0);
      clusters.push_back(c + sum[i] / static_cast<double>(count[i]));
    }
  }
  m.JunctionVertices = jp.size();
  m.Junctions = clusters.size();
  m.MatchedJunctions = GreedyMatch(truthJunctions, junctionLimit, clusters);

  // Free ends and tip distances.
  std::vector<Point3> graphEnds;
  for (const auto id : graph.GetEndpoints())
    graphEnds.push_back(vertices[id].Position);
  m.Endpoints = graphEnds.size();
  m.MatchedEndpoints = GreedyMatch(truthEnds, endLimit, graphEnds);
  if (graphEnds.empty())
  {
    m.TipMean = m.TipMax = std::numeric_limits<double>::infinity();
    m.TipWithin2 = 0.0;
  }
  else if (!truthEnds.empty())
  {
    double      total = 0.0;
    std::size_t within = 0;
    for (const Point3 & t : truthEnds)
    {
      double best = std::numeric_limits<double>::infinity();
      for (const Point3 & g : graphEnds)
        best = std::min(best, t.EuclideanDistanceTo(g));
      total += best;
      m.TipMax = std::max(m.TipMax, best);
      within += best <= 2.0 * voxel ? 1 : 0;
    }
    m.TipMean = total / static_cast<double>(truthEnds.size());
    m.TipWithin2 = static_cast<double>(within) / static_cast<double>(truthEnds.size());
  }
  return m;
}

std::string
FormatTreeMetrics(const TreeMetrics & m)
{
  std::ostringstream os;
  os << std::setprecision(6) << "f1 " << m.F1 << " precision " << m.Precision << " recall " << m.Recall
     << " recall_lt1.5 " << m.ClassRecall[0] << " recall_1.5_2.5 " << m.ClassRecall[1] << " recall_2.5_4 "
     << m.ClassRecall[2] << " recall_gt4 " << m.ClassRecall[3] << " components " << m.Components
     << " mask_components " << m.MaskComponents << " junctions " << m.Junctions << " truth_junctions "
     << m.TruthJunctions << " matched_junctions " << m.MatchedJunctions << " endpoints " << m.Endpoints
     << " truth_endpoints " << m.TruthEndpoints << " matched_endpoints " << m.MatchedEndpoints << " tip_mean "
     << m.TipMean << " tip_max " << m.TipMax << " tip_within2 " << m.TipWithin2;
  return os.str();
}

std::string
FormatTreeMetricsTable(const TreeMetrics & m)
{
  std::ostringstream os;
  os << std::fixed << std::setprecision(4);
  os << "voxel " << m.VoxelSize << " mm, step " << m.Step << " mm, " << m.NumberOfTruthSamples << " truth samples, "
     << m.NumberOfGraphSamples << " graph samples\n";
  os << "F1 " << m.F1 << "  precision " << m.Precision << "  recall " << m.Recall << "\n";
  os << "recall by truth radius (voxels):\n";
  const char * names[4] = { "  < 1.5    ", "  1.5-2.5  ", "  2.5-4    ", "  > 4      " };
  for (std::size_t c = 0; c < 4; ++c)
    os << names[c] << m.ClassRecall[c] << "  (" << m.ClassSamples[c] << " samples)\n";
  os << "thin misses: " << m.ThinMisses[0] << " near a junction, " << m.ThinMisses[1] << " near a free end, "
     << m.ThinMisses[2] << " along branches\n";
  os << "unmatched graph samples: " << m.FalseSamples[0] << " near a junction, " << m.FalseSamples[1]
     << " near a free end, " << m.FalseSamples[2] << " along branches (within 3 voxels of the truth node)\n";
  os << "components: graph " << m.Components << ", mask " << m.MaskComponents << "\n";
  os << "junctions: graph " << m.Junctions << " clustered (" << m.JunctionVertices << " vertices), truth "
     << m.TruthJunctions << ", matched " << m.MatchedJunctions << "\n";
  os << "endpoints: graph " << m.Endpoints << ", truth " << m.TruthEndpoints << ", matched " << m.MatchedEndpoints
     << "\n";
  os << "tips: mean " << m.TipMean << " mm, max " << m.TipMax << " mm, within 2 voxels " << m.TipWithin2 << "\n";
  return os.str();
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
