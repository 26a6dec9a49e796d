/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkCenterlineGraphRayRefinementFilter_hxx
#define itkCenterlineGraphRayRefinementFilter_hxx

#include "itkMultiThreaderBase.h"
#include "itkNanoflannPointAdaptor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace itk
{
template <typename TPointSet>
CenterlineGraphRayRefinementFilter<TPointSet>::CenterlineGraphRayRefinementFilter() = default;

template <typename TPointSet>
void
CenterlineGraphRayRefinementFilter<TPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_GridStep >= 0.0) || !std::isfinite(m_GridStep) || !(m_CaptureDistance >= 0.0) ||
      !std::isfinite(m_CaptureDistance) || !(m_MaximumDisplacement >= 0.0) || !std::isfinite(m_MaximumDisplacement))
  {
    itkExceptionMacro("GridStep, CaptureDistance and MaximumDisplacement must be finite and >= 0, got "
                      << m_GridStep << ", " << m_CaptureDistance << ", " << m_MaximumDisplacement << ".");
  }
  if (!(this->GetEffectiveCaptureDistance() > 0.0) || !(this->GetEffectiveMaximumDisplacement() > 0.0))
  {
    itkExceptionMacro("Set GridStep, or both CaptureDistance and MaximumDisplacement, to a positive length (mm).");
  }
  if (!(m_RayCentreNoise >= 0.0) || !std::isfinite(m_RayCentreNoise))
  {
    itkExceptionMacro("RayCentreNoise must be finite and >= 0, got " << m_RayCentreNoise << ".");
  }
  if (m_RayCentreNoise > 0.0 && !(m_GridStep > 0.0))
  {
    itkExceptionMacro("RayCentreNoise > 0 needs GridStep (mm); set GridStep or RayCentreNoise 0.");
  }
  if (!(m_MinimumDirectionWeight >= 0.0 && m_MinimumDirectionWeight <= 1.0))
  {
    itkExceptionMacro("MinimumDirectionWeight must be in [0, 1], got " << m_MinimumDirectionWeight << ".");
  }
  if (m_NumberOfIterations < 1)
  {
    itkExceptionMacro("NumberOfIterations must be at least 1.");
  }
}

template <typename TPointSet>
struct CenterlineGraphRayRefinementFilter<TPointSet>::RayGroups
{
  std::vector<std::size_t> First; // the rays of vertex v: Rays[First[v]] to Rays[First[v + 1] - 1]
  std::vector<std::size_t> Rays;  // in ray order within each vertex
};

template <typename TPointSet>
struct CenterlineGraphRayRefinementFilter<TPointSet>::Displacements
{
  std::vector<std::array<double, 3>> Displacement; // per vertex, across its branch
  std::vector<std::array<double, 3>> Tangent;      // per vertex, unit
  // Written from the worker threads: bytes, not std::vector<bool>'s bits.
  std::vector<unsigned char> Moved;
};

// A unit tangent t of the branch at a vertex and an orthonormal basis
// (e1, e2) of the plane across it.
template <typename TPointSet>
struct CenterlineGraphRayRefinementFilter<TPointSet>::BranchFrame
{
  double t[3];
  double e1[3];
  double e2[3];
};

template <typename TPointSet>
void
CenterlineGraphRayRefinementFilter<TPointSet>::GenerateData()
{
  const PointSetType * points = this->GetPointSet();
  this->CheckInputContents(points);
  this->CopyInputToOutput();
  GraphType *         output = this->GetOutput();
  const SizeValueType numberOfRays = points->GetNumberOfPoints();
  const std::size_t   numberOfVertices = output->GetNumberOfVertices();
  m_NumberOfMovedVertices = 0;
  m_MedianDisplacement = 0.0;
  if (numberOfVertices == 0 || numberOfRays == 0)
  {
    this->UpdateProgress(1.0f);
    return;
  }

  const double                   capture = this->GetEffectiveCaptureDistance();
  const auto &                   vertices = output->GetVertices();
  const auto                     adjacency = output->GetAdjacency();
  const std::vector<std::size_t> owner = this->AssignRaysToVertices(points, vertices, capture);
  this->UpdateProgress(0.4f);
  const RayGroups groups = Self::GroupRaysByVertex(owner, numberOfVertices);
  Displacements   displacements = this->FitDisplacements(
    points, groups, vertices, adjacency, capture, this->GetEffectiveMaximumDisplacement());
  this->UpdateProgress(0.8f);
  this->SmoothDisplacements(adjacency, displacements);
  const std::vector<double> moves = Self::ApplyDisplacements(displacements, output);
  m_NumberOfMovedVertices = moves.size();
  m_MedianDisplacement = Self::Median(moves);
  this->UpdateProgress(1.0f);
}

