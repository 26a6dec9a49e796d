/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvWoodKnots.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tubevote
{
namespace testing
{
namespace
{
constexpr double Pi = 3.14159265358979323846;

/** Evenly spaced value number ((k * stride) mod n) of n in [lo, hi]. */
double
Spread(unsigned int k, unsigned int stride, unsigned int n, double lo, double hi)
{
  if (n < 2)
    return 0.5 * (lo + hi);
  const unsigned int j = (k * stride) % n;
  return lo + (hi - lo) * static_cast<double>(j) / static_cast<double>(n - 1);
}

/** A stride coprime with n, so that (k * stride) mod n is a permutation. */
unsigned int
CoprimeStride(unsigned int n, unsigned int wanted)
{
  auto gcd = [](unsigned int a, unsigned int b) {
    while (b != 0)
    {
      const unsigned int t = a % b;
      a = b;
      b = t;
    }
    return a;
  };
  for (unsigned int s = wanted; s < wanted + n + 1; ++s)
  {
    if (n == 0 || gcd(s, n) == 1)
      return s;
  }
  return 1;
}

[[noreturn]] void
Fail(const std::string & message)
{
  throw std::invalid_argument("MakeWoodKnots: " + message);
}
} // namespace

double
WoodKnot::RadiusAt(double s) const
{
  const double t = std::clamp(s / Length, 0.0, 1.0);
  return PithRadius + t * (BaseRadius - PithRadius);
}

double
WoodKnot::AxisCoordinate(const Point3 & p) const
{
  return (p - Start) * Direction;
}

TubeTree
MakeWoodKnots(const WoodKnotsParameters & p, std::vector<WoodKnot> & knots)
{
  if (p.NumberOfKnots == 0)
    Fail("NumberOfKnots must be positive");
  if (!(p.MinimumAngle > 0.0) || !(p.MaximumAngle <= 90.0) || p.MinimumAngle > p.MaximumAngle)
    Fail("insertion angles must satisfy 0 < minimum <= maximum <= 90 degrees");
  if (!(p.MinimumLength > 0.0) || p.MinimumLength > p.MaximumLength)
    Fail("lengths must satisfy 0 < minimum <= maximum");
  if (!(p.PithRadius > 0.0) || !(p.MinimumBaseRadius > 0.0) || p.MinimumBaseRadius > p.MaximumBaseRadius)
    Fail("radii must be positive, minimum <= maximum");
  if (!(p.HeightStep > 0.0) || !(p.LogRadius > 0.0) || !(p.MaximumBaseRadiusRatio > 0.0))
    Fail("HeightStep, LogRadius and MaximumBaseRadiusRatio must be positive");

  const unsigned int n = p.NumberOfKnots;
  const unsigned int angleStride = CoprimeStride(n, 5);
  const unsigned int lengthStride = CoprimeStride(n, 7);
  const unsigned int radiusStride = CoprimeStride(n, 11);
  knots.clear();
  TubeTree tree;
  for (unsigned int k = 0; k < n; ++k)
  {
    WoodKnot knot;
    knot.PithHeight = p.FirstHeight + p.HeightStep * k;
    knot.Azimuth = std::fmod(p.AzimuthStep * k, 360.0);
    knot.InsertionAngle = Spread(k, angleStride, n, p.MinimumAngle, p.MaximumAngle);
    knot.Length = Spread(k, lengthStride, n, p.MinimumLength, p.MaximumLength);
    knot.BaseRadius = std::min(Spread(k, radiusStride, n, p.MinimumBaseRadius, p.MaximumBaseRadius),
                               p.MaximumBaseRadiusRatio * knot.Length);
    knot.PithRadius = std::min(p.PithRadius, knot.BaseRadius);
    const double theta = knot.InsertionAngle * Pi / 180.0;
    const double phi = knot.Azimuth * Pi / 180.0;
    knot.Direction = TubeTree::MakeVector(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                          std::cos(theta));
    knot.Start[0] = 0.0;
    knot.Start[1] = 0.0;
    knot.Start[2] = knot.PithHeight;
    knot.End = knot.Start + knot.Direction * knot.Length;
    const double reach = std::hypot(knot.End[0], knot.End[1]) + knot.BaseRadius;
    if (reach > p.LogRadius)
    {
      std::ostringstream s;
      s << "knot " << k << " reaches " << reach << " mm from the pith, beyond the log radius " << p.LogRadius;
      Fail(s.str());
    }
    tree.AddBranch({ knot.Start, knot.End }, { knot.PithRadius, knot.BaseRadius });
    knots.push_back(knot);
  }
  // Clearance: sample each knot's axis; the gap to knot b at an axis point c
  // of knot a is SegmentCanalDistance(c, b) - r_a(c).
  for (unsigned int a = 0; a < n; ++a)
  {
    const unsigned int samples = 200;
    for (unsigned int i = 0; i <= samples; ++i)
    {
      const double s = knots[a].Length * i / samples;
      const Point3 c = knots[a].Start + knots[a].Direction * s;
      for (unsigned int b = 0; b < n; ++b)
      {
        if (b == a)
          continue;
        const double gap = tree.SegmentCanalDistance(c, b, 0) - knots[a].RadiusAt(s);
        if (gap < p.MinimumClearance)
        {
          std::ostringstream m;
          m << "knots " << a << " and " << b << " are only " << gap << " mm apart (MinimumClearance "
            << p.MinimumClearance << ")";
          Fail(m.str());
        }
      }
    }
  }
  tree.SetExpectedTopology({ 0, 2 * n, n, 0 });
  return tree;
}
} // namespace testing
} // namespace tubevote
