/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphBranchRecoveryFilter_hxx
#define itkCenterlineGraphBranchRecoveryFilter_hxx

#include "itkCenterlineGraphBranchRecoveryFilter.h"
#include "itkDisjointSets.h"
#include "itkForegroundVoxelSearch.h"
#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <vector>

namespace itk
{
template <typename TMaskImage, typename TPointSet>
CenterlineGraphBranchRecoveryFilter<TMaskImage, TPointSet>::CenterlineGraphBranchRecoveryFilter()
{
  this->SetNumberOfRequiredInputs(3);
}

template <typename TMaskImage, typename TPointSet>
void
CenterlineGraphBranchRecoveryFilter<TMaskImage, TPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (this->GetSurfacePoints() == nullptr)
  {
    itkExceptionMacro("the surface points are not set");
  }
  if (!(m_CoverageFactor > 0.0) || !std::isfinite(m_CoverageFactor))
  {
    itkExceptionMacro("CoverageFactor must be finite and > 0 (got " << m_CoverageFactor << ")");
  }
  if (!(m_MinimumReach > 0.0) || !std::isfinite(m_MinimumReach))
  {
    itkExceptionMacro("MinimumReach must be finite and > 0 (got " << m_MinimumReach << ")");
  }
  if (m_MaximumNumberOfRounds < 1)
  {
    itkExceptionMacro("MaximumNumberOfRounds must be >= 1");
  }
}