template <typename TPointSet>
auto
CenterlineGraphRayRefinementFilter<TPointSet>::GroupRaysByVertex(const std::vector<std::size_t> & owner,
                                                                 std::size_t numberOfVertices) -> RayGroups
{
  // Counting sort.
  RayGroups                  groups;
  std::vector<std::size_t> & first = groups.First;
  first.assign(numberOfVertices + 1, 0);
  for (const std::size_t v : owner)
  {
    if (v != Self::NoVertex)
    {
      ++first[v + 1];
    }
  }
  for (std::size_t v = 0; v < numberOfVertices; ++v)
  {
    first[v + 1] += first[v];
  }
  groups.Rays.resize(first[numberOfVertices]);
  std::vector<std::size_t> fill(first.begin(), first.end() - 1);
  for (std::size_t i = 0; i < owner.size(); ++i)
  {
    if (owner[i] != Self::NoVertex)
    {
      groups.Rays[fill[owner[i]]++] = i;
    }
  }
  return groups;
}

template <typename TPointSet>
auto
CenterlineGraphRayRefinementFilter<TPointSet>::FitDisplacements(
  const PointSetType *                         points,
  const RayGroups &                            groups,
  const GraphType::VertexContainer &           vertices,
  const std::vector<GraphType::VertexIdList> & adjacency,
  double                                       capture,
  double                                       maximumMove) const -> Displacements
{
  // From the input positions only: each vertex writes only its own entries.
  const std::size_t numberOfVertices = vertices.size();
  Displacements     out;
  out.Displacement.assign(numberOfVertices, std::array<double, 3>{ 0.0, 0.0, 0.0 });
  out.Tangent.assign(numberOfVertices, std::array<double, 3>{ 0.0, 0.0, 0.0 });
  out.Moved.assign(numberOfVertices, 0);
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(
    0,
    numberOfVertices,
    [&](SizeValueType v) {
      const auto & nb = adjacency[v];
      const auto   count = groups.First[v + 1] - groups.First[v];
      if ((nb.size() != 1 && nb.size() != 2) || count < m_MinimumNumberOfRays)
      {
        return;
      }
      const auto & p = vertices[v].Position;
      const auto & a = vertices[nb[0]].Position;
      const auto & b = nb.size() == 2 ? vertices[nb[1]].Position : p;
      BranchFrame  frame;
      if (!Self::MakeBranchFrame(a, b, frame))
      {
        return;
      }
      std::array<double, 2> y = this->FitInPlane(points, groups, v, p, frame, 0.5 * capture, maximumMove);
      // Inverse-variance blend with the barycentre: the rays' centre errs by
      // about RayCentreNoise x r, the barycentre by about a grid step.
      if (m_RayCentreNoise > 0.0 && vertices[v].Radius > 0.0)
      {
        const double ratio = m_RayCentreNoise * vertices[v].Radius / m_GridStep;
        const double alpha = 1.0 / (1.0 + ratio * ratio);
        y[0] *= alpha;
        y[1] *= alpha;
      }
      for (unsigned int k = 0; k < 3; ++k)
      {
        out.Displacement[v][k] = y[0] * frame.e1[k] + y[1] * frame.e2[k];
        out.Tangent[v][k] = frame.t[k];
      }
      out.Moved[v] = 1;
    },
    nullptr);
  return out;
}

template <typename TPointSet>
bool
CenterlineGraphRayRefinementFilter<TPointSet>::MakeBranchFrame(const GraphType::PointType & a,
                                                               const GraphType::PointType & b,
                                                               BranchFrame &                frame)
{
  double * t = frame.t;
  double * e1 = frame.e1;
  double   tn = 0.0;
  for (unsigned int k = 0; k < 3; ++k)
  {
    t[k] = b[k] - a[k];
    tn += t[k] * t[k];
  }
  tn = std::sqrt(tn);
  if (!(tn > 0.0))
  {
    return false;
  }
  for (unsigned int k = 0; k < 3; ++k)
  {
    t[k] /= tn;
  }
  const unsigned int axis = std::abs(t[0]) < 0.6 ? 0 : 1;
  for (unsigned int k = 0; k < 3; ++k)
  {
    e1[k] = 0.0;
  }
  e1[axis] = 1.0;
  const double dot = e1[0] * t[0] + e1[1] * t[1] + e1[2] * t[2];
  double       e1n = 0.0;
  for (unsigned int k = 0; k < 3; ++k)
  {
    e1[k] -= dot * t[k];
    e1n += e1[k] * e1[k];
  }
  e1n = std::sqrt(e1n);
  for (unsigned int k = 0; k < 3; ++k)
  {
    e1[k] /= e1n;
  }
  frame.e2[0] = t[1] * e1[2] - t[2] * e1[1];
  frame.e2[1] = t[2] * e1[0] - t[0] * e1[2];
  frame.e2[2] = t[0] * e1[1] - t[1] * e1[0];
  return true;
}

