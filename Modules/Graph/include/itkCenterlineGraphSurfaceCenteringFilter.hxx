/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphSurfaceCenteringFilter_hxx
#define itkCenterlineGraphSurfaceCenteringFilter_hxx

#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace itk
{
template <typename TPointSet>
CenterlineGraphSurfaceCenteringFilter<TPointSet>::CenterlineGraphSurfaceCenteringFilter()
{
  this->SetNumberOfRequiredInputs(2);
}

template <typename TPointSet>
void
CenterlineGraphSurfaceCenteringFilter<TPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_GridStep > 0.0) || !std::isfinite(m_GridStep))
  {
    itkExceptionMacro("GridStep must be a positive length (mm), got " << m_GridStep << ".");
  }
  if (!(m_SearchRadiusFactor > 0.0) || !std::isfinite(m_SearchRadiusFactor))
  {
    itkExceptionMacro("SearchRadiusFactor must be finite and > 0, got " << m_SearchRadiusFactor << ".");
  }
  if (!(m_SlabFactor >= 0.0) || !std::isfinite(m_SlabFactor))
  {
    itkExceptionMacro("SlabFactor must be finite and >= 0, got " << m_SlabFactor << ".");
  }
  if (m_MinimumNumberOfPoints < 3)
  {
    itkExceptionMacro("MinimumNumberOfPoints must be at least 3, got " << m_MinimumNumberOfPoints << ".");
  }
  if (!(m_MinimumDisplacementFactor >= 0.0) || !(m_MinimumDisplacementFactor <= m_MaximumDisplacementFactor))
  {
    itkExceptionMacro("MinimumDisplacementFactor must be in [0, MaximumDisplacementFactor], got "
                      << m_MinimumDisplacementFactor << ".");
  }
  if (!(m_MaximumDisplacementFactor >= 0.0) || !std::isfinite(m_MaximumDisplacementFactor))
  {
    itkExceptionMacro("MaximumDisplacementFactor must be finite and >= 0, got " << m_MaximumDisplacementFactor
                                                                                << ".");
  }
}

namespace TubeVoteDetail
{
/** The point of the plane (2-D coordinates q) farthest from all of q,
 * searched from the origin: an 8-direction pattern search whose step
 * halves from `start` to `stop` (the farthest point of a convex cross-
 * section is unique; the search climbs min |c - q_i|, which is concave
 * there). Returns the centre and its clearance. */
inline std::pair<std::array<double, 2>, double>
LargestInscribedCircle(const std::vector<std::array<double, 2>> & q, double start, double stop)
{
  // The third smallest distance: one or two points of a noisy scan that
  // bulge inward do not move the circle.
  const auto clearance = [&q](const std::array<double, 2> & c) {
    double d[3] = { std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity() };
    for (const auto & p : q)
    {
      double e = (p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]);
      for (auto & slot : d)
      {
        if (e < slot)
        {
          std::swap(e, slot);
        }
      }
    }
    return std::sqrt(d[2]);
  };
  static constexpr double Diagonal = 0.70710678118654752;
  static constexpr double Directions[8][2] = { { 1, 0 },         { -1, 0 },        { 0, 1 },
                                               { 0, -1 },        { Diagonal, Diagonal }, { -Diagonal, Diagonal },
                                               { Diagonal, -Diagonal }, { -Diagonal, -Diagonal } };
  std::array<double, 2> c{ { 0.0, 0.0 } };
  double                best = clearance(c);
  // At most 1000 probes of 8 (the climb is short: a fraction of a radius).
  for (double step = start, probes = 0; step >= stop && probes < 1000; ++probes)
  {
    bool improved = false;
    for (const auto & d : Directions)
    {
      const std::array<double, 2> next{ { c[0] + step * d[0], c[1] + step * d[1] } };
      const double                value = clearance(next);
      if (value > best)
      {
        c = next;
        best = value;
        improved = true;
      }
    }
    if (!improved)
    {
      step *= 0.5;
    }
  }
  return { c, best };
}

/** Points bucketed in a uniform grid of cubic cells (a counting sort by
 * cell; within a cell, by point id), for the cross-section queries below:
 * the points within `reach` of x and within `slab` of the plane through x
 * normal to t. Hand-written because nanoflann answers balls only: a ball
 * of 2 radii holds six times the points of the cross-section's slab, and
 * its k-d tree cost more to build than the whole grid. Cells that can hold
 * neither are skipped by their centre's distances. */
