/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvTubeTree.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace tubevote
{
namespace testing
{
namespace
{
constexpr double Pi = 3.14159265358979323846;
constexpr double NodeMergeTolerance = 1e-6; // mm

void
Require(bool condition, const char * what, double value)
{
  if (!condition)
  {
    std::ostringstream os;
    os << "TubeTree: " << what << " (got " << value << ")";
    throw std::invalid_argument(os.str());
  }
}

Vector3
Normalized(const Vector3 & v)
{
  const double n = v.GetNorm();
  if (!(n > 0.0) || !std::isfinite(n))
  {
    throw std::invalid_argument("TubeTree: zero or non-finite direction vector");
  }
  return v / n;
}

Vector3
Cross(const Vector3 & a, const Vector3 & b)
{
  return TubeTree::MakeVector(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

/** Any unit vector orthogonal to d (d unit). */
Vector3
AnyOrthogonal(const Vector3 & d)
{
  const Vector3 helper = std::abs(d[0]) < 0.9 ? TubeTree::MakeVector(1, 0, 0) : TubeTree::MakeVector(0, 1, 0);
  return Normalized(Cross(d, helper));
}

/** Rotates v about the unit axis by angle (Rodrigues). */
Vector3
Rotate(const Vector3 & v, const Vector3 & axis, double angle)
{
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return v * c + Cross(axis, v) * s + axis * ((axis * v) * (1.0 - c));
}

/** Number of polyline segments so that the sagitta over an arc of the given
 * length and radius of curvature stays below tol. */
std::size_t
ArcSegments(double arcLength, double curvatureRadius, double tol)
{
  const double dphi = 2.0 * std::acos(std::max(-1.0, 1.0 - tol / curvatureRadius));
  const auto   n = static_cast<std::size_t>(std::ceil(arcLength / curvatureRadius / dphi));
  return std::max<std::size_t>(n, 8);
}
} // namespace

std::size_t
TubeTree::AddBranch(std::vector<Point3> points, std::vector<double> radii, bool closed)
{
  if (points.size() != radii.size())
  {
    throw std::invalid_argument("TubeTree::AddBranch: points and radii differ in size");
  }
  Require(points.size() >= (closed ? 3u : 2u), "a branch needs at least 2 points (3 if closed)",
          static_cast<double>(points.size()));
  for (double r : radii)
  {
    Require(r > 0.0 && std::isfinite(r), "radii must be positive and finite", r);
  }
  TubeBranch branch;
  branch.Points = std::move(points);
  branch.Radii = std::move(radii);
  branch.Closed = closed;
  std::vector<double> cumulative(1, 0.0);
  const std::size_t   n = branch.Points.size();
  for (std::size_t i = 0; i < branch.GetNumberOfSegments(); ++i)
  {
    const double len = branch.Points[i].EuclideanDistanceTo(branch.Points[(i + 1) % n]);
    Require(len > 1e-9 && std::isfinite(len), "consecutive branch points must differ", len);
    cumulative.push_back(cumulative.back() + len);
  }
  m_Branches.push_back(std::move(branch));
  m_Cumulative.push_back(std::move(cumulative));
  return m_Branches.size() - 1;
}

std::size_t
TubeTree::GetNumberOfSegments() const
{
  std::size_t n = 0;
  for (const auto & b : m_Branches)
  {
    n += b.GetNumberOfSegments();
  }
  return n;
}

double
TubeTree::GetBranchLength(std::size_t branch) const
{
  if (branch >= m_Branches.size())
  {
    throw std::invalid_argument("TubeTree::GetBranchLength: branch index out of range");
  }
  return m_Cumulative[branch].back();
}

double
TubeTree::GetTotalLength() const
{
  double len = 0.0;
  for (const auto & c : m_Cumulative)
  {
    len += c.back();
  }
  return len;
}

double
TubeTree::GetMinimumRadius() const
{
  double r = std::numeric_limits<double>::infinity();
  for (const auto & b : m_Branches)
  {
    r = std::min(r, *std::min_element(b.Radii.begin(), b.Radii.end()));
  }
  return r;
}

double
TubeTree::GetMaximumRadius() const
{
  double r = 0.0;
  for (const auto & b : m_Branches)
  {
    r = std::max(r, *std::max_element(b.Radii.begin(), b.Radii.end()));
  }
  return r;
}

void
TubeTree::GetBounds(Point3 & lower, Point3 & upper) const
{
  lower.Fill(std::numeric_limits<double>::infinity());
  upper.Fill(-std::numeric_limits<double>::infinity());
  for (const auto & b : m_Branches)
  {
    for (std::size_t i = 0; i < b.Points.size(); ++i)
    {
      for (unsigned d = 0; d < 3; ++d)
      {
        lower[d] = std::min(lower[d], b.Points[i][d] - b.Radii[i]);
        upper[d] = std::max(upper[d], b.Points[i][d] + b.Radii[i]);
      }
    }
  }
}

TubeTree::Segment
TubeTree::GetSegment(std::size_t branch, std::size_t segment) const
{
  const TubeBranch & b = m_Branches[branch];
  const std::size_t  j = (segment + 1) % b.Points.size();
  Segment            s;
  s.A = b.Points[segment];
  const Vector3 d = b.Points[j] - b.Points[segment];
  s.Length = d.GetNorm();
  s.U = d / s.Length;
  s.R0 = b.Radii[segment];
  s.R1 = b.Radii[j];
  return s;
}

Vector3
TubeTree::VertexTangent(std::size_t branch, std::size_t vertex) const
{
  const TubeBranch & b = m_Branches[branch];
  const std::size_t  n = b.Points.size();
  const std::size_t  nseg = b.GetNumberOfSegments();
  Vector3            t(0.0);
  if (vertex < nseg)
  {
    t += this->GetSegment(branch, vertex).U;
  }
  if (vertex > 0)
  {
    t += this->GetSegment(branch, vertex - 1).U;
  }
  else if (b.Closed)
  {
    t += this->GetSegment(branch, n - 1).U;
  }
  const double norm = t.GetNorm();
  if (norm < 1e-12) // a hairpin: fall back on the outgoing direction
  {
    return this->GetSegment(branch, std::min(vertex, nseg - 1)).U;
  }
  return t / norm;
}

AxisPoint
TubeTree::MakeAxisPoint(std::size_t branch, std::size_t segment, double t) const
{
  const Segment s = this->GetSegment(branch, segment);
  AxisPoint     a;
  a.Position = s.A + s.U * (t * s.Length);
  a.Radius = s.R0 + t * (s.R1 - s.R0);
  a.Branch = branch;
  a.Segment = segment;
  a.T = t;
  a.ArcLength = m_Cumulative[branch][segment] + t * s.Length;
  a.Direction = s.U;
  const std::size_t n = m_Branches[branch].Points.size();
  const Vector3     smooth = this->VertexTangent(branch, segment) * (1.0 - t) +
                         this->VertexTangent(branch, (segment + 1) % n) * t;
  const double norm = smooth.GetNorm();
  a.SmoothTangent = norm > 1e-12 ? Vector3(smooth / norm) : s.U;
  a.RadiusSlope = (s.R1 - s.R0) / s.Length;
  return a;
}

AxisPoint
TubeTree::EvaluateBranch(std::size_t branch, double s) const
{
  if (branch >= m_Branches.size())
  {
    throw std::invalid_argument("TubeTree::EvaluateBranch: branch index out of range");
  }
  const std::vector<double> & cum = m_Cumulative[branch];
  s = std::min(std::max(s, 0.0), cum.back());
  auto        it = std::upper_bound(cum.begin(), cum.end(), s);
  std::size_t seg = it == cum.begin() ? 0 : static_cast<std::size_t>(it - cum.begin()) - 1;
  seg = std::min(seg, m_Branches[branch].GetNumberOfSegments() - 1);
  const double len = cum[seg + 1] - cum[seg];
  const double t = std::min(1.0, std::max(0.0, (s - cum[seg]) / len));
  return this->MakeAxisPoint(branch, seg, t);
}

AxisQuery
TubeTree::FindClosestAxisPoint(const Point3 & p) const
{
  if (m_Branches.empty())
  {
    throw std::invalid_argument("TubeTree::FindClosestAxisPoint: empty tree");
  }
  double      best = std::numeric_limits<double>::infinity();
  std::size_t bestBranch = 0, bestSegment = 0;
  double      bestT = 0.0;
  for (std::size_t b = 0; b < m_Branches.size(); ++b)
  {
    const std::size_t nseg = m_Branches[b].GetNumberOfSegments();
    for (std::size_t i = 0; i < nseg; ++i)
    {
      const Segment s = this->GetSegment(b, i);
      const Vector3 ap = p - s.A;
      const double  proj = std::min(std::max(ap * s.U, 0.0), s.Length);
      const double  d2 = (ap - s.U * proj).GetSquaredNorm();
      if (d2 < best)
      {
        best = d2;
        bestBranch = b;
        bestSegment = i;
        bestT = proj / s.Length;
      }
    }
  }
  AxisQuery q;
  q.Point = this->MakeAxisPoint(bestBranch, bestSegment, bestT);
  q.Distance = std::sqrt(best);
  return q;
}

double
TubeTree::SegmentCanalDistance(const Point3 & p, std::size_t branch, std::size_t segment) const
{
  const Segment s = this->GetSegment(branch, segment);
  const Vector3 ap = p - s.A;
  const double  s0 = ap * s.U;
  const double  h2 = std::max(0.0, ap.GetSquaredNorm() - s0 * s0);
  const double  k = (s.R1 - s.R0) / s.Length;
  // f(x) = sqrt((x - s0)^2 + h^2) - (R0 + k x) is convex in x; its minimiser
  // on the line is x* = s0 + k h / sqrt(1 - k^2) when |k| < 1.
  double x;
  if (std::abs(k) < 1.0)
  {
    x = s0 + k * std::sqrt(h2) / std::sqrt(1.0 - k * k);
  }
  else
  {
    x = k > 0.0 ? s.Length : 0.0; // one end ball contains the whole segment
  }
  x = std::min(std::max(x, 0.0), s.Length);
  return std::sqrt((x - s0) * (x - s0) + h2) - (s.R0 + k * x);
}

double
TubeTree::CanalDistance(const Point3 & p, std::size_t excludeBranch) const
{
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < m_Branches.size(); ++b)
  {
    if (b == excludeBranch)
    {
      continue;
    }
    const std::size_t nseg = m_Branches[b].GetNumberOfSegments();
    for (std::size_t i = 0; i < nseg; ++i)
    {
      best = std::min(best, this->SegmentCanalDistance(p, b, i));
    }
  }
  return best;
}

std::vector<AxisPoint>
TubeTree::SampleAxis(double step) const
{
  Require(step > 0.0 && std::isfinite(step), "SampleAxis step must be positive", step);
  std::vector<AxisPoint> samples;
  for (std::size_t b = 0; b < m_Branches.size(); ++b)
  {
    const double      len = this->GetBranchLength(b);
    const auto        n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len / step - 1e-9)));
    const std::size_t last = m_Branches[b].Closed ? n - 1 : n;
    for (std::size_t i = 0; i <= last; ++i)
    {
      samples.push_back(this->EvaluateBranch(b, len * static_cast<double>(i) / static_cast<double>(n)));
    }
  }
  return samples;
}