template <typename TPointSet>
std::array<double, 2>
CenterlineGraphRayRefinementFilter<TPointSet>::FitInPlane(const PointSetType *         points,
                                                          const RayGroups &            groups,
                                                          std::size_t                  v,
                                                          const GraphType::PointType & p,
                                                          const BranchFrame &          frame,
                                                          double                       cauchy,
                                                          double                       maximumMove) const
{
  // In the plane, ray i is the line u_i + s a_i seen from p: with
  // x = p + y1 e1 + y2 e2, |(I - n n^T)(x - o)|^2 is quadratic in y, with
  // Hessian I2 - a a^T and gradient term E^T (o - p) - a (n . (o - p)).
  // The 2 x 2 normal equations are solved in closed form; from the second
  // iteration on, each ray is weighted by a Cauchy function of its distance.
  const auto *   coords = points->GetPoints();
  const auto *   normals = points->GetPointData();
  const double * e1 = frame.e1;
  const double * e2 = frame.e2;
  double         y[2] = { 0.0, 0.0 };
  for (unsigned int it = 0; it < m_NumberOfIterations; ++it)
  {
    double h00 = 0.0, h01 = 0.0, h11 = 0.0, g0 = 0.0, g1 = 0.0, weightSum = 0.0;
    for (std::size_t r = groups.First[v]; r < groups.First[v + 1]; ++r)
    {
      const std::size_t i = groups.Rays[r];
      const auto        n = Self::UnitNormal(normals, i);
      const auto &      o = coords->ElementAt(i);
      double            u[3];
      for (unsigned int k = 0; k < 3; ++k)
      {
        u[k] = static_cast<double>(o[k]) - p[k];
      }
      const double a0 = n[0] * e1[0] + n[1] * e1[1] + n[2] * e1[2];
      const double a1 = n[0] * e2[0] + n[1] * e2[1] + n[2] * e2[2];
      const double nu = n[0] * u[0] + n[1] * u[1] + n[2] * u[2];
      const double b0 = (u[0] * e1[0] + u[1] * e1[1] + u[2] * e1[2]) - a0 * nu;
      const double b1 = (u[0] * e2[0] + u[1] * e2[1] + u[2] * e2[2]) - a1 * nu;
      double       w = 1.0;
      if (it > 0)
      {
        // Squared distance from the current x to the line: y^T H y - 2 b^T y + |u|^2 - nu^2.
        const double uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        const double yHy = y[0] * y[0] + y[1] * y[1] - (a0 * y[0] + a1 * y[1]) * (a0 * y[0] + a1 * y[1]);
        const double d2 = std::max(0.0, yHy - 2.0 * (b0 * y[0] + b1 * y[1]) + uu - nu * nu);
        w = 1.0 / (1.0 + d2 / (cauchy * cauchy));
      }
      h00 += w * (1.0 - a0 * a0);
      h01 += w * (-a0 * a1);
      h11 += w * (1.0 - a1 * a1);
      g0 += w * b0;
      g1 += w * b1;
      weightSum += w;
    }
    const std::array<double, 2> solution =
      Self::SolveTruncated(h00, h01, h11, g0, g1, std::max(m_MinimumDirectionWeight * weightSum, 1e-12));
    y[0] = solution[0];
    y[1] = solution[1];
    const double length = std::sqrt(y[0] * y[0] + y[1] * y[1]);
    if (length > maximumMove)
    {
      y[0] *= maximumMove / length;
      y[1] *= maximumMove / length;
    }
  }
  return std::array<double, 2>{ y[0], y[1] };
}