class SlabPointGrid
{
public:
  SlabPointGrid(const std::vector<double> & coordinates, double cellSize)
    : m_Coordinates(coordinates)
  {
    const std::size_t n = coordinates.size() / 3;
    std::array<double, 3> high;
    for (unsigned int k = 0; k < 3; ++k)
    {
      m_Origin[k] = std::numeric_limits<double>::infinity();
      high[k] = -std::numeric_limits<double>::infinity();
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      for (unsigned int k = 0; k < 3; ++k)
      {
        m_Origin[k] = std::min(m_Origin[k], coordinates[3 * i + k]);
        high[k] = std::max(high[k], coordinates[3 * i + k]);
      }
    }
    // At most about two cells per point: a coarser grid over a sparse,
    // wide surface (a neuron) rather than an array of empty cells.
    m_CellSize = cellSize;
    const auto cellsAt = [&](double size) {
      double cells = 1.0;
      for (unsigned int k = 0; k < 3; ++k)
      {
        cells *= std::floor((high[k] - m_Origin[k]) / size) + 1.0;
      }
      return cells;
    };
    while (cellsAt(m_CellSize) > 2.0 * static_cast<double>(n) + 64.0)
    {
      m_CellSize *= 1.25;
    }
    for (unsigned int k = 0; k < 3; ++k)
    {
      m_Size[k] = static_cast<std::size_t>(std::floor((high[k] - m_Origin[k]) / m_CellSize)) + 1;
    }
    m_Start.assign(m_Size[0] * m_Size[1] * m_Size[2] + 1, 0);
    std::vector<std::size_t> cellOf(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      std::size_t c = 0;
      for (int k = 2; k >= 0; --k)
      {
        const auto ik = std::min(m_Size[k] - 1, static_cast<std::size_t>((coordinates[3 * i + k] - m_Origin[k]) / m_CellSize));
        c = c * m_Size[k] + ik;
      }
      cellOf[i] = c;
      ++m_Start[c + 1];
    }
    for (std::size_t c = 1; c < m_Start.size(); ++c)
    {
      m_Start[c] += m_Start[c - 1];
    }
    m_Points.resize(n);
    std::vector<std::size_t> next(m_Start.begin(), m_Start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
    {
      m_Points[next[cellOf[i]]++] = i;
    }
  }

  /** Calls visit(i, d) for each point i with |d| < reach and |d . t| <= slab,
   * d = p_i - x (t: unit). */
  template <typename TVisit>
  void
  Visit(const double x[3], const std::array<double, 3> & t, double reach, double slab, TVisit && visit) const
  {
    std::array<std::size_t, 3> lo;
    std::array<std::size_t, 3> hi;
    for (unsigned int k = 0; k < 3; ++k)
    {
      const double a = std::floor((x[k] - reach - m_Origin[k]) / m_CellSize);
      const double b = std::floor((x[k] + reach - m_Origin[k]) / m_CellSize);
      if (b < 0.0 || a > static_cast<double>(m_Size[k] - 1))
      {
        return;
      }
      lo[k] = static_cast<std::size_t>(std::max(0.0, a));
      hi[k] = static_cast<std::size_t>(std::min(static_cast<double>(m_Size[k] - 1), b));
    }
    const double halfDiagonal = 0.5 * std::sqrt(3.0) * m_CellSize;
    const double reach2 = reach * reach;
    const double ballReach = (reach + halfDiagonal) * (reach + halfDiagonal);
    for (std::size_t k = lo[2]; k <= hi[2]; ++k)
    {
      const double cz = m_Origin[2] + (static_cast<double>(k) + 0.5) * m_CellSize - x[2];
      for (std::size_t j = lo[1]; j <= hi[1]; ++j)
      {
        const double cy = m_Origin[1] + (static_cast<double>(j) + 0.5) * m_CellSize - x[1];
        for (std::size_t i = lo[0]; i <= hi[0]; ++i)
        {
          const double cx = m_Origin[0] + (static_cast<double>(i) + 0.5) * m_CellSize - x[0];
          if (std::abs(cx * t[0] + cy * t[1] + cz * t[2]) > slab + halfDiagonal ||
              cx * cx + cy * cy + cz * cz > ballReach)
          {
            continue;
          }
          const std::size_t cell = (k * m_Size[1] + j) * m_Size[0] + i;
          for (std::size_t s = m_Start[cell]; s < m_Start[cell + 1]; ++s)
          {
            const std::size_t id = m_Points[s];
            const double      d[3] = { m_Coordinates[3 * id] - x[0], m_Coordinates[3 * id + 1] - x[1],
                                  m_Coordinates[3 * id + 2] - x[2] };
            if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= reach2 || std::abs(d[0] * t[0] + d[1] * t[1] + d[2] * t[2]) > slab)
            {
              continue;
            }
            visit(id, d);
          }
        }
      }
    }
  }

private:
  const std::vector<double> & m_Coordinates;
  std::array<double, 3>       m_Origin;
  std::array<std::size_t, 3>  m_Size;
  double                      m_CellSize{ 1.0 };
  std::vector<std::size_t>    m_Start;
  std::vector<std::size_t>    m_Points;
};
} // namespace TubeVoteDetail