std::vector<AxisNode>
TubeTree::GetNodes() const
{
  std::vector<AxisNode> nodes;
  for (std::size_t b = 0; b < m_Branches.size(); ++b)
  {
    const TubeBranch & br = m_Branches[b];
    if (br.Closed)
    {
      continue;
    }
    for (bool last : { false, true })
    {
      const Point3 & p = last ? br.Points.back() : br.Points.front();
      const double   r = last ? br.Radii.back() : br.Radii.front();
      AxisNode *     found = nullptr;
      for (auto & node : nodes)
      {
        if (node.Position.EuclideanDistanceTo(p) < NodeMergeTolerance)
        {
          found = &node;
          break;
        }
      }
      if (found == nullptr)
      {
        nodes.emplace_back();
        found = &nodes.back();
        found->Position = p;
      }
      found->Radius = std::max(found->Radius, r);
      found->Ends.emplace_back(b, last);
    }
  }
  return nodes;
}

std::vector<Point3>
TubeTree::GetEndpoints() const
{
  std::vector<Point3> ends;
  for (const auto & node : this->GetNodes())
  {
    if (node.GetDegree() == 1)
    {
      ends.push_back(node.Position);
    }
  }
  return ends;
}

TopologyCounts
TubeTree::ComputeTopology() const
{
  const std::vector<AxisNode> nodes = this->GetNodes();
  TopologyCounts              counts;
  // Union-find over nodes; open branches are edges between their end nodes.
  std::vector<std::size_t> parent(nodes.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::function<std::size_t(std::size_t)> find = [&](std::size_t i) {
    return parent[i] == i ? i : (parent[i] = find(parent[i]));
  };
  std::vector<std::array<std::size_t, 2>> branchNodes(m_Branches.size(), { NoBranch, NoBranch });
  for (std::size_t n = 0; n < nodes.size(); ++n)
  {
    for (const auto & end : nodes[n].Ends)
    {
      branchNodes[end.first][end.second ? 1 : 0] = n;
    }
    if (nodes[n].GetDegree() == 1)
    {
      ++counts.Endpoints;
    }
    else if (nodes[n].GetDegree() >= 3)
    {
      ++counts.Junctions;
    }
  }
  std::size_t openBranches = 0;
  for (std::size_t b = 0; b < m_Branches.size(); ++b)
  {
    if (m_Branches[b].Closed)
    {
      ++counts.Components;
      ++counts.Cycles;
      continue;
    }
    ++openBranches;
    parent[find(branchNodes[b][0])] = find(branchNodes[b][1]);
  }
  std::size_t nodeComponents = 0;
  for (std::size_t n = 0; n < nodes.size(); ++n)
  {
    nodeComponents += find(n) == n ? 1 : 0;
  }
  counts.Components += nodeComponents;
  counts.Cycles += openBranches + nodeComponents - nodes.size();
  return counts;
}

// ----------------------------------------------------------------- builders

TubeTree
TubeTree::MakeCylinder(double length, double radius, const Vector3 & direction, const Point3 & centre)
{
  Require(length > 0.0, "cylinder length must be positive", length);
  Require(radius > 0.0, "cylinder radius must be positive", radius);
  const Vector3 u = Normalized(direction);
  TubeTree      tree;
  tree.AddBranch({ centre - u * (0.5 * length), centre + u * (0.5 * length) }, { radius, radius });
  tree.SetExpectedTopology({ 0, 2, 1, 0 });
  return tree;
}

TubeTree
TubeTree::MakeCone(double length, double r0, double r1, const Vector3 & direction, const Point3 & centre)
{
  Require(length > 0.0, "cone length must be positive", length);
  Require(r0 > 0.0 && r1 > 0.0, "cone radii must be positive", std::min(r0, r1));
  Require(std::abs(r1 - r0) < length, "cone |r1 - r0| must be smaller than its length", std::abs(r1 - r0));
  const Vector3 u = Normalized(direction);
  TubeTree      tree;
  tree.AddBranch({ centre - u * (0.5 * length), centre + u * (0.5 * length) }, { r0, r1 });
  tree.SetExpectedTopology({ 0, 2, 1, 0 });
  return tree;
}

TubeTree
TubeTree::MakeTorusArc(double majorRadius, double minorRadius, double angleDegrees)
{
  Require(minorRadius > 0.0, "torus minor radius must be positive", minorRadius);
  Require(majorRadius > minorRadius, "torus major radius must exceed the minor radius", majorRadius);
  Require(angleDegrees > 0.0 && angleDegrees < 360.0, "torus arc angle must be in (0, 360) degrees", angleDegrees);
  const double        angle = angleDegrees * Pi / 180.0;
  const std::size_t   n = ArcSegments(angle * majorRadius, majorRadius, 0.002 * minorRadius);
  std::vector<Point3> pts;
  for (std::size_t i = 0; i <= n; ++i)
  {
    const double phi = angle * static_cast<double>(i) / static_cast<double>(n);
    Point3       p;
    p[0] = majorRadius * std::cos(phi);
    p[1] = majorRadius * std::sin(phi);
    p[2] = 0.0;
    pts.push_back(p);
  }
  TubeTree tree;
  tree.AddBranch(pts, std::vector<double>(pts.size(), minorRadius));
  tree.SetExpectedTopology({ 0, 2, 1, 0 });
  return tree;
}

TubeTree
TubeTree::MakeTorus(double majorRadius, double minorRadius)
{
  Require(minorRadius > 0.0, "torus minor radius must be positive", minorRadius);
  Require(majorRadius > minorRadius, "torus major radius must exceed the minor radius", majorRadius);
  const std::size_t   n = ArcSegments(2.0 * Pi * majorRadius, majorRadius, 0.002 * minorRadius);
  std::vector<Point3> pts;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double phi = 2.0 * Pi * static_cast<double>(i) / static_cast<double>(n);
    Point3       p;
    p[0] = majorRadius * std::cos(phi);
    p[1] = majorRadius * std::sin(phi);
    p[2] = 0.0;
    pts.push_back(p);
  }
  TubeTree tree;
  tree.AddBranch(pts, std::vector<double>(pts.size(), minorRadius), true);
  tree.SetExpectedTopology({ 0, 0, 1, 1 });
  return tree;
}