template <typename TPointSet>
std::array<double, 2>
CenterlineGraphRayRefinementFilter<TPointSet>::SolveTruncated(double h00,
                                                              double h01,
                                                              double h11,
                                                              double g0,
                                                              double g1,
                                                              double threshold)
{
  // The eigen-directions of the 2 x 2 matrix whose eigenvalue is below the
  // threshold are left alone (closed form: no library call is needed for
  // 2 x 2).
  const double mean = 0.5 * (h00 + h11);
  const double spread = std::sqrt(0.25 * (h00 - h11) * (h00 - h11) + h01 * h01);
  const double mu[2] = { mean + spread, mean - spread };
  double       q[2][2];
  if (std::abs(h01) > 1e-12 * std::max(1.0, mean))
  {
    const double qx = mu[0] - h11, qy = h01, qn = std::sqrt(qx * qx + qy * qy);
    q[0][0] = qx / qn;
    q[0][1] = qy / qn;
  }
  else
  {
    q[0][0] = h00 >= h11 ? 1.0 : 0.0;
    q[0][1] = h00 >= h11 ? 0.0 : 1.0;
  }
  q[1][0] = -q[0][1];
  q[1][1] = q[0][0];
  std::array<double, 2> y{ 0.0, 0.0 };
  for (unsigned int j = 0; j < 2; ++j)
  {
    if (mu[j] >= threshold)
    {
      const double c = (q[j][0] * g0 + q[j][1] * g1) / mu[j];
      y[0] += c * q[j][0];
      y[1] += c * q[j][1];
    }
  }
  return y;
}

template <typename TPointSet>
void
CenterlineGraphRayRefinementFilter<TPointSet>::SmoothDisplacements(
  const std::vector<GraphType::VertexIdList> & adjacency,
  Displacements &                              displacements) const
{
  // Jacobi sweeps: the mean over the moved vertex and its moved neighbours,
  // minus its component along the tangent.
  const std::size_t numberOfVertices = displacements.Moved.size();
  const auto &      moved = displacements.Moved;
  auto &            displacement = displacements.Displacement;
  for (unsigned int sweep = 0; sweep < m_SmoothingIterations; ++sweep)
  {
    std::vector<std::array<double, 3>> next = displacement;
    for (std::size_t v = 0; v < numberOfVertices; ++v)
    {
      if (!moved[v])
      {
        continue;
      }
      std::array<double, 3> sum = displacement[v];
      double                count = 1.0;
      for (const auto u : adjacency[v])
      {
        if (moved[u])
        {
          for (unsigned int k = 0; k < 3; ++k)
          {
            sum[k] += displacement[u][k];
          }
          count += 1.0;
        }
      }
      const auto & t = displacements.Tangent[v];
      double       along = 0.0;
      for (unsigned int k = 0; k < 3; ++k)
      {
        sum[k] /= count;
        along += sum[k] * t[k];
      }
      for (unsigned int k = 0; k < 3; ++k)
      {
        next[v][k] = sum[k] - along * t[k];
      }
    }
    displacement.swap(next);
  }
}

template <typename TPointSet>
std::vector<double>
CenterlineGraphRayRefinementFilter<TPointSet>::ApplyDisplacements(const Displacements & displacements,
                                                                  GraphType *           output)
{
  std::vector<double> moves;
  for (std::size_t v = 0; v < displacements.Moved.size(); ++v)
  {
    if (!displacements.Moved[v])
    {
      continue;
    }
    GraphType::Vertex vertex = output->GetVertex(static_cast<VertexIdType>(v));
    double            length2 = 0.0;
    for (unsigned int k = 0; k < 3; ++k)
    {
      vertex.Position[k] += displacements.Displacement[v][k];
      length2 += displacements.Displacement[v][k] * displacements.Displacement[v][k];
    }
    output->SetVertex(static_cast<VertexIdType>(v), vertex);
    moves.push_back(std::sqrt(length2));
  }
  return moves;
}

template <typename TPointSet>
double
CenterlineGraphRayRefinementFilter<TPointSet>::Median(std::vector<double> values)
{
  if (values.empty())
  {
    return 0.0;
  }
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

template <typename TPointSet>
void
CenterlineGraphRayRefinementFilter<TPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "GridStep: " << m_GridStep << std::endl;
  os << indent << "CaptureDistance: " << m_CaptureDistance << " (effective " << this->GetEffectiveCaptureDistance()
     << ")" << std::endl;
  os << indent << "MaximumDisplacement: " << m_MaximumDisplacement << " (effective "
     << this->GetEffectiveMaximumDisplacement() << ")" << std::endl;
  os << indent << "MinimumNumberOfRays: " << m_MinimumNumberOfRays << std::endl;
  os << indent << "MinimumDirectionWeight: " << m_MinimumDirectionWeight << std::endl;
  os << indent << "NumberOfIterations: " << m_NumberOfIterations << std::endl;
  os << indent << "SmoothingIterations: " << m_SmoothingIterations << std::endl;
  os << indent << "RayCentreNoise: " << m_RayCentreNoise << std::endl;
  os << indent << "NumberOfMovedVertices: " << m_NumberOfMovedVertices << std::endl;
  os << indent << "MedianDisplacement: " << m_MedianDisplacement << std::endl;
}
} // namespace itk

#endif
