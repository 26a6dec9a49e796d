/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphForegroundBridgingFilter_hxx
#define itkCenterlineGraphForegroundBridgingFilter_hxx

#include "itkCenterlineGraphForegroundBridgingFilter.h"
#include "itkDisjointSets.h"
#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace itk
{
namespace ForegroundBridgingDetail
{
using GraphType = CenterlineGraph;
using IdType = GraphType::VertexIdType;
using PointType = GraphType::PointType;

/** One proposed bridge: from vertex From (of the searching group) along Path
 * (voxel centres, from the seed voxel to the contact voxel) to vertex To. */
struct Bridge
{
  bool                   Found{ false };
  double                 Length{ 0.0 };
  IdType                 From{ 0 };
  IdType                 To{ 0 };
  std::vector<PointType> Path;
};

/** The 26 neighbour offsets of a voxel and their physical lengths. */
struct Neighbourhood
{
  std::array<std::array<int, 3>, 26> Offsets{};
  std::array<double, 26>             Lengths{};

  template <typename TSpacing>
  explicit Neighbourhood(const TSpacing & spacing)
  {
    unsigned int k = 0;
    for (int z = -1; z <= 1; ++z)
    {
      for (int y = -1; y <= 1; ++y)
      {
        for (int x = -1; x <= 1; ++x)
        {
          if (x == 0 && y == 0 && z == 0)
          {
            continue;
          }
          Offsets[k] = { x, y, z };
          Lengths[k] = std::sqrt(std::pow(x * spacing[0], 2) + std::pow(y * spacing[1], 2) + std::pow(z * spacing[2], 2));
          ++k;
        }
      }
    }
  }
};
} // namespace ForegroundBridgingDetail

template <typename TMaskImage>
CenterlineGraphForegroundBridgingFilter<TMaskImage>::CenterlineGraphForegroundBridgingFilter()
{
  this->SetNumberOfRequiredInputs(2);
}

template <typename TMaskImage>
double
CenterlineGraphForegroundBridgingFilter<TMaskImage>::GetEffectiveMaximumGapLength() const
{
  if (m_MaximumGapLength > 0.0)
  {
    return m_MaximumGapLength;
  }
  const MaskImageType * mask = this->GetMaskImage();
  if (mask == nullptr)
  {
    return 0.0;
  }
  const auto spacing = mask->GetSpacing();
  return 20.0 * *std::max_element(spacing.Begin(), spacing.End());
}

template <typename TMaskImage>
void
CenterlineGraphForegroundBridgingFilter<TMaskImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (this->GetMaskImage() == nullptr)
  {
    itkExceptionMacro("the foreground mask is not set");
  }
  if (!(m_MaximumGapLength >= 0.0) || !std::isfinite(m_MaximumGapLength))
  {
    itkExceptionMacro("MaximumGapLength must be finite and >= 0 (got " << m_MaximumGapLength << ")");
  }
}