TubeTree
TubeTree::MakeYBranch(const YBranchParameters & p)
{
  Require(p.TrunkRadius > 0.0 && p.DaughterRadius1 > 0.0 && p.DaughterRadius2 > 0.0, "Y-branch radii must be positive",
          std::min({ p.TrunkRadius, p.DaughterRadius1, p.DaughterRadius2 }));
  Require(p.AngleDegrees >= 35.0 && p.AngleDegrees <= 170.0, "Y-branch angle must be in [35, 170] degrees",
          p.AngleDegrees);
  Require(p.TrunkLength >= 4.0 * p.TrunkRadius, "Y-branch trunk must be at least 4 radii long", p.TrunkLength);
  Require(p.DaughterLength >= 4.0 * std::max(p.DaughterRadius1, p.DaughterRadius2),
          "Y-branch daughters must be at least 4 radii long", p.DaughterLength);
  const double half = 0.5 * p.AngleDegrees * Pi / 180.0;
  const Point3 junction(0.0);
  Point3       root(0.0);
  root[2] = -p.TrunkLength;
  const Vector3 d1 = MakeVector(std::sin(half), 0.0, std::cos(half));
  const Vector3 d2 = MakeVector(-std::sin(half), 0.0, std::cos(half));
  TubeTree      tree;
  tree.AddBranch({ root, junction }, { p.TrunkRadius, p.TrunkRadius });
  tree.AddBranch({ junction, junction + d1 * p.DaughterLength }, { p.DaughterRadius1, p.DaughterRadius1 });
  tree.AddBranch({ junction, junction + d2 * p.DaughterLength }, { p.DaughterRadius2, p.DaughterRadius2 });
  tree.SetExpectedTopology({ 1, 3, 1, 0 });
  return tree;
}

