/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkCenterlineGraphJunctionPlacementFilter.h"
#include "itkNearForeground.h"

#include "itkMatrix.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace itk
{
namespace
{
using GraphType = CenterlineGraph;
using IdType = GraphType::VertexIdType;
using PointType = GraphType::PointType;
using VectorType = PointType::VectorType;
using MatrixType = Matrix<double, 3, 3>;

/** A move proposed for a vertex, by the junction at path distance Distance. */
struct Move
{
  PointType Position;
  double    Distance{ std::numeric_limits<double>::infinity() };
};

VectorType
Clamp(VectorType v, double largest)
{
  const double n = v.GetNorm();
  if (n > largest && n > 0.0)
  {
    v *= largest / n;
  }
  return v;
}
} // namespace

void
CenterlineGraphJunctionPlacementFilter::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_AxisWindowStart >= 0.0) || !std::isfinite(m_AxisWindowStart))
  {
    itkExceptionMacro("AxisWindowStart must be finite and >= 0 (got " << m_AxisWindowStart << ")");
  }
  if (!(m_MaximumDisplacementFactor >= 0.0) || !std::isfinite(m_MaximumDisplacementFactor))
  {
    itkExceptionMacro("MaximumDisplacementFactor must be finite and >= 0 (got " << m_MaximumDisplacementFactor << ")");
  }
}

void
CenterlineGraphJunctionPlacementFilter::GenerateData()
{
  this->CopyInputToOutput();
  m_NumberOfMovedJunctions = 0;
  m_MedianJunctionDisplacement = 0.0;
  GraphType *                      graph = this->GetOutput();
  const GraphType::VertexContainer vertices = graph->GetVertices();
  const auto                       adjacency = graph->GetAdjacency();
  if (graph->GetNumberOfEdges() == 0)
  {
    return;
  }
  const double meanEdge = graph->GetTotalLength() / static_cast<double>(graph->GetNumberOfEdges());

  std::vector<Move>   moves(vertices.size());
  std::vector<double> displacements;
  const MaskImageType * mask = this->GetForegroundMask();
  auto                  inside = [mask](const PointType & p) {
    return mask == nullptr || TubeVoteDetail::NearForeground(mask, p);
  };
  auto propose = [&moves, &inside](IdType v, const PointType & p, double distance) {
    if (distance < moves[v].Distance && inside(p))
    {
      moves[v].Position = p;
      moves[v].Distance = distance;
    }
  };
  for (IdType j = 0; j < vertices.size(); ++j)
  {
    if (adjacency[j].size() < 3)
    {
      continue;
    }
    const PointType & pj = vertices[j].Position;
    double            radius = vertices[j].Radius;
    for (const IdType n : adjacency[j])
    {
      radius = std::max(radius, vertices[n].Radius);
    }
    const double windowStart = m_AxisWindowStart * radius;
    // Each branch: its vertices and their path distance from j, to its other node.
    struct Axis
    {
      PointType                            Centre;
      VectorType                           Direction;
      std::vector<std::pair<IdType, double>> Near; // vertices at s < radius
    };
    std::vector<Axis> axes;
    for (const IdType first : adjacency[j])
    {
      std::vector<std::pair<IdType, double>> walk;
      double                                 s = 0.0;
      IdType                                 previous = j, current = first;
      for (;;)
      {
        s += vertices[previous].Position.EuclideanDistanceTo(vertices[current].Position);
        if (current == j || s > windowStart + 3.0 * meanEdge)
        {
          break;
        }
        walk.emplace_back(current, s);
        if (adjacency[current].size() != 2)
        {
          break;
        }
        const IdType next = adjacency[current][0] == previous ? adjacency[current][1] : adjacency[current][0];
        previous = current;
        current = next;
      }
      Axis                axis;
      std::vector<IdType> window;
      for (const auto & w : walk)
      {
        // Nodes are not part of a branch's axis; the near part stops at them.
        const bool node = adjacency[w.first].size() != 2;
        if (w.second >= windowStart && !node)
        {
          window.push_back(w.first);
        }
        else if (w.second < windowStart && !node)
        {
          axis.Near.push_back(w);
        }
      }
      if (window.size() < 2)
      {
        continue;
      }
      VectorType sum(0.0);
      for (const IdType w : window)
      {
        sum += vertices[w].Position.GetVectorFromOrigin();
      }
      axis.Centre.Fill(0.0);
      axis.Centre += sum / static_cast<double>(window.size());
      axis.Direction = vertices[window.back()].Position - vertices[window.front()].Position;
      if (!(axis.Direction.GetNorm() > 0.0))
      {
        continue;
      }
      axis.Direction.Normalize();
      axes.push_back(axis);
    }
    if (axes.size() < 2)
    {
      continue;
    }
    // The least-squares meeting point of the axes, kept near j.
    constexpr double epsilon = 1e-3;
    MatrixType       a;
    a.SetIdentity();
    a *= epsilon;
    VectorType b = pj.GetVectorFromOrigin() * epsilon;
    for (const Axis & axis : axes)
    {
      MatrixType p;
      p.SetIdentity();
      for (unsigned int r = 0; r < 3; ++r)
      {
        for (unsigned int c = 0; c < 3; ++c)
        {
          p(r, c) -= axis.Direction[r] * axis.Direction[c];
        }
      }
      a += p;
      b += p * axis.Centre.GetVectorFromOrigin();
    }
    const MatrixType solve(a.GetInverse());
    PointType        meet;
    meet.Fill(0.0);
    meet += solve * b;
    const double largest = m_MaximumDisplacementFactor * vertices[j].Radius;
    propose(j, pj + Clamp(meet - pj, largest), 0.0);
    // The near vertices onto their branch's axis.
    for (const Axis & axis : axes)
    {
      for (const auto & w : axis.Near)
      {
        const PointType & pw = vertices[w.first].Position;
        const double      t = (pw - axis.Centre) * axis.Direction;
        const PointType   onAxis = axis.Centre + axis.Direction * t;
        propose(w.first, pw + Clamp(onAxis - pw, largest), w.second);
      }
    }
  }
  for (IdType v = 0; v < vertices.size(); ++v)
  {
    if (std::isfinite(moves[v].Distance))
    {
      GraphType::Vertex vertex = vertices[v];
      if (adjacency[v].size() >= 3)
      {
        displacements.push_back(vertex.Position.EuclideanDistanceTo(moves[v].Position));
      }
      vertex.Position = moves[v].Position;
      graph->SetVertex(v, vertex);
    }
  }
  m_NumberOfMovedJunctions = displacements.size();
  if (!displacements.empty())
  {
    auto middle = displacements.begin() + displacements.size() / 2;
    std::nth_element(displacements.begin(), middle, displacements.end());
    m_MedianJunctionDisplacement = *middle;
  }
}

void
CenterlineGraphJunctionPlacementFilter::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
 os << indent << "AxisWindowStart: " << m_AxisWindowStart << std::endl;
  os << indent << "MaximumDisplacementFactor: " << m_MaximumDisplacementFactor << std::endl;
  os << indent << "NumberOfMovedJunctions: " << m_NumberOfMovedJunctions << std::endl;
  os << indent << "MedianJunctionDisplacement: " << m_MedianJunctionDisplacement << std::endl;
}
} // namespace itk
