/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphForegroundCenteringFilter_hxx
#define itkCenterlineGraphForegroundCenteringFilter_hxx

#include "itkCenterlineGraphForegroundCenteringFilter.h"
#include "itkForegroundVoxelSearch.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace itk
{
template <typename TMaskImage>
CenterlineGraphForegroundCenteringFilter<TMaskImage>::CenterlineGraphForegroundCenteringFilter()
{
}

template <typename TMaskImage>
void
CenterlineGraphForegroundCenteringFilter<TMaskImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_MaximumRadius > 0.0) || !std::isfinite(m_MaximumRadius))
  {
    itkExceptionMacro("MaximumRadius must be finite and > 0 (got " << m_MaximumRadius << ")");
  }
}

template <typename TMaskImage>
void
CenterlineGraphForegroundCenteringFilter<TMaskImage>::GenerateData()
{
  using GraphType = CenterlineGraph;
  using IdType = GraphType::VertexIdType;
  using PointType = GraphType::PointType;
  using VectorType = PointType::VectorType;
  using Search = TubeVoteDetail::ForegroundVoxelSearch<MaskImageType>;
  using VoxelIndex = typename Search::IndexType;

  this->CopyInputToOutput();
  m_NumberOfMovedVertices = 0;
  m_MedianDisplacement = 0.0;
  GraphType *                      graph = this->GetOutput();
  const MaskImageType *            mask = this->GetMaskImage();
  const GraphType::VertexContainer vertices = graph->GetVertices();
  const auto                       adjacency = graph->GetAdjacency();
  const auto                       spacing = mask->GetSpacing();
  const double                     h = *std::max_element(spacing.Begin(), spacing.End());

  std::vector<PointType> moved(vertices.size());
  // Written from the worker threads: bytes, not std::vector<bool>'s bits
  // (two threads setting bits of one word lose one of the writes).
  std::vector<unsigned char> isMoved(vertices.size(), 0);
  auto centre = [&](SizeValueType index) {
    const IdType v = index;
    const double r = vertices[v].Radius;
    if (adjacency[v].empty() || adjacency[v].size() > 2 || !(r > 0.0) || r > m_MaximumRadius * h)
    {
      return;
    }
    const PointType & p = vertices[v].Position;
    VectorType        t = adjacency[v].size() == 2
                            ? vertices[adjacency[v][1]].Position - vertices[adjacency[v][0]].Position
                            : p - vertices[adjacency[v][0]].Position;
    if (!(t.GetNorm() > 0.0))
    {
      return;
    }
    t.Normalize();
    Search     voxels(mask);
    VoxelIndex seed{};
    double     seedDistance = 0.0;
    if (!voxels.FindSeedVoxel(p, seed, seedDistance))
    {
      return;
    }
    const double limit = 2.0 * r + 2.0 * h;
    voxels.SetBox({ seed }, limit + h);
    voxels.AddSeed(seed, 0.0);
    VectorType  sum(0.0);
    std::size_t count = 0;
    bool        open = false;
    auto        visit = [&](const VoxelIndex & index, double) {
      const VectorType d = voxels.Centre(index) - p;
      const double     along = d * t;
      if (std::abs(along) > 2.0 * h)
      {
        return Search::Visit::Skip;
      }
      const VectorType across = d - t * along;
      if (across.GetNorm() > limit)
      {
        open = true;
        return Search::Visit::Stop;
      }
      sum += across;
      ++count;
      return Search::Visit::Expand;
    };
    VoxelIndex unused{};
    voxels.Run(std::numeric_limits<double>::infinity(), visit, unused);
    if (open || count == 0)
    {
      return;
    }
    VectorType move = sum / static_cast<double>(count);
    const double length = move.GetNorm();
    const double largest = std::max(r, h);
    if (length > largest)
    {
      move *= largest / length;
    }
    moved[v] = p + move;
    isMoved[v] = 1;
  };
  auto threader = MultiThreaderBase::New();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(0, vertices.size(), centre, nullptr);

  std::vector<double> displacements;
  for (IdType v = 0; v < vertices.size(); ++v)
  {
    if (isMoved[v])
    {
      GraphType::Vertex vertex = vertices[v];
      displacements.push_back(vertex.Position.EuclideanDistanceTo(moved[v]));
      vertex.Position = moved[v];
      graph->SetVertex(v, vertex);
    }
  }
  m_NumberOfMovedVertices = displacements.size();
  if (!displacements.empty())
  {
    auto middle = displacements.begin() + displacements.size() / 2;
    std::nth_element(displacements.begin(), middle, displacements.end());
    m_MedianDisplacement = *middle;
  }
}

template <typename TMaskImage>
void
CenterlineGraphForegroundCenteringFilter<TMaskImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumRadius: " << m_MaximumRadius << std::endl;
  os << indent << "NumberOfMovedVertices: " << m_NumberOfMovedVertices << std::endl;
  os << indent << "MedianDisplacement: " << m_MedianDisplacement << std::endl;
}
} // namespace itk

#endif
