/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphSheetPruningFilter_hxx
#define itkCenterlineGraphSheetPruningFilter_hxx

#include "itkMatrix.h"
#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"
#include "itkSymmetricEigenAnalysis.h"
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <vector>

namespace itk
{
template <typename TPointSet>
CenterlineGraphSheetPruningFilter<TPointSet>::CenterlineGraphSheetPruningFilter() = default;

template <typename TPointSet>
void
CenterlineGraphSheetPruningFilter<TPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_GridStep > 0.0) || !std::isfinite(m_GridStep))
  {
    itkExceptionMacro("GridStep must be a positive length (mm), got " << m_GridStep << ".");
  }
  if (!(m_MinimumVoteSpread >= 0.0 && m_MinimumVoteSpread <= 1.0))
  {
    itkExceptionMacro("MinimumVoteSpread must be in [0, 1], got " << m_MinimumVoteSpread << ".");
  }
  if (m_MinimumNumberOfRays < 2)
  {
    itkExceptionMacro("MinimumNumberOfRays must be at least 2, got " << m_MinimumNumberOfRays << ".");
  }
  if (!(m_TubeScale > 0.0) || !std::isfinite(m_TubeScale))
  {
    itkExceptionMacro("TubeScale must be finite and > 0, got " << m_TubeScale << ".");
  }
  if (!(m_MinimumSheetLength >= 0.0) || !std::isfinite(m_MinimumSheetLength))
  {
    itkExceptionMacro("MinimumSheetLength must be finite and >= 0, got " << m_MinimumSheetLength << ".");
  }
  if (!(m_PathRatio >= 1.0) || !std::isfinite(m_PathRatio))
  {
    itkExceptionMacro("PathRatio must be finite and >= 1, got " << m_PathRatio << ".");
  }
}

template <typename TPointSet>
std::vector<double>
CenterlineGraphSheetPruningFilter<TPointSet>::ComputeVoteSpread(const CenterlineGraph & graph) const
{
  const PointSetType * points = this->GetPointSet();
  const auto &         vertices = graph.GetVertices();
  const std::size_t    numberOfVertices = vertices.size();
  const SizeValueType  numberOfRays = points->GetNumberOfPoints();

  const std::vector<std::size_t> owner = this->AssignRaysToVertices(points, vertices, 1.5 * m_GridStep);
  const auto *                   normals = points->GetPointData();

  // Sum n n^T per vertex in ray order (serial: the sums do not depend on the
  // threads), then lambda_2 / lambda_1.
  using MatrixType = Matrix<double, 3, 3>;
  using EigenValuesType = FixedArray<double, 3>;
  std::vector<MatrixType>   tensor(numberOfVertices);
  for (auto & t : tensor)
  {
    t.Fill(0.0);
  }
  std::vector<unsigned int> count(numberOfVertices, 0);
  for (SizeValueType i = 0; i < numberOfRays; ++i)
  {
    const std::size_t v = owner[i];
    if (v == Superclass::NoVertex)
    {
      continue;
    }
    const auto n = Superclass::UnitNormal(normals, i);
    for (unsigned int r = 0; r < 3; ++r)
    {
      for (unsigned int c = 0; c < 3; ++c)
      {
        tensor[v](r, c) += n[r] * n[c];
      }
    }
    ++count[v];
  }
  std::vector<double>                                             spread(numberOfVertices, -1.0);
  SymmetricEigenAnalysis<MatrixType, EigenValuesType, MatrixType> eigen(3);
  eigen.SetOrderEigenValues(true);
  for (std::size_t v = 0; v < numberOfVertices; ++v)
  {
    if (count[v] < m_MinimumNumberOfRays)
    {
      continue;
    }
    EigenValuesType lambda;
    eigen.ComputeEigenValues(tensor[v], lambda);
    spread[v] = lambda[2] > 0.0 ? std::max(0.0, lambda[1]) / lambda[2] : 0.0;
  }
  return spread;
}

template <typename TPointSet>
bool
CenterlineGraphSheetPruningFilter<TPointSet>::IsFartherAlongGraph(
  const CenterlineGraph &                           graph,
  const std::vector<CenterlineGraph::VertexIdList> & adjacency,
  CenterlineGraph::VertexIdType                     v,
  CenterlineGraph::VertexIdType                     u,
  double                                            limit)
{
  using Entry = std::pair<double, CenterlineGraph::VertexIdType>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  std::unordered_map<CenterlineGraph::VertexIdType, double>           distance;
  distance[v] = 0.0;
  queue.push({ 0.0, v });
  while (!queue.empty())
  {
    const auto [d, x] = queue.top();
    queue.pop();
    if (x == u)
    {
      return false;
    }
    if (d > distance[x])
    {
      continue;
    }
    for (const auto w : adjacency[x])
    {
      const double next = d + graph.GetVertex(x).Position.EuclideanDistanceTo(graph.GetVertex(w).Position);
      if (next > limit)
      {
        continue;
      }
      const auto found = distance.find(w);
      if (found == distance.end() || next < found->second)
      {
        distance[w] = next;
        queue.push({ next, w });
      }
    }
  }
  return true;
}