TubeTree
TubeTree::MakeBinaryTree(const BinaryTreeParameters & p)
{
  const std::size_t levels = p.LevelRadii.size();
  if (levels == 0 || p.LevelLengths.size() != levels)
  {
    throw std::invalid_argument("TubeTree::MakeBinaryTree: LevelRadii and LevelLengths must be non-empty and equal in size");
  }
  Require(p.AngleDegrees >= 35.0 && p.AngleDegrees <= 170.0, "binary tree angle must be in [35, 170] degrees",
          p.AngleDegrees);
  for (std::size_t k = 0; k < levels; ++k)
  {
    Require(p.LevelRadii[k] > 0.0, "binary tree radii must be positive", p.LevelRadii[k]);
    Require(p.LevelLengths[k] >= 4.0 * p.LevelRadii[k], "binary tree branches must be at least 4 radii long",
            p.LevelLengths[k]);
  }
  const double half = 0.5 * p.AngleDegrees * Pi / 180.0;
  TubeTree     tree;
  Point3       root(0.0);
  root[2] = -p.LevelLengths[0];
  tree.AddBranch({ root, Point3(0.0) }, { p.LevelRadii[0], p.LevelRadii[0] });
  // Recursive growth: (start point, direction, bending-plane normal, level).
  std::function<void(const Point3 &, const Vector3 &, const Vector3 &, std::size_t)> grow =
    [&](const Point3 & start, const Vector3 & dir, const Vector3 & bendAxis, std::size_t level) {
      if (level >= levels)
      {
        return;
      }
      for (double sign : { 1.0, -1.0 })
      {
        const Vector3 d = Rotate(dir, bendAxis, sign * half);
        const Point3  end = start + d * p.LevelLengths[level];
        tree.AddBranch({ start, end }, { p.LevelRadii[level], p.LevelRadii[level] });
        // Turn the bending plane by 90 degrees about the new direction.
        grow(end, d, Normalized(Cross(d, bendAxis)), level + 1);
      }
    };
  grow(Point3(0.0), MakeVector(0, 0, 1), MakeVector(0, 1, 0), 1);
  const std::size_t leaves = std::size_t(1) << (levels - 1);
  tree.SetExpectedTopology({ leaves - 1, leaves + 1, 1, 0 });
  return tree;
}