template <typename TMaskImage>
void
CenterlineGraphForegroundBridgingFilter<TMaskImage>::GenerateData()
{
  using namespace ForegroundBridgingDetail;
  this->CopyInputToOutput();
  m_NumberOfBridges = 0;
  m_NumberOfBridgeVertices = 0;

  GraphType *           graph = this->GetOutput();
  const MaskImageType * mask = this->GetMaskImage();
  std::size_t           numberOfComponents = 0;
  const auto            component = graph->GetConnectedComponents(&numberOfComponents);
  if (numberOfComponents <= 1)
  {
    return;
  }

  // The original graph: vertices, edges and components stay fixed through
  // the rounds; bridges only add vertices that are neither seeds nor targets.
  const std::size_t         numberOfVertices = graph->GetNumberOfVertices();
  const GraphType::VertexContainer vertices = graph->GetVertices();
  const GraphType::EdgeContainer   edges = graph->GetEdges();
  std::vector<std::vector<std::size_t>> edgesOfComponent(numberOfComponents);
  for (std::size_t e = 0; e < edges.size(); ++e)
  {
    edgesOfComponent[component[edges[e].first]].push_back(e);
  }

  const auto   spacing = mask->GetSpacing();
  const double h = *std::max_element(spacing.Begin(), spacing.End());
  const double hMin = *std::min_element(spacing.Begin(), spacing.End());
  const double gap = this->GetEffectiveMaximumGapLength();
  double       maximumRadius = 0.0;
  std::vector<double> coordinates(3 * numberOfVertices);
  for (std::size_t v = 0; v < numberOfVertices; ++v)
  {
    maximumRadius = std::max(maximumRadius, vertices[v].Radius);
    for (unsigned int k = 0; k < 3; ++k)
    {
      coordinates[3 * v + k] = vertices[v].Position[k];
    }
  }
  TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &coordinates };
  TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  const Neighbourhood neighbourhood(spacing);
  const auto          maskRegion = mask->GetBufferedRegion();
  const auto *        maskBuffer = mask->GetBufferPointer();
  const auto          maskStart = maskRegion.GetIndex();
  const auto          maskSize = maskRegion.GetSize();
  using MaskPixel = typename MaskImageType::PixelType;
  auto isForeground = [&](const IndexValueType i[3]) {
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (i[k] < maskStart[k] || i[k] >= maskStart[k] + static_cast<IndexValueType>(maskSize[k]))
      {
        return false;
      }
    }
    const auto offset = static_cast<std::size_t>(i[0] - maskStart[0]) +
                        maskSize[0] * (static_cast<std::size_t>(i[1] - maskStart[1]) +
                                       maskSize[1] * static_cast<std::size_t>(i[2] - maskStart[2]));
    return maskBuffer[offset] != MaskPixel{};
  };
  auto voxelCentre = [&](const IndexValueType i[3]) {
    typename MaskImageType::IndexType index;
    index[0] = i[0];
    index[1] = i[1];
    index[2] = i[2];
    PointType p;
    mask->TransformIndexToPhysicalPoint(index, p);
    return p;
  };

  // One search from group g (groupOf[c] is the group of component c).
  auto search = [&](std::size_t g, const std::vector<std::size_t> & groupOf,
                    const std::vector<std::size_t> & members) -> Bridge {
    // Seeds: the voxel of every vertex and of points every half voxel along
    // the edges, each remembering the nearer end of its edge.
    struct Seed
    {
      std::array<IndexValueType, 3> Index;
      double                        Distance;
      IdType                        Origin;
    };
    std::vector<Seed> seeds;
    auto addSeed = [&](const PointType & p, IdType origin) {
      const auto continuous = mask->template TransformPhysicalPointToContinuousIndex<double>(p);
      IndexValueType centre[3];
      for (unsigned int k = 0; k < 3; ++k)
      {
        centre[k] = static_cast<IndexValueType>(std::floor(continuous[k] + 0.5));
      }
      if (isForeground(centre))
      {
        seeds.push_back({ { centre[0], centre[1], centre[2] }, voxelCentre(centre).EuclideanDistanceTo(p), origin });
        return;
      }
      double         best = std::numeric_limits<double>::infinity();
      IndexValueType bestIndex[3] = { 0, 0, 0 };
      for (const auto & o : neighbourhood.Offsets)
      {
        const IndexValueType n[3] = { centre[0] + o[0], centre[1] + o[1], centre[2] + o[2] };
        if (isForeground(n))
        {
          const double d = voxelCentre(n).EuclideanDistanceTo(p);
          if (d < best)
          {
            best = d;
            std::copy(n, n + 3, bestIndex);
          }
        }
      }
      if (std::isfinite(best))
      {
        seeds.push_back({ { bestIndex[0], bestIndex[1], bestIndex[2] }, best, origin });
      }
    };
    for (const std::size_t c : members)
    {
      for (const std::size_t e : edgesOfComponent[c])
      {
        const IdType    a = edges[e].first, b = edges[e].second;
        const PointType pa = vertices[a].Position, pb = vertices[b].Position;
        const auto      n = static_cast<std::size_t>(std::ceil(pa.EuclideanDistanceTo(pb) / (0.5 * hMin)));
        for (std::size_t i = 1; i < n; ++i)
        {
          const double t = static_cast<double>(i) / static_cast<double>(n);
          addSeed(pa + (pb - pa) * t, t < 0.5 ? a : b);
        }
      }
    }
    for (IdType v = 0; v < numberOfVertices; ++v)
    {
      if (groupOf[component[v]] == g)
      {
        addSeed(vertices[v].Position, v);
      }
    }
    Bridge bridge;
    if (seeds.empty())
    {
      return bridge;
    }

    // The search box: the seeds' box grown by the gap and the largest radius.
    IndexValueType lo[3], hi[3];
    for (unsigned int k = 0; k < 3; ++k)
    {
      lo[k] = std::numeric_limits<IndexValueType>::max();
      hi[k] = std::numeric_limits<IndexValueType>::lowest();
    }
    for (const Seed & s : seeds)
    {
      for (unsigned int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], s.Index[k]);
        hi[k] = std::max(hi[k], s.Index[k]);
      }
    }
    std::size_t dims[3];
    for (unsigned int k = 0; k < 3; ++k)
    {
      const auto pad = static_cast<IndexValueType>(std::ceil((gap + maximumRadius + h) / spacing[k]));
      lo[k] = std::max(lo[k] - pad, maskStart[k]);
      hi[k] = std::min(hi[k] + pad, maskStart[k] + static_cast<IndexValueType>(maskSize[k]) - 1);
      dims[k] = static_cast<std::size_t>(hi[k] - lo[k] + 1);
    }
    const std::size_t  boxSize = dims[0] * dims[1] * dims[2];
    std::vector<float> distance(boxSize, std::numeric_limits<float>::infinity());
    constexpr std::uint8_t Seeded = 26;
    std::vector<std::uint8_t> predecessor(boxSize, Seeded);
    std::unordered_map<std::size_t, IdType> seedOrigin;
    auto linear = [&](const IndexValueType i[3]) {
      return static_cast<std::size_t>(i[0] - lo[0]) +
             dims[0] * (static_cast<std::size_t>(i[1] - lo[1]) + dims[1] * static_cast<std::size_t>(i[2] - lo[2]));
    };
    auto unlinear = [&](std::size_t l, IndexValueType i[3]) {
      i[0] = lo[0] + static_cast<IndexValueType>(l % dims[0]);
      i[1] = lo[1] + static_cast<IndexValueType>((l / dims[0]) % dims[1]);
      i[2] = lo[2] + static_cast<IndexValueType>(l / (dims[0] * dims[1]));
    };
    using QueueEntry = std::pair<double, std::size_t>;
    std::priority_queue<QueueEntry, std::vector<QueueEntry>, std::greater<QueueEntry>> queue;
    for (const Seed & s : seeds)
    {
      const std::size_t l = linear(s.Index.data());
      const auto        d = static_cast<float>(s.Distance);
      if (d < distance[l] || (d == distance[l] && s.Origin < seedOrigin[l]))
      {
        distance[l] = d;
        seedOrigin[l] = s.Origin;
        queue.emplace(d, l);
      }
    }

    std::vector<std::pair<std::size_t, double>> matches;
    const nanoflann::SearchParams               params(32, 0.0F, false);
    const double searchRadius = maximumRadius + h;
    while (!queue.empty())
    {
      const auto [d, l] = queue.top();
      queue.pop();
      if (d > static_cast<double>(distance[l]))
      {
        continue; // stale entry
      }
      if (d > gap)
      {
        break;
      }
      IndexValueType index[3];
      unlinear(l, index);
      const PointType x = voxelCentre(index);
      tree.radiusSearch(x.GetDataPointer(), searchRadius * searchRadius, matches, params);
      double best = std::numeric_limits<double>::infinity();
      IdType target = 0;
      for (const auto & m : matches)
      {
        const IdType u = m.first;
        if (groupOf[component[u]] == g)
        {
          continue;
        }
        const double limit = std::max(vertices[u].Radius, h);
        if (m.second <= limit * limit && (m.second < best || (m.second == best && u < target)))
        {
          best = m.second;
          target = u;
        }
      }
      if (std::isfinite(best))
      {
        bridge.Found = true;
        bridge.To = target;
        bridge.Length = d + std::sqrt(best);
        std::size_t current = l;
        while (predecessor[current] != Seeded)
        {
          IndexValueType i[3];
          unlinear(current, i);
          bridge.Path.push_back(voxelCentre(i));
          const auto & o = neighbourhood.Offsets[predecessor[current]];
          const IndexValueType p[3] = { i[0] - o[0], i[1] - o[1], i[2] - o[2] };
          current = linear(p);
        }
        IndexValueType i[3];
        unlinear(current, i);
        bridge.Path.push_back(voxelCentre(i));
        bridge.From = seedOrigin[current];
        std::reverse(bridge.Path.begin(), bridge.Path.end());
        return bridge;
      }
      for (unsigned int k = 0; k < 26; ++k)
      {
        const auto &         o = neighbourhood.Offsets[k];
        const IndexValueType n[3] = { index[0] + o[0], index[1] + o[1], index[2] + o[2] };
        if (n[0] < lo[0] || n[0] > hi[0] || n[1] < lo[1] || n[1] > hi[1] || n[2] < lo[2] || n[2] > hi[2] ||
            !isForeground(n))
        {
          continue;
        }
        const std::size_t nl = linear(n);
        const double      nd = d + neighbourhood.Lengths[k];
        if (nd < static_cast<double>(distance[nl]))
        {
          distance[nl] = static_cast<float>(nd);
          predecessor[nl] = static_cast<std::uint8_t>(k);
          queue.emplace(static_cast<double>(distance[nl]), nl);
        }
      }
    }
    return bridge;
  };

  TubeVoteDetail::DisjointSets<std::size_t> sets(numberOfComponents);
  auto threader = MultiThreaderBase::New();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  for (;;)
  {
    // The groups of this round, by their root component; the group with the
    // most vertices (ties: lower root) does not search, the others do.
    std::vector<std::size_t> groupOf(numberOfComponents);
    std::map<std::size_t, std::vector<std::size_t>> members;
    std::map<std::size_t, std::size_t>              size;
    for (std::size_t c = 0; c < numberOfComponents; ++c)
    {
      groupOf[c] = sets.Find(c);
      members[groupOf[c]].push_back(c);
    }
    if (members.size() <= 1)
    {
      break;
    }
    for (IdType v = 0; v < numberOfVertices; ++v)
    {
      ++size[groupOf[component[v]]];
    }
    std::size_t largest = members.begin()->first;
    for (const auto & entry : size)
    {
      if (entry.second > size[largest])
      {
        largest = entry.first;
      }
    }
    std::vector<std::size_t> searching;
    for (const auto & entry : members)
    {
      if (entry.first != largest)
      {
        searching.push_back(entry.first);
      }
    }
    std::vector<Bridge> proposals(searching.size());
    threader->ParallelizeArray(
      0,
      searching.size(),
      [&](SizeValueType i) { proposals[i] = search(searching[i], groupOf, members.at(searching[i])); },
      nullptr);

    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < proposals.size(); ++i)
    {
      if (proposals[i].Found)
      {
        order.push_back(i);
      }
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return std::make_tuple(proposals[a].Length, proposals[a].From, proposals[a].To) <
             std::make_tuple(proposals[b].Length, proposals[b].From, proposals[b].To);
    });
    std::size_t accepted = 0;
    for (const std::size_t i : order)
    {
      const Bridge & b = proposals[i];
      if (sets.Find(component[b.From]) == sets.Find(component[b.To]))
      {
        continue;
      }
      sets.Union(component[b.From], component[b.To]);
      ++accepted;
      ++m_NumberOfBridges;
      // The chain a -> path voxels at least h apart -> u.
      IdType    previous = b.From;
      PointType last = vertices[b.From].Position;
      for (const PointType & p : b.Path)
      {
        if (p.EuclideanDistanceTo(last) < h || p.EuclideanDistanceTo(vertices[b.To].Position) < h)
        {
          continue;
        }
        GraphType::Vertex added;
        added.Position = p;
        added.Radius = vertices[b.From].Radius;
        added.Label = vertices[b.From].Label;
        const IdType id = graph->AddVertex(added);
        graph->AddEdge(previous, id);
        previous = id;
        last = p;
        ++m_NumberOfBridgeVertices;
      }
      graph->AddEdge(previous, b.To);
    }
    if (accepted == 0)
    {
      break;
    }
  }
}

template <typename TMaskImage>
void
CenterlineGraphForegroundBridgingFilter<TMaskImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumGapLength: " << m_MaximumGapLength << std::endl;
  os << indent << "NumberOfBridges: " << m_NumberOfBridges << std::endl;
  os << indent << "NumberOfBridgeVertices: " << m_NumberOfBridgeVertices << std::endl;
}
} // namespace itk

#endif