template <typename TPointSet>
void
CenterlineGraphSheetPruningFilter<TPointSet>::GenerateData()
{
  const PointSetType * points = this->GetPointSet();
  this->CheckInputContents(points);
  const SizeValueType n = points->GetNumberOfPoints();
  this->CopyInputToOutput();
  GraphType *       output = this->GetOutput();
  const std::size_t numberOfVertices = output->GetNumberOfVertices();
  m_NumberOfRemovedVertices = 0;
  if (numberOfVertices == 0 || n == 0 || m_MinimumVoteSpread <= 0.0)
  {
    this->UpdateProgress(1.0f);
    return;
  }

  const auto & vertices = output->GetVertices();
  double       largestRadius = 0.0;
  for (const auto & vertex : vertices)
  {
    largestRadius = std::max(largestRadius, vertex.Radius);
  }
  std::vector<double> coordinates(3 * numberOfVertices);
  for (std::size_t v = 0; v < numberOfVertices; ++v)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      coordinates[3 * v + k] = vertices[v].Position[k];
    }
  }
  TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &coordinates };
  TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  const auto adjacency = output->GetAdjacency();
  const double searchRadius = m_TubeScale * largestRadius + m_GridStep;
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());

  // u holds v in its tube: thicker, near enough, and farther along the graph.
  const auto insideTube = [&](std::size_t v, std::size_t u, double d) {
    const double ru = vertices[u].Radius;
    return u != v && ru > vertices[v].Radius && d <= m_TubeScale * ru + m_GridStep &&
           IsFartherAlongGraph(*output, adjacency, v, u, m_PathRatio * (d + ru));
  };
  const auto neighbours = [&](std::size_t v) {
    std::vector<std::pair<std::size_t, double>> matches;
    const nanoflann::SearchParams               params(32, 0.0F, false);
    tree.radiusSearch(&coordinates[3 * v], searchRadius * searchRadius, matches, params);
    TubeVoteDetail::SortByIndex(matches);
    return matches;
  };
  // The geometry alone first: a graph with no vertex inside another's tube
  // has no sheet, and needs no vote spread (the rays' assignment to the
  // vertices is most of this filter's time on a graph without sheets).
  std::vector<unsigned char> inside(numberOfVertices, 0);
  threader->ParallelizeArray(
    0,
    numberOfVertices,
    [&](SizeValueType v) {
      for (const auto & m : neighbours(v))
      {
        if (insideTube(v, m.first, std::sqrt(m.second)))
        {
          inside[v] = 1;
          return;
        }
      }
    },
    nullptr);
  if (std::find(inside.begin(), inside.end(), 1) == inside.end())
  {
    this->UpdateProgress(1.0f);
    return;
  }
  const std::vector<double> spread = this->ComputeVoteSpread(*output);
  this->UpdateProgress(0.5f);

  // Each vertex decides from the input graph alone (one slot each).
  std::vector<unsigned char> remove(numberOfVertices, 0);
  std::vector<double>        tubeRadius(numberOfVertices, 0.0); // r_u of the tube v lies in
  threader->ParallelizeArray(
    0,
    numberOfVertices,
    [&](SizeValueType v) {
      if (!inside[v] || !(spread[v] >= 0.0) || spread[v] >= m_MinimumVoteSpread)
      {
        return;
      }
      for (const auto & m : neighbours(v))
      {
        const std::size_t u = m.first;
        if (spread[u] >= m_MinimumVoteSpread && insideTube(v, u, std::sqrt(m.second)))
        {
          remove[v] = 1;
          tubeRadius[v] = vertices[u].Radius;
          return;
        }
      }
    },
    nullptr);

  // A sheet is a stretch, not a point: the candidates go only as connected
  // runs at least MinimumSheetLength x the largest r_u of the run long (a
  // lone candidate is a junction's mixed region, and removing it would only
  // cut its branch).
  std::vector<bool>        removeFlags(numberOfVertices, false);
  std::vector<bool>        visited(numberOfVertices, false);
  std::vector<std::size_t> run;
  for (std::size_t seed = 0; seed < numberOfVertices; ++seed)
  {
    if (!remove[seed] || visited[seed])
    {
      continue;
    }
    run.assign(1, seed);
    visited[seed] = true;
    double length = 0.0;
    double largestTube = 0.0;
    for (std::size_t k = 0; k < run.size(); ++k)
    {
      const std::size_t v = run[k];
      largestTube = std::max(largestTube, tubeRadius[v]);
      for (const auto w : adjacency[v])
      {
        if (!remove[w])
        {
          continue;
        }
        if (w > v)
        {
          length += vertices[v].Position.EuclideanDistanceTo(vertices[w].Position);
        }
        if (!visited[w])
        {
          visited[w] = true;
          run.push_back(w);
        }
      }
    }
    if (length >= m_MinimumSheetLength * largestTube)
    {
      for (const std::size_t v : run)
      {
        removeFlags[v] = true;
        ++m_NumberOfRemovedVertices;
      }
    }
  }
  if (m_NumberOfRemovedVertices > 0)
  {
    output->RemoveVertices(removeFlags);
  }
  this->UpdateProgress(1.0f);
}

template <typename TPointSet>
void
CenterlineGraphSheetPruningFilter<TPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "GridStep: " << m_GridStep << '\n';
  os << indent << "MinimumVoteSpread: " << m_MinimumVoteSpread << '\n';
  os << indent << "MinimumNumberOfRays: " << m_MinimumNumberOfRays << '\n';
  os << indent << "TubeScale: " << m_TubeScale << '\n';
  os << indent << "PathRatio: " << m_PathRatio << '\n';
  os << indent << "MinimumSheetLength: " << m_MinimumSheetLength << '\n';
  os << indent << "NumberOfRemovedVertices: " << m_NumberOfRemovedVertices << '\n';
}
} // namespace itk

#endif