TubeTree
TubeTree::MakeHelix(const HelixParameters & p)
{
  Require(p.TubeRadius > 0.0, "helix tube radius must be positive", p.TubeRadius);
  Require(p.HelixRadius > 0.0, "helix radius must be positive", p.HelixRadius);
  Require(p.Turns > 0.0, "helix turns must be positive", p.Turns);
  Require(p.Pitch > 2.0 * p.TubeRadius, "helix pitch must exceed twice the tube radius", p.Pitch);
  const double b = p.Pitch / (2.0 * Pi);
  const double curvatureRadius = (p.HelixRadius * p.HelixRadius + b * b) / p.HelixRadius;
  Require(curvatureRadius > p.TubeRadius, "helix radius of curvature must exceed the tube radius", curvatureRadius);
  const double        totalAngle = 2.0 * Pi * p.Turns;
  const double        speed = std::sqrt(p.HelixRadius * p.HelixRadius + b * b);
  const std::size_t   n = ArcSegments(totalAngle * speed, curvatureRadius, 0.002 * p.TubeRadius);
  std::vector<Point3> pts;
  for (std::size_t i = 0; i <= n; ++i)
  {
    const double phi = totalAngle * static_cast<double>(i) / static_cast<double>(n);
    Point3       q;
    q[0] = p.HelixRadius * std::cos(phi);
    q[1] = p.HelixRadius * std::sin(phi);
    q[2] = b * phi;
    pts.push_back(q);
  }
  TubeTree tree;
  tree.AddBranch(pts, std::vector<double>(pts.size(), p.TubeRadius));
  tree.SetExpectedTopology({ 0, 2, 1, 0 });
  return tree;
}

} // namespace testing
} // namespace tubevote
