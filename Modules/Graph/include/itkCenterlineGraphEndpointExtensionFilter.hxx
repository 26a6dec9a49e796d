/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphEndpointExtensionFilter_hxx
#define itkCenterlineGraphEndpointExtensionFilter_hxx

#include "itkCenterlineGraphEndpointExtensionFilter.h"
#include "itkForegroundVoxelSearch.h"
#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

namespace itk
{
template <typename TMaskImage>
CenterlineGraphEndpointExtensionFilter<TMaskImage>::CenterlineGraphEndpointExtensionFilter()
{
}

template <typename TMaskImage>
void
CenterlineGraphEndpointExtensionFilter<TMaskImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_MaximumExtensionFactor > 0.0) || !std::isfinite(m_MaximumExtensionFactor))
  {
    itkExceptionMacro("MaximumExtensionFactor must be finite and > 0 (got " << m_MaximumExtensionFactor << ")");
  }
  if (m_DirectionSampleCount < 1)
  {
    itkExceptionMacro("DirectionSampleCount must be >= 1");
  }
}

template <typename TMaskImage>
void
CenterlineGraphEndpointExtensionFilter<TMaskImage>::GenerateData()
{
  using GraphType = CenterlineGraph;
  using IdType = GraphType::VertexIdType;
  using PointType = GraphType::PointType;
  using VectorType = PointType::VectorType;
  using Search = TubeVoteDetail::ForegroundVoxelSearch<MaskImageType>;
  using VoxelIndex = typename Search::IndexType;

  this->CopyInputToOutput();
  m_NumberOfExtendedEndpoints = 0;
  m_MeanExtension = 0.0;
  GraphType *                      graph = this->GetOutput();
  const MaskImageType *            mask = this->GetMaskImage();
  const GraphType::VertexContainer vertices = graph->GetVertices();
  const auto                       adjacency = graph->GetAdjacency();
  const std::size_t                numberOfVertices = vertices.size();
  const auto                       spacing = mask->GetSpacing();
  const double                     h = *std::max_element(spacing.Begin(), spacing.End());

  std::vector<IdType> ends;
  double              maximumRadius = 0.0;
  std::vector<double> coordinates(3 * numberOfVertices);
  for (IdType v = 0; v < numberOfVertices; ++v)
  {
    if (adjacency[v].size() == 1)
    {
      ends.push_back(v);
    }
    maximumRadius = std::max(maximumRadius, vertices[v].Radius);
    for (unsigned int k = 0; k < 3; ++k)
    {
      coordinates[3 * v + k] = vertices[v].Position[k];
    }
  }
  if (ends.empty())
  {
    return;
  }
  TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &coordinates };
  TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  struct Extension
  {
    bool      Found{ false };
    PointType End;
    double    EndRadius{ 0.0 };
  };
  std::vector<Extension> extensions(ends.size());

  auto extend = [&](std::size_t which) {
    const IdType e = ends[which];
    // e's branch, from e to the next node (or round to e on a closed chain).
    std::vector<IdType> branch{ e };
    for (IdType previous = e, current = adjacency[e][0];;)
    {
      branch.push_back(current);
      if (adjacency[current].size() != 2 || current == e)
      {
        break;
      }
      const IdType next = adjacency[current][0] == previous ? adjacency[current][1] : adjacency[current][0];
      previous = current;
      current = next;
    }
    const IdType back = branch[std::min<std::size_t>(m_DirectionSampleCount, branch.size() - 1)];
    VectorType   d = vertices[e].Position - vertices[back].Position;
    const double r = vertices[e].Radius;
    if (!(d.GetNorm() > 0.0) || !(r > 0.0))
    {
      return;
    }
    d.Normalize();
    const PointType & pe = vertices[e].Position;
    std::vector<IdType> own(branch);
    std::sort(own.begin(), own.end());

    Search     voxels(mask);
    VoxelIndex seed{};
    double     seedDistance = 0.0;
    if (!voxels.FindSeedVoxel(pe, seed, seedDistance))
    {
      return;
    }
    const double limit = m_MaximumExtensionFactor * r + 2.0 * h;
    voxels.SetBox({ seed }, limit + h);
    voxels.AddSeed(seed, seedDistance);

    // The reached voxels ahead of e, outside the lumen of other branches:
    // (along d, across d, on the mask's border).
    std::vector<std::tuple<double, double, bool>> reached;
    std::vector<std::pair<std::size_t, double>>   matches;
    const nanoflann::SearchParams                 params(32, 0.0F, false);
    bool                                          touchesAnotherBranch = false;
    auto visit = [&](const VoxelIndex & index, double) {
      const PointType  x = voxels.Centre(index);
      const VectorType ex = x - pe;
      const double     along = ex * d;
      if (along < -h)
      {
        return Search::Visit::Skip;
      }
      tree.radiusSearch(x.GetDataPointer(), maximumRadius * maximumRadius, matches, params);
      for (const auto & m : matches)
      {
        const double ru = vertices[m.first].Radius;
        if (m.second <= ru * ru && !std::binary_search(own.begin(), own.end(), m.first))
        {
          touchesAnotherBranch = true;
          return Search::Visit::Stop;
        }
      }
      reached.emplace_back(along, (ex - d * along).GetNorm(), voxels.IsOnRegionBorder(index));
      return Search::Visit::Expand;
    };
    VoxelIndex unused{};
    voxels.Run(limit, visit, unused);
    if (reached.empty() || touchesAnotherBranch)
    {
      return;
    }
    // f: farthest along d, then nearest the line.
    const auto tip = *std::min_element(reached.begin(), reached.end(), [](const auto & a, const auto & b) {
      return std::make_tuple(-std::get<0>(a), std::get<1>(a)) < std::make_tuple(-std::get<0>(b), std::get<1>(b));
    });
    // The mask's surface lies about half a voxel beyond its outermost voxel
    // centres, along d and across it (not at the image's edge, where the
    // tube is cut).
    const bool   cut = std::get<2>(tip);
    const double surface = cut ? 0.0 : 0.5 * h;
    const double tipAlong = std::get<0>(tip) + surface;
    // s: the length of the round end cap behind the tip.
    double s = 0.0;
    if (!cut)
    {
      for (double t = 0.5 * h; t <= tipAlong; t += 0.5 * h)
      {
        double width = 0.0;
        for (const auto & v : reached)
        {
          if (std::abs(std::get<0>(v) - (tipAlong - t)) <= 0.5 * h)
          {
            width = std::max(width, std::get<1>(v));
          }
        }
        if (width + surface < t)
        {
          break;
        }
        s = t;
      }
    }
    const double length = tipAlong - s;
    if (length < 0.25 * h)
    {
      return;
    }
    extensions[which].Found = true;
    extensions[which].End = pe + d * length;
    extensions[which].EndRadius = std::min(std::max(s, 0.5 * h), r);
  };

  auto threader = MultiThreaderBase::New();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(0, ends.size(), [&](SizeValueType i) { extend(i); }, nullptr);

  double total = 0.0;
  for (std::size_t i = 0; i < ends.size(); ++i)
  {
    if (!extensions[i].Found)
    {
      continue;
    }
    const IdType      e = ends[i];
    const PointType & pe = vertices[e].Position;
    const double      length = pe.EuclideanDistanceTo(extensions[i].End);
    const auto        steps = static_cast<std::size_t>(std::ceil(length / h));
    IdType            previous = e;
    for (std::size_t k = 1; k <= steps; ++k)
    {
      const double      t = static_cast<double>(k) / static_cast<double>(steps);
      GraphType::Vertex added;
      added.Position = pe + (extensions[i].End - pe) * t;
      added.Radius = vertices[e].Radius + (extensions[i].EndRadius - vertices[e].Radius) * t;
      added.Label = vertices[e].Label;
      const IdType id = graph->AddVertex(added);
      graph->AddEdge(previous, id);
      previous = id;
    }
    ++m_NumberOfExtendedEndpoints;
    total += length;
  }
  m_MeanExtension = m_NumberOfExtendedEndpoints > 0 ? total / static_cast<double>(m_NumberOfExtendedEndpoints) : 0.0;
}

template <typename TMaskImage>
void
CenterlineGraphEndpointExtensionFilter<TMaskImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumExtensionFactor: " << m_MaximumExtensionFactor << std::endl;
  os << indent << "DirectionSampleCount: " << m_DirectionSampleCount << std::endl;
  os << indent << "NumberOfExtendedEndpoints: " << m_NumberOfExtendedEndpoints << std::endl;
  os << indent << "MeanExtension: " << m_MeanExtension << std::endl;
}
} // namespace itk

#endif
