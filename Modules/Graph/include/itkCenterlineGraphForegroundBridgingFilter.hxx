/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphForegroundBridgingFilter_hxx
#define itkCenterlineGraphForegroundBridgingFilter_hxx

#include "itkCenterlineGraphForegroundBridgingFilter.h"
#include "itkDisjointSets.h"
#include "itkForegroundVoxelSearch.h"
#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <tuple>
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
} // namespace ForegroundBridgingDetail

template <typename TMaskImage>
CenterlineGraphForegroundBridgingFilter<TMaskImage>::CenterlineGraphForegroundBridgingFilter()
{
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

  using Search = TubeVoteDetail::ForegroundVoxelSearch<MaskImageType>;
  using VoxelIndex = typename Search::IndexType;

  // One search from group g (groupOf[c] is the group of component c).
  auto search = [&](std::size_t g, const std::vector<std::size_t> & groupOf,
                    const std::vector<std::size_t> & members) -> Bridge {
    Search voxels(mask);
    // Seeds: the voxel of every vertex, then of points every half voxel
    // along the edges, each remembering the nearer end of its edge.
    std::vector<VoxelIndex>      seedVoxels;
    std::vector<double>          seedDistances;
    std::map<VoxelIndex, IdType> seedOrigin;
    auto                         addSeed = [&](const PointType & p, IdType origin) {
      VoxelIndex i;
      double     d = 0.0;
      if (voxels.FindSeedVoxel(p, i, d))
      {
        seedVoxels.push_back(i);
        seedDistances.push_back(d);
        seedOrigin.emplace(i, origin); // the first point that seeds a voxel names its vertex
      }
    };
    for (IdType v = 0; v < numberOfVertices; ++v)
    {
      if (groupOf[component[v]] == g)
      {
        addSeed(vertices[v].Position, v);
      }
    }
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
    Bridge bridge;
    if (seedVoxels.empty())
    {
      return bridge;
    }
    voxels.SetBox(seedVoxels, gap + maximumRadius + h);
    for (std::size_t i = 0; i < seedVoxels.size(); ++i)
    {
      voxels.AddSeed(seedVoxels[i], seedDistances[i]);
    }

    // The first voxel, in geodesic order, in the lumen of another group's
    // vertex (the nearest such vertex; ties: lower id).
    std::vector<std::pair<std::size_t, double>> matches;
    const nanoflann::SearchParams               params(32, 0.0F, false);
    const double                                searchRadius = maximumRadius + h;
    double                                      contact = 0.0;
    auto reachesAnotherGroup = [&](const VoxelIndex & index, double d) {
      const PointType x = voxels.Centre(index);
      tree.radiusSearch(x.GetDataPointer(), searchRadius * searchRadius, matches, params);
      double best = std::numeric_limits<double>::infinity();
      for (const auto & m : matches)
      {
        const IdType u = m.first;
        const double limit = std::max(vertices[u].Radius, h);
        if (groupOf[component[u]] != g && m.second <= limit * limit &&
            (m.second < best || (m.second == best && u < bridge.To)))
        {
          best = m.second;
          bridge.To = u;
        }
      }
      if (!std::isfinite(best))
      {
        return Search::Visit::Expand;
      }
      contact = d + std::sqrt(best);
      return Search::Visit::Stop;
    };
    VoxelIndex end{};
    if (voxels.Run(gap, reachesAnotherGroup, end))
    {
      bridge.Found = true;
      bridge.Length = contact;
      const auto path = voxels.TracePath(end);
      bridge.From = seedOrigin.at(path.front());
      for (const VoxelIndex & i : path)
      {
        bridge.Path.push_back(voxels.Centre(i));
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