template <typename TPointSet>
void
CenterlineGraphSurfaceCenteringFilter<TPointSet>::GenerateData()
{
  this->CopyInputToOutput();
  GraphType *          output = this->GetOutput();
  const PointSetType * points = this->GetPointSet();
  const auto           vertices = output->GetVertices(); // the input's positions
  const std::size_t    n = vertices.size();
  const SizeValueType  numberOfPoints = points->GetNumberOfPoints();
  m_NumberOfMovedVertices = 0;
  m_MedianDisplacement = 0.0;
  if (n == 0 || numberOfPoints < m_MinimumNumberOfPoints)
  {
    this->UpdateProgress(1.0f);
    return;
  }
  std::vector<double> coordinates(3 * numberOfPoints);
  for (SizeValueType i = 0; i < numberOfPoints; ++i)
  {
    const auto p = points->GetPoint(i);
    for (unsigned int k = 0; k < 3; ++k)
    {
      coordinates[3 * i + k] = p[k];
    }
  }
  const auto adjacency = output->GetAdjacency();
  // Cells of about a slab's thickness at the median vertex radius.
  std::vector<double> slabs;
  slabs.reserve(n);
  for (const auto & vertex : vertices)
  {
    if (vertex.Radius > 0.0)
    {
      slabs.push_back(std::max(m_SlabFactor * vertex.Radius, m_GridStep));
    }
  }
  if (slabs.empty())
  {
    this->UpdateProgress(1.0f);
    return;
  }
  std::nth_element(slabs.begin(), slabs.begin() + slabs.size() / 2, slabs.end());
  const TubeVoteDetail::SlabPointGrid grid(coordinates, slabs[slabs.size() / 2]);

  // One slot per vertex: its move (0: stays).
  std::vector<std::array<double, 3>> move(n, std::array<double, 3>{ { 0.0, 0.0, 0.0 } });
  std::vector<unsigned char>         moved(n, 0);
  MultiThreaderBase *                threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(
    0,
    n,
    [&](SizeValueType v) {
      const auto & neighbours = adjacency[v];
      const double r = vertices[v].Radius;
      if ((neighbours.size() != 1 && neighbours.size() != 2) || !(r > 0.0))
      {
        return;
      }
      const auto & x = vertices[v].Position;
      const auto & from = vertices[neighbours[0]].Position;
      const auto & to = neighbours.size() == 2 ? vertices[neighbours[1]].Position : x;
      std::array<double, 3> t{ { to[0] - from[0], to[1] - from[1], to[2] - from[2] } };
      const double          tn = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      if (!(tn > 0.0))
      {
        return;
      }
      for (auto & c : t)
      {
        c /= tn;
      }
      // A frame of the cross-section's plane.
      std::array<double, 3> e1 = std::abs(t[0]) < 0.9 ? std::array<double, 3>{ { 0.0, -t[2], t[1] } }
                                                     : std::array<double, 3>{ { -t[2], 0.0, t[0] } };
      const double e1n = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      for (auto & c : e1)
      {
        c /= e1n;
      }
      const std::array<double, 3> e2{ { t[1] * e1[2] - t[2] * e1[1], t[2] * e1[0] - t[0] * e1[2],
                                        t[0] * e1[1] - t[1] * e1[0] } };

      const double                                reach = m_SearchRadiusFactor * r;
      const double                                slab = std::max(m_SlabFactor * r, m_GridStep);
      const double                                centre[3] = { x[0], x[1], x[2] };
      // Per 5-degree bin, the point nearest to v: the wall the circle meets
      // (a thick tube's slab holds hundreds of points; 72 keep the search
      // cheap). Empty bins hold an infinite point.
      constexpr int                      Bins = 72;
      std::array<std::array<double, 2>, Bins> nearest;
      std::array<double, Bins>                nearestNorm;
      nearestNorm.fill(std::numeric_limits<double>::infinity());
      unsigned int                       count = 0;
      unsigned int                       sectors = 0; // bit s: sector s (of 12) holds a point
      grid.Visit(centre, t, reach, slab, [&](std::size_t, const double (&d)[3]) {
        const std::array<double, 2> q{ { d[0] * e1[0] + d[1] * e1[1] + d[2] * e1[2],
                                         d[0] * e2[0] + d[1] * e2[1] + d[2] * e2[2] } };
        const double angle = std::atan2(q[1], q[0]); // [-pi, pi]
        const int    bin = std::min(Bins - 1, static_cast<int>(std::floor((angle + M_PI) / (2.0 * M_PI) * Bins)));
        sectors |= 1u << (bin / (Bins / 12));
        ++count;
        const double norm = q[0] * q[0] + q[1] * q[1];
        if (norm < nearestNorm[bin] || (norm == nearestNorm[bin] && q < nearest[bin]))
        {
          nearestNorm[bin] = norm;
          nearest[bin] = q;
        }
      });
      if (count < m_MinimumNumberOfPoints || sectors != 0xFFFu)
      {
        return;
      }
      std::vector<std::array<double, 2>> section;
      for (int b = 0; b < Bins; ++b)
      {
        if (std::isfinite(nearestNorm[b]))
        {
          section.push_back(nearest[b]);
        }
      }
      // The result does not depend on the order of the points (a min).
      const auto [c, clearance] = TubeVoteDetail::LargestInscribedCircle(section, 0.25 * r, 0.01 * r);
      (void)clearance;
      const double shift = std::hypot(c[0], c[1]);
      if (shift > m_MaximumDisplacementFactor * r || shift < m_MinimumDisplacementFactor * r)
      {
        return;
      }
      for (unsigned int k = 0; k < 3; ++k)
      {
        move[v][k] = c[0] * e1[k] + c[1] * e2[k];
      }
      moved[v] = 1;
    },
    nullptr);

  // Jacobi sweeps: each move averaged with its moved neighbours' (a noisy
  // scan's bumps shift single circles; the axis is smooth).
  for (unsigned int sweep = 0; sweep < m_SmoothingIterations; ++sweep)
  {
    std::vector<std::array<double, 3>> next = move;
    for (std::size_t v = 0; v < n; ++v)
    {
      if (!moved[v])
      {
        continue;
      }
      std::array<double, 3> sum = move[v];
      double                count = 1.0;
      for (const auto w : adjacency[v])
      {
        if (moved[w])
        {
          for (unsigned int k = 0; k < 3; ++k)
          {
            sum[k] += move[w][k];
          }
          count += 1.0;
        }
      }
      for (unsigned int k = 0; k < 3; ++k)
      {
        next[v][k] = sum[k] / count;
      }
    }
    move.swap(next);
  }

  std::vector<double> displacement;
  for (std::size_t v = 0; v < n; ++v)
  {
    if (!moved[v])
    {
      continue;
    }
    GraphType::Vertex vertex = vertices[v];
    for (unsigned int k = 0; k < 3; ++k)
    {
      vertex.Position[k] += move[v][k];
    }
    output->SetVertex(v, vertex);
    displacement.push_back(std::sqrt(move[v][0] * move[v][0] + move[v][1] * move[v][1] + move[v][2] * move[v][2]));
  }
  m_NumberOfMovedVertices = displacement.size();
  if (!displacement.empty())
  {
    auto middle = displacement.begin() + static_cast<std::ptrdiff_t>(displacement.size() / 2);
    std::nth_element(displacement.begin(), middle, displacement.end());
    m_MedianDisplacement = *middle;
  }
  this->UpdateProgress(1.0f);
}

template <typename TPointSet>
void
CenterlineGraphSurfaceCenteringFilter<TPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "GridStep: " << m_GridStep << '\n';
  os << indent << "SearchRadiusFactor: " << m_SearchRadiusFactor << '\n';
  os << indent << "SlabFactor: " << m_SlabFactor << '\n';
  os << indent << "MinimumNumberOfPoints: " << m_MinimumNumberOfPoints << '\n';
  os << indent << "MinimumDisplacementFactor: " << m_MinimumDisplacementFactor << '\n';
  os << indent << "MaximumDisplacementFactor: " << m_MaximumDisplacementFactor << '\n';
  os << indent << "SmoothingIterations: " << m_SmoothingIterations << '\n';
  os << indent << "NumberOfMovedVertices: " << m_NumberOfMovedVertices << '\n';
  os << indent << "MedianDisplacement: " << m_MedianDisplacement << '\n';
}
} // namespace itk

#endif
