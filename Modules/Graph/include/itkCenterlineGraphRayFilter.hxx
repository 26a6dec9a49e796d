/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphRayFilter_hxx
#define itkCenterlineGraphRayFilter_hxx

#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"

#include <cmath>

namespace itk
{
template <typename TPointSet>
void
CenterlineGraphRayFilter<TPointSet>::CheckInputContents(const PointSetType * points) const
{
  if (points->GetPoints() == nullptr)
  {
    itkExceptionMacro("The oriented point set has no points container.");
  }
  const SizeValueType n = points->GetNumberOfPoints();
  if (n > 0 && (points->GetPointData() == nullptr || points->GetPointData()->Size() != n))
  {
    itkExceptionMacro("The point set has " << n << " points but "
                                           << (points->GetPointData() ? points->GetPointData()->Size() : 0)
                                           << " normals.");
  }
  if (this->GetRayMaxima()->Get().size() != n)
  {
    itkExceptionMacro("The ray maxima must hold one entry per point (" << n << "), got "
                                                                       << this->GetRayMaxima()->Get().size() << ".");
  }
}

template <typename TPointSet>
std::array<double, 3>
CenterlineGraphRayFilter<TPointSet>::UnitNormal(const PointDataContainerType * normals, SizeValueType i)
{
  const auto &          nv = normals->ElementAt(i);
  std::array<double, 3> n{ static_cast<double>(nv[0]), static_cast<double>(nv[1]), static_cast<double>(nv[2]) };
  const double          norm = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(norm > 0.0) || !std::isfinite(norm))
  {
    return std::array<double, 3>{ 0.0, 0.0, 0.0 };
  }
  for (double & c : n)
  {
    c /= norm;
  }
  return n;
}

template <typename TPointSet>
std::vector<std::size_t>
CenterlineGraphRayFilter<TPointSet>::AssignRaysToVertices(const PointSetType *              points,
                                                                    const CenterlineGraph::VertexContainer & vertices,
                                                                    double capture) const
{
  const std::size_t   numberOfVertices = vertices.size();
  std::vector<double> vertexCoordinates(3 * numberOfVertices);
  for (std::size_t v = 0; v < numberOfVertices; ++v)
  {
    for (unsigned int k = 0; k < 3; ++k)
    {
      vertexCoordinates[3 * v + k] = vertices[v].Position[k];
    }
  }
  TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &vertexCoordinates };
  TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  // Each ray writes only its own slot.
  const auto &             maxima = this->GetRayMaxima()->Get();
  const SizeValueType      numberOfRays = points->GetNumberOfPoints();
  const auto *             coords = points->GetPoints();
  const auto *             normals = points->GetPointData();
  std::vector<std::size_t> owner(numberOfRays, Self::NoVertex);
  MultiThreaderBase *      threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(
    0,
    numberOfRays,
    [&](SizeValueType i) {
      const RayMaximum & m = maxima[i];
      const auto         n = Self::UnitNormal(normals, i);
      if (m.Offset < 0 || !(m.Distance >= 0.0f) || (n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0))
      {
        return;
      }
      const auto & p = coords->ElementAt(i);
      double       query[3];
      for (unsigned int k = 0; k < 3; ++k)
      {
        query[k] = static_cast<double>(p[k]) + static_cast<double>(m.Distance) * n[k];
      }
      std::size_t nearest = 0;
      double      d2 = 0.0;
      if (tree.knnSearch(query, 1, &nearest, &d2) == 1 && d2 <= capture * capture)
      {
        owner[i] = nearest;
      }
    },
    nullptr);
  return owner;
}

} // namespace itk

#endif