template <typename TMaskImage, typename TPointSet>
void
CenterlineGraphBranchRecoveryFilter<TMaskImage, TPointSet>::GenerateData()
{
  using GraphType = CenterlineGraph;
  using IdType = GraphType::VertexIdType;
  using PointType = GraphType::PointType;
  using Search = TubeVoteDetail::ForegroundVoxelSearch<MaskImageType>;
  using VoxelIndex = typename Search::IndexType;

  this->CopyInputToOutput();
  m_NumberOfRecoveredBranches = 0;
  GraphType *           graph = this->GetOutput();
  const MaskImageType * mask = this->GetMaskImage();
  const auto            spacing = mask->GetSpacing();
  const double          h = *std::max_element(spacing.Begin(), spacing.End());

  // The surface points, in id order.
  const auto *        container = this->GetSurfacePoints()->GetPoints();
  std::vector<double> surface;
  surface.reserve(3 * container->Size());
  for (auto it = container->Begin(); it != container->End(); ++it)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      surface.push_back(static_cast<double>(it.Value()[k]));
    }
  }
  std::vector<std::size_t> candidates(surface.size() / 3);
  std::iota(candidates.begin(), candidates.end(), std::size_t{ 0 });

  auto threader = MultiThreaderBase::New();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());

  for (unsigned int round = 0; round < m_MaximumNumberOfRounds && !candidates.empty(); ++round)
  {
    const GraphType::VertexContainer vertices = graph->GetVertices();
    const auto                       adjacency = graph->GetAdjacency();
    if (vertices.empty())
    {
      return;
    }
    std::vector<double> coordinates(3 * vertices.size());
    double              maximumRadius = h;
    for (IdType v = 0; v < vertices.size(); ++v)
    {
      for (unsigned int k = 0; k < 3; ++k)
      {
        coordinates[3 * v + k] = vertices[v].Position[k];
      }
      maximumRadius = std::max(maximumRadius, vertices[v].Radius);
    }
    TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &coordinates };
    TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();

    // 1. Coverage: each candidate's nearest vertex and its reach beyond it.
    std::vector<IdType> nearest(candidates.size());
    std::vector<double> excess(candidates.size());
    threader->ParallelizeArray(
      0,
      candidates.size(),
      [&](SizeValueType i) {
        std::size_t index = 0;
        double      d2 = 0.0;
        tree.knnSearch(&surface[3 * candidates[i]], 1, &index, &d2);
        nearest[i] = index;
        const double d = std::sqrt(d2);
        const double r = std::max(vertices[index].Radius, h); // tips: radii shrink to the cap
        excess[i] = d <= m_CoverageFactor * r + h ? -1.0 : d - r;
      },
      nullptr);
    std::vector<std::size_t> uncovered; // positions in candidates, ascending ids
    for (std::size_t i = 0; i < candidates.size(); ++i)
    {
      if (excess[i] >= 0.0)
      {
        uncovered.push_back(i);
      }
    }
    if (uncovered.empty())
    {
      return;
    }

    // 2. Groups of uncovered points within 2 h of each other.
    std::vector<double> loose(3 * uncovered.size());
    for (std::size_t u = 0; u < uncovered.size(); ++u)
    {
      std::copy_n(&surface[3 * candidates[uncovered[u]]], 3, &loose[3 * u]);
    }
    TubeVoteDetail::FlatPointArrayAdaptor looseAdaptor{ &loose };
    TubeVoteDetail::FlatPointKdTree       looseTree(3, looseAdaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    looseTree.buildIndex();
    TubeVoteDetail::DisjointSets<std::size_t>   groups(uncovered.size());
    std::vector<std::pair<std::size_t, double>> matches;
    const nanoflann::SearchParams               params(32, 0.0F, false);
    for (std::size_t u = 0; u < uncovered.size(); ++u)
    {
      looseTree.radiusSearch(&loose[3 * u], 4.0 * h * h, matches, params);
      for (const auto & m : matches)
      {
        groups.Union(u, m.first);
      }
    }
    std::map<std::size_t, std::vector<std::size_t>> members; // root -> members (ascending)
    for (std::size_t u = 0; u < uncovered.size(); ++u)
    {
      members[groups.Find(u)].push_back(u);
    }

    // 3. The groups that reach far enough, by their lowest point id.
    struct Missing
    {
      std::vector<std::size_t> Members; // positions in `uncovered`
      std::size_t              Tip{ 0 };
      double                   Reach{ 0.0 };
      double                   ParentRadius{ 0.0 };
      std::vector<VoxelIndex>  Path;
      IdType                   Joint{ 0 };
      bool                     Found{ false };
    };
    std::vector<Missing> missing;
    for (auto & [root, list] : members)
    {
      std::size_t tip = list.front();
      for (const std::size_t u : list)
      {
        if (excess[uncovered[u]] > excess[uncovered[tip]])
        {
          tip = u;
        }
      }
      const double reach = excess[uncovered[tip]];
      const double parentRadius = vertices[nearest[uncovered[tip]]].Radius;
      if (reach >= m_MinimumReach * h && reach >= parentRadius)
      {
        missing.push_back({ std::move(list), tip, reach, parentRadius, {}, 0, false });
      }
    }
    std::sort(missing.begin(), missing.end(),
              [&](const Missing & a, const Missing & b) { return a.Members.front() < b.Members.front(); });
    if (missing.empty())
    {
      return;
    }

    // 4. Trace each from its farthest point to the lumen of the graph.
    threader->ParallelizeArray(
      0,
      missing.size(),
      [&](SizeValueType which) {
        Missing &       m = missing[which];
        const double *  t = &loose[3 * m.Tip];
        PointType       tip;
        tip[0] = t[0];
        tip[1] = t[1];
        tip[2] = t[2];
        Search     voxels(mask);
        VoxelIndex seed{};
        double     seedDistance = 0.0;
        if (!voxels.FindSeedVoxel(tip, seed, seedDistance))
        {
          return;
        }
        const double limit = 3.0 * (m.Reach + m.ParentRadius) + 4.0 * h;
        voxels.SetBox({ seed }, limit + h);
        voxels.AddSeed(seed, 0.0);
        std::vector<std::pair<std::size_t, double>> near;
        const nanoflann::SearchParams               nearParams(32, 0.0F, true);
        IdType                                      joint = 0;
        auto visit = [&](const VoxelIndex & index, double) {
          const PointType x = voxels.Centre(index);
          tree.radiusSearch(x.GetDataPointer(), maximumRadius * maximumRadius, near, nearParams);
          for (const auto & n : near) // nearest first
          {
            const double ru = std::max(vertices[n.first].Radius, h);
            if (n.second <= ru * ru)
            {
              joint = n.first;
              return Search::Visit::Stop;
            }
          }
          return Search::Visit::Expand;
        };
        VoxelIndex stop{};
        if (!voxels.Run(limit, visit, stop))
        {
          return;
        }
        m.Path = voxels.TracePath(stop); // tip ... lumen
        m.Path.pop_back();               // the lumen voxel: the joint takes its place
        m.Joint = joint;
        if (m.Path.empty() || adjacency[joint].size() == 1)
        {
          return; // beyond a free end: the tip extension's business
        }
        // As long as a side branch must be to pass the spur pruning.
        double length = voxels.Centre(m.Path.back()).EuclideanDistanceTo(vertices[joint].Position);
        for (std::size_t k = 1; k < m.Path.size(); ++k)
        {
          length += voxels.Centre(m.Path[k - 1]).EuclideanDistanceTo(voxels.Centre(m.Path[k]));
        }
        m.Found = length >= std::max(m_MinimumReach * h, m_MinimumLengthFactor * vertices[joint].Radius);
      },
      nullptr);

    // 5. Add them, in group order: tip ... joint.
    std::size_t added = 0;
    for (const Missing & m : missing)
    {
      if (!m.Found)
      {
        continue;
      }
      Search                 voxels(mask);
      std::vector<PointType> path;
      for (const VoxelIndex & v : m.Path)
      {
        path.push_back(voxels.Centre(v));
      }
      // Half-width: median distance of the group's points to the path.
      std::vector<double> widths;
      for (const std::size_t u : m.Members)
      {
        PointType p;
        for (unsigned int k = 0; k < 3; ++k)
        {
          p[k] = loose[3 * u + k];
        }
        double d = std::numeric_limits<double>::infinity();
        for (const PointType & q : path)
        {
          d = std::min(d, p.EuclideanDistanceTo(q));
        }
        widths.push_back(d);
      }
      std::nth_element(widths.begin(), widths.begin() + widths.size() / 2, widths.end());
      const double radius = std::min(std::max(widths[widths.size() / 2], 0.5 * h), std::max(m.ParentRadius, 0.5 * h));
      IdType       previous = m.Joint;
      for (auto q = path.rbegin(); q != path.rend(); ++q)
      {
        GraphType::Vertex vertex;
        vertex.Position = *q;
        vertex.Radius = radius;
        vertex.Label = vertices[m.Joint].Label;
        const IdType id = graph->AddVertex(vertex);
        graph->AddEdge(previous, id);
        previous = id;
      }
      ++added;
    }
    m_NumberOfRecoveredBranches += added;
    if (added == 0)
    {
      return;
    }
    // The next round looks again at the points still uncovered.
    std::vector<std::size_t> next;
    next.reserve(uncovered.size());
    for (const std::size_t u : uncovered)
    {
      next.push_back(candidates[u]);
    }
    candidates.swap(next);
  }
}

template <typename TMaskImage, typename TPointSet>
void
CenterlineGraphBranchRecoveryFilter<TMaskImage, TPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "CoverageFactor: " << m_CoverageFactor << std::endl;
  os << indent << "MinimumReach: " << m_MinimumReach << std::endl;
  os << indent << "MaximumNumberOfRounds: " << m_MaximumNumberOfRounds << std::endl;
  os << indent << "MinimumLengthFactor: " << m_MinimumLengthFactor << std::endl;
  os << indent << "NumberOfRecoveredBranches: " << m_NumberOfRecoveredBranches << std::endl;
}
} // namespace itk

#endif
