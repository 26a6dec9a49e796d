/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvMurrayTree.h"
#include "tvRandom.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace tubevote
{
namespace testing
{
namespace
{
constexpr double Pi = 3.14159265358979323846;

void
Require(bool condition, const char * who, const char * what, double value)
{
  if (!condition)
  {
    std::ostringstream os;
    os << who << ": " << what << " (got " << value << ")";
    throw std::invalid_argument(os.str());
  }
}

Vector3
Cross(const Vector3 & a, const Vector3 & b)
{
  return TubeTree::MakeVector(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}

Vector3
Unit(const Vector3 & v)
{
  return v / v.GetNorm();
}

/** Any unit vector orthogonal to the unit vector d. */
Vector3
AnyOrthogonal(const Vector3 & d)
{
  const Vector3 helper = std::abs(d[0]) < 0.9 ? TubeTree::MakeVector(1, 0, 0) : TubeTree::MakeVector(0, 1, 0);
  return Unit(Cross(d, helper));
}

/** Rotates v about the unit axis by angle (Rodrigues). */
Vector3
Rotate(const Vector3 & v, const Vector3 & axis, double angle)
{
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return v * c + Cross(axis, v) * s + axis * ((axis * v) * (1.0 - c));
}

/** One axis segment with a linear radius, and its canal distance (the same
 * formula as TubeTree::SegmentCanalDistance). */
struct Segment
{
  Point3  A{ 0.0 };
  Vector3 U{ 0.0 };
  double  Length{ 0.0 };
  double  R0{ 0.0 };
  double  R1{ 0.0 };

  double
  CanalDistance(const Point3 & p) const
  {
    const Vector3 ap = p - A;
    const double  s0 = ap * U;
    const double  h2 = std::max(0.0, ap.GetSquaredNorm() - s0 * s0);
    const double  k = (R1 - R0) / Length;
    double        x = std::abs(k) < 1.0 ? s0 + k * std::sqrt(h2) / std::sqrt(1.0 - k * k) : (k > 0.0 ? Length : 0.0);
    x = std::min(std::max(x, 0.0), Length);
    return std::sqrt((x - s0) * (x - s0) + h2) - (R0 + k * x);
  }
};

/** A branch being grown: its polyline, segments and bounding box (axis
 * inflated by the radii). */
struct Branch
{
  std::vector<Point3>  Points;
  std::vector<double>  Radii;
  std::vector<Segment> Segments;
  Point3               Lower{ 0.0 };
  Point3               Upper{ 0.0 };
  std::size_t          Parent{ TubeTree::NoBranch };
  Vector3              PlaneNormal{ 0.0 }; ///< normal of the plane it was born in
  double               Length{ 0.0 };

  void
  Finish()
  {
    Segments.clear();
    Lower.Fill(std::numeric_limits<double>::infinity());
    Upper.Fill(-std::numeric_limits<double>::infinity());
    Length = 0.0;
    for (std::size_t i = 0; i < Points.size(); ++i)
    {
      for (unsigned d = 0; d < 3; ++d)
      {
        Lower[d] = std::min(Lower[d], Points[i][d] - Radii[i]);
        Upper[d] = std::max(Upper[d], Points[i][d] + Radii[i]);
      }
      if (i + 1 < Points.size())
      {
        Segment s;
        s.A = Points[i];
        const Vector3 d = Points[i + 1] - Points[i];
        s.Length = d.GetNorm();
        s.U = d / s.Length;
        s.R0 = Radii[i];
        s.R1 = Radii[i + 1];
        Segments.push_back(s);
        Length += s.Length;
      }
    }
  }

  Vector3
  EndDirection() const
  {
    return Segments.back().U;
  }
};

/** A sample of a candidate's axis: position, radius, arc length. */
struct Sample
{
  Point3 Position{ 0.0 };
  double Radius{ 0.0 };
  double ArcLength{ 0.0 };
};

class MurrayGrower
{
public:
  MurrayGrower(const MurrayTreeParameters & p)
    : m_P(p)
    , m_Random(p.Seed)
  {}

  TubeTree
  Grow(MurrayTreeStatistics & stats)
  {
    const Point3 origin(0.0);
    m_Branches.push_back(
      this->MakeBranch(origin, TubeTree::MakeVector(0, 0, 1), m_P.RootRadius, this->DrawLength(m_P.RootRadius)));
    m_Branches.back().PlaneNormal = TubeTree::MakeVector(1, 0, 0);

    // Largest start radius first, then creation order.
    auto later = [this](std::size_t a, std::size_t b) {
      const double ra = m_Branches[a].Radii.front(), rb = m_Branches[b].Radii.front();
      return ra != rb ? ra < rb : a > b;
    };
    std::priority_queue<std::size_t, std::vector<std::size_t>, decltype(later)> queue(later);
    queue.push(0);
    while (!queue.empty() && m_Branches.size() + 2 <= m_P.MaximumBranches)
    {
      const std::size_t b = queue.top();
      queue.pop();
      if (this->Split(b, stats))
      {
        ++stats.Splits;
        queue.push(m_Branches.size() - 2);
        queue.push(m_Branches.size() - 1);
      }
    }

    TubeTree tree;
    for (const Branch & br : m_Branches)
    {
      tree.AddBranch(br.Points, br.Radii);
    }
    stats.Tips = m_Branches.size() - stats.Splits;
    tree.SetExpectedTopology({ stats.Splits, stats.Tips + 1, 1, 0 });
    return tree;
  }

private:
  double
  DrawLength(double r)
  {
    return std::max(m_P.MinimumLength, m_Random.Uniform(m_P.MinimumLengthFactor, m_P.MaximumLengthFactor) * r);
  }

  /** A polyline of NumberOfSegments equal segments from start along dir (the
   * first segment exactly along dir), each later one turned by up to
   * CurvatureDegrees; radius r falling linearly to (1 - Taper) r. */
  Branch
  MakeBranch(const Point3 & start, const Vector3 & dir, double r, double length)
  {
    Branch            br;
    const std::size_t n = m_P.NumberOfSegments;
    const double      step = length / static_cast<double>(n);
    Vector3           d = dir;
    br.Points.push_back(start);
    br.Radii.push_back(r);
    for (std::size_t i = 1; i <= n; ++i)
    {
      if (i > 1)
      {
        const Vector3 axis = Rotate(AnyOrthogonal(d), d, m_Random.Uniform(0.0, 2.0 * Pi));
        d = Unit(Rotate(d, axis, m_Random.Uniform(0.0, m_P.CurvatureDegrees * Pi / 180.0)));
      }
      br.Points.push_back(br.Points.back() + d * step);
      br.Radii.push_back(r * (1.0 - m_P.Taper * static_cast<double>(i) / static_cast<double>(n)));
    }
    br.Finish();
    return br;
  }

  /** Samples of a branch's axis every <= 0.25 x its smallest radius. */
  static std::vector<Sample>
  SampleBranch(const Branch & br, double & step)
  {
    step = 0.25 * *std::min_element(br.Radii.begin(), br.Radii.end());
    std::vector<Sample> samples;
    double              arc = 0.0;
    for (const Segment & s : br.Segments)
    {
      const auto n = static_cast<std::size_t>(std::ceil(s.Length / step));
      for (std::size_t i = 0; i < n; ++i)
      {
        const double t = static_cast<double>(i) / static_cast<double>(n);
        samples.push_back({ s.A + s.U * (t * s.Length), s.R0 + t * (s.R1 - s.R0), arc + t * s.Length });
      }
      arc += s.Length;
    }
    samples.push_back({ br.Points.back(), br.Radii.back(), arc });
    return samples;
  }

  /** True when every ball of the candidate keeps Clearance (plus half the
   * sampling step, which bounds the sampling error) from `other`; for an
   * adjacent branch, samples within `zone` of arc length of the shared node
   * are not tested. */
  bool
  Clears(const Branch & candidate, const Branch & other, bool adjacent, double zone) const
  {
    for (unsigned d = 0; d < 3; ++d)
    {
      if (candidate.Lower[d] - m_P.Clearance - 1.0 > other.Upper[d] ||
          candidate.Upper[d] + m_P.Clearance + 1.0 < other.Lower[d])
      {
        return true;
      }
    }
    double                    step = 0.0;
    const std::vector<Sample> samples = SampleBranch(candidate, step);
    const double              limit = m_P.Clearance + 0.5 * step;
    for (const Sample & c : samples)
    {
      if (adjacent && c.ArcLength < zone)
      {
        continue;
      }
      for (const Segment & s : other.Segments)
      {
        if (s.CanalDistance(c.Position) - c.Radius < limit)
        {
          return false;
        }
      }
    }
    return true;
  }

  bool
  Split(std::size_t b, MurrayTreeStatistics & stats)
  {
    const Branch parent = m_Branches[b];
    const double r0 = parent.Radii.back();
    const double t3 = m_P.TerminalRadius * m_P.TerminalRadius * m_P.TerminalRadius;
    if (r0 * r0 * r0 < 2.0 * t3)
    {
      return false; // even a symmetric split would give daughters thinner than TerminalRadius
    }
    // The drawn ratio, raised if needed so that r2 >= TerminalRadius.
    const double lambda =
      std::min(1.0, std::max(m_Random.Uniform(m_P.MinimumRadiusRatio, 1.0), std::cbrt(t3 / (r0 * r0 * r0 - t3))));
    const double r1 = r0 / std::cbrt(1.0 + lambda * lambda * lambda);
    const double r2 = lambda * r1;
    const double  r02 = r0 * r0, r04 = r02 * r02, r14 = r1 * r1 * r1 * r1, r24 = r2 * r2 * r2 * r2;
    const double  theta1 = std::acos(std::min(1.0, std::max(-1.0, (r04 + r14 - r24) / (2.0 * r02 * r1 * r1))));
    const double  theta2 = std::acos(std::min(1.0, std::max(-1.0, (r04 + r24 - r14) / (2.0 * r02 * r2 * r2))));
    const Vector3 d = parent.EndDirection();
    Vector3       n0 = parent.PlaneNormal - d * (parent.PlaneNormal * d);
    n0 = n0.GetNorm() > 1e-6 ? Unit(n0) : AnyOrthogonal(d);
    const double zone = 2.5 * (r0 + m_P.Clearance);
    for (std::size_t attempt = 0; attempt < m_P.MaximumAttempts; ++attempt)
    {
      const Vector3 n = Unit(Rotate(n0, d, m_Random.Uniform(0.0, 2.0 * Pi)));
      Branch        c1 = this->MakeBranch(parent.Points.back(), Unit(Rotate(d, n, theta1)), r1, this->DrawLength(r1));
      Branch        c2 = this->MakeBranch(parent.Points.back(), Unit(Rotate(d, n, -theta2)), r2, this->DrawLength(r2));
      bool          ok = this->Clears(c2, c1, true, zone);
      for (std::size_t k = 0; k < m_Branches.size() && ok; ++k)
      {
        ok = this->Clears(c1, m_Branches[k], k == b, zone) && this->Clears(c2, m_Branches[k], k == b, zone);
      }
      if (ok)
      {
        c1.Parent = c2.Parent = b;
        c1.PlaneNormal = c2.PlaneNormal = n;
        m_Branches.push_back(std::move(c1));
        m_Branches.push_back(std::move(c2));
        return true;
      }
      ++stats.RejectedCandidates;
    }
    ++stats.BlockedSplits;
    return false;
  }

  const MurrayTreeParameters & m_P;
  RandomSource                 m_Random;
  std::vector<Branch>          m_Branches;
};
} // namespace

TubeTree
MakeMurrayTree(const MurrayTreeParameters & p, MurrayTreeStatistics * statistics)
{
  const char * who = "MakeMurrayTree";
  Require(p.RootRadius > 0.0 && std::isfinite(p.RootRadius), who, "RootRadius must be positive", p.RootRadius);
  Require(p.TerminalRadius > 0.0 && p.TerminalRadius <= p.RootRadius, who,
          "TerminalRadius must be in (0, RootRadius]", p.TerminalRadius);
  Require(p.MaximumBranches >= 1, who, "MaximumBranches must be >= 1", static_cast<double>(p.MaximumBranches));
  Require(p.MinimumRadiusRatio > 0.0 && p.MinimumRadiusRatio <= 1.0, who, "MinimumRadiusRatio must be in (0, 1]",
          p.MinimumRadiusRatio);
  Require(p.MinimumLengthFactor > 0.0, who, "MinimumLengthFactor must be positive", p.MinimumLengthFactor);
  Require(p.MaximumLengthFactor >= p.MinimumLengthFactor, who, "MaximumLengthFactor must be >= MinimumLengthFactor",
          p.MaximumLengthFactor);
  Require(p.MinimumLength > 0.0, who, "MinimumLength must be positive", p.MinimumLength);
  Require(p.Taper >= 0.0 && p.Taper <= 0.5, who, "Taper must be in [0, 0.5]", p.Taper);
  Require(p.NumberOfSegments >= 1, who, "NumberOfSegments must be >= 1", static_cast<double>(p.NumberOfSegments));
  Require(p.CurvatureDegrees >= 0.0 && p.CurvatureDegrees < 90.0, who, "CurvatureDegrees must be in [0, 90)",
          p.CurvatureDegrees);
  Require(p.Clearance >= 0.0, who, "Clearance must be >= 0", p.Clearance);
  MurrayTreeStatistics stats;
  MurrayGrower         grower(p);
  TubeTree             tree = grower.Grow(stats);
  if (statistics != nullptr)
  {
    *statistics = stats;
  }
  return tree;
}

TubeTree
MakeArteryVeinPair(const ArteryVeinParameters & p)
{
  const char * who = "MakeArteryVeinPair";
  Require(p.ArteryRadius > 0.0 && p.VeinRadius > 0.0, who, "trunk radii must be positive",
          std::min(p.ArteryRadius, p.VeinRadius));
  Require(p.BranchRadius > 0.0 && p.BranchRadius < std::min(p.ArteryRadius, p.VeinRadius), who,
          "BranchRadius must be positive and below both trunk radii", p.BranchRadius);
  Require(p.Length > 4.0 * std::max(p.ArteryRadius, p.VeinRadius), who, "Length must exceed 4 trunk radii", p.Length);
  Require(p.BranchLength > 2.0 * std::max(p.ArteryRadius, p.VeinRadius), who,
          "BranchLength must exceed 2 trunk radii", p.BranchLength);
  Require(-p.Gap < std::min(p.ArteryRadius, p.VeinRadius), who, "an overlap (-Gap) must be below the thinner radius",
          p.Gap);
  Require(p.BranchAngleDegrees >= 20.0 && p.BranchAngleDegrees <= 90.0, who,
          "BranchAngleDegrees must be in [20, 90]", p.BranchAngleDegrees);
  const double a = p.BranchAngleDegrees * Pi / 180.0;
  TubeTree     tree;
  auto         addTree = [&](double x, double r, double zSplit, double side) {
    Point3 bottom(0.0), split(0.0), top(0.0);
    bottom[0] = split[0] = top[0] = x;
    split[2] = zSplit;
    top[2] = p.Length;
    tree.AddBranch({ bottom, split }, { r, r });
    tree.AddBranch({ split, top }, { r, r });
    const Point3 end = split + TubeTree::MakeVector(side * std::sin(a), 0.0, std::cos(a)) * p.BranchLength;
    tree.AddBranch({ split, end }, { p.BranchRadius, 0.75 * p.BranchRadius });
  };
  addTree(-(p.ArteryRadius + 0.5 * p.Gap), p.ArteryRadius, 0.35 * p.Length, -1.0);
  addTree(p.VeinRadius + 0.5 * p.Gap, p.VeinRadius, 0.6 * p.Length, 1.0);
  tree.SetExpectedTopology({ 2, 6, 2, 0 });
  return tree;
}

TubeTree
MakeRightAngleBranch(const RightAngleBranchParameters & p)
{
  const char * who = "MakeRightAngleBranch";
  Require(p.TrunkRadius > 0.0 && p.BranchRadius > 0.0, who, "radii must be positive",
          std::min(p.TrunkRadius, p.BranchRadius));
  Require(p.BranchRadius < p.TrunkRadius, who, "BranchRadius must be below TrunkRadius", p.BranchRadius);
  Require(p.TrunkLength > 4.0 * p.TrunkRadius, who, "TrunkLength must exceed 4 trunk radii", p.TrunkLength);
  Require(p.BranchLength > p.TrunkRadius + 4.0 * p.BranchRadius, who,
          "BranchLength must exceed TrunkRadius + 4 BranchRadius", p.BranchLength);
  Point3 bottom(0.0), top(0.0), end(0.0);
  bottom[2] = -0.5 * p.TrunkLength;
  top[2] = 0.5 * p.TrunkLength;
  end[0] = p.BranchLength;
  TubeTree tree;
  tree.AddBranch({ bottom, Point3(0.0) }, { p.TrunkRadius, p.TrunkRadius });
  tree.AddBranch({ Point3(0.0), top }, { p.TrunkRadius, p.TrunkRadius });
  tree.AddBranch({ Point3(0.0), end }, { p.BranchRadius, p.BranchRadius });
  tree.SetExpectedTopology({ 1, 3, 1, 0 });
  return tree;
}

} // namespace testing
} // namespace tubevote
