/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvTubeRings_h
#define tvTubeRings_h

// Private helpers shared by the surface sampler and the mesh maker: circular
// cross-sections ("rings") of a branch with a twist-free frame, and the
// points of the canal surface on them. Not installed; not part of the API.

#include "tvTubeTree.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tubevote
{
namespace testing
{
namespace detail
{
constexpr double Pi = 3.14159265358979323846;

inline Vector3
Cross(const Vector3 & a, const Vector3 & b)
{
  return TubeTree::MakeVector(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

inline Vector3
Rotate(const Vector3 & v, const Vector3 & axis, double angle)
{
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return v * c + Cross(axis, v) * s + axis * ((axis * v) * (1.0 - c));
}

/** One cross-section: centre, radius, smooth unit tangent T and a frame with
 * U x V = T; Slope is dr/ds there. */
struct Ring
{
  Point3  Centre{ 0.0 };
  double  Radius{ 0.0 };
  Vector3 T{ 0.0 };
  Vector3 U{ 0.0 };
  Vector3 V{ 0.0 };
  double  Slope{ 0.0 };
};

/** Rings at uniform arc-length stations at most `step` apart, both ends
 * included for an open branch; a closed branch has no duplicate station at
 * the seam, and its frame twist is spread so the last ring meets the first. */
inline std::vector<Ring>
MakeRings(const TubeTree & tree, std::size_t branch, double step)
{
  const double      len = tree.GetBranchLength(branch);
  const bool        closed = tree.GetBranches()[branch].Closed;
  const auto        n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len / step - 1e-9)));
  const std::size_t count = closed ? n : n + 1;
  std::vector<Ring> rings(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    const AxisPoint a = tree.EvaluateBranch(branch, len * static_cast<double>(i) / static_cast<double>(n));
    Ring &          r = rings[i];
    r.Centre = a.Position;
    r.Radius = a.Radius;
    r.T = a.SmoothTangent;
    r.Slope = std::max(-0.99, std::min(0.99, a.RadiusSlope));
    Vector3 u;
    if (i == 0)
    {
      const Vector3 helper = std::abs(r.T[0]) < 0.9 ? TubeTree::MakeVector(1, 0, 0) : TubeTree::MakeVector(0, 1, 0);
      u = Cross(r.T, helper);
    }
    else
    {
      u = rings[i - 1].U - r.T * (rings[i - 1].U * r.T);
    }
    r.U = u / u.GetNorm();
    r.V = Cross(r.T, r.U);
  }
  if (closed && count > 1)
  {
    Vector3 last = rings.back().U - rings[0].T * (rings.back().U * rings[0].T);
    last /= last.GetNorm();
    const double alpha = std::atan2(Cross(last, rings[0].U) * rings[0].T, last * rings[0].U);
    for (std::size_t i = 1; i < count; ++i)
    {
      Ring & r = rings[i];
      r.U = Rotate(r.U, r.T, alpha * static_cast<double>(i) / static_cast<double>(count));
      r.V = Cross(r.T, r.U);
    }
  }
  return rings;
}

/** The unit outward normal of the canal surface at angle theta on a ring:
 * the envelope of the balls has m . T = -dr/ds. */
inline Vector3
RingNormal(const Ring & r, double theta)
{
  const double c = std::sqrt(1.0 - r.Slope * r.Slope);
  return r.T * (-r.Slope) + (r.U * std::cos(theta) + r.V * std::sin(theta)) * c;
}

inline Point3
RingPoint(const Ring & r, double theta)
{
  return r.Centre + RingNormal(r, theta) * r.Radius;
}

/** n unit vectors spread evenly over the sphere (Fibonacci lattice). */
inline std::vector<Vector3>
FibonacciSphere(std::size_t n)
{
  std::vector<Vector3> dirs(n);
  const double         golden = Pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i)
  {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n);
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(i);
    dirs[i] = TubeTree::MakeVector(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  return dirs;
}

/** Nodes whose spherical surface must be added: junctions and pass-through
 * nodes (degree >= 2) when fillJunctions, free ends (degree 1) when caps. */
inline std::vector<AxisNode>
SphereNodes(const TubeTree & tree, bool fillJunctions, bool caps)
{
  std::vector<AxisNode> out;
  for (const auto & node : tree.GetNodes())
  {
    if ((node.GetDegree() >= 2 && fillJunctions) || (node.GetDegree() == 1 && caps))
    {
      out.push_back(node);
    }
  }
  return out;
}
} // namespace detail
} // namespace testing
} // namespace tubevote

#endif
