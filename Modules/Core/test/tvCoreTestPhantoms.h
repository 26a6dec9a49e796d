/*=========================================================================
 *  TubeVote: small analytic oriented-point samplers for the Core tests.
 *  (The shared, fuller phantom generator lives in Testing/Phantoms; the
 *  Core tests keep their own few lines so they test the filters alone.)
 *=========================================================================*/
#ifndef tvCoreTestPhantoms_h
#define tvCoreTestPhantoms_h

#include "itkOrientedPointSet.h"
#include "itkImage.h"
#include "itkVector.h"

#include <cmath>
#include <functional>

namespace tvtest
{
using PointSet = itk::OrientedPointSet3;
using Vec = itk::Vector<double, 3>;

inline void
AddPoint(PointSet * ps, const Vec & p, const Vec & inward)
{
  const auto id = ps->GetNumberOfPoints();
  PointSet::PointType q;
  PointSet::PixelType n;
  for (int k = 0; k < 3; ++k)
  {
    q[k] = static_cast<float>(p[k]);
    n[k] = static_cast<float>(inward[k]);
  }
  ps->SetPoint(id, q);
  ps->SetPointData(id, n);
}

/** An orthonormal frame (u, v, w) with w along the given axis. */
inline void
Frame(const Vec & axis, Vec & u, Vec & v, Vec & w)
{
  w = axis / axis.GetNorm();
  Vec t;
  t[0] = 1;
  t[1] = 0;
  t[2] = 0;
  if (std::abs(w[0]) > 0.9)
  {
    t[0] = 0;
    t[1] = 1;
  }
  u = itk::CrossProduct(w, t);
  u.Normalize();
  v = itk::CrossProduct(w, u);
}

/** Surface of a straight cone frustum (a cylinder when r0 == r1) from c0
 * to c0 + length * axis, sampled every `step` mm; `keep(theta)` selects the
 * angular part kept (one-sided scans). Normals are the true inward normals. */
inline PointSet::Pointer
Frustum(const Vec & c0, const Vec & axis, double length, double r0, double r1, double step,
        const std::function<bool(double)> & keep = [](double) { return true; })
{
  auto ps = PointSet::New();
  Vec  u, v, w;
  Frame(axis, u, v, w);
  const double slope = (r1 - r0) / length;
  const int    nz = static_cast<int>(std::ceil(length / step));
  for (int iz = 0; iz <= nz; ++iz)
  {
    const double z = length * iz / nz;
    const double r = r0 + slope * z;
    const int    nt = std::max(8, static_cast<int>(std::ceil(2.0 * M_PI * r / step)));
    for (int it = 0; it < nt; ++it)
    {
      const double theta = 2.0 * M_PI * (it + 0.5 * (iz % 2)) / nt;
      if (!keep(theta))
      {
        continue;
      }
      const Vec radial = u * std::cos(theta) + v * std::sin(theta);
      const Vec p = c0 + w * z + radial * r;
      Vec       inward = -radial + w * slope; // perpendicular to the cone surface
      inward.Normalize();
      AddPoint(ps, p, inward);
    }
  }
  return ps;
}

/** Surface of a torus arc: centre circle of radius R in the xy plane around
 * c, tube radius r, from angle 0 to `arc` radians. */
inline PointSet::Pointer
TorusArc(const Vec & c, double R, double r, double arc, double step)
{
  auto      ps = PointSet::New();
  const int nphi = static_cast<int>(std::ceil(arc * R / step));
  for (int ip = 0; ip <= nphi; ++ip)
  {
    const double phi = arc * ip / nphi;
    Vec          e;
    e[0] = std::cos(phi);
    e[1] = std::sin(phi);
    e[2] = 0;
    Vec zz;
    zz[0] = 0;
    zz[1] = 0;
    zz[2] = 1;
    const int nt = static_cast<int>(std::ceil(2.0 * M_PI * r / step));
    for (int it = 0; it < nt; ++it)
    {
      const double theta = 2.0 * M_PI * it / nt;
      const Vec    radial = e * std::cos(theta) + zz * std::sin(theta);
      AddPoint(ps, c + e * R + radial * r, -radial);
    }
  }
  return ps;
}

/** A rotation about a unit-ish axis, as an image direction matrix. */
inline itk::Image<float, 3>::DirectionType
Rotation(double ax, double ay, double az, double angle)
{
  Vec a;
  a[0] = ax;
  a[1] = ay;
  a[2] = az;
  a.Normalize();
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  itk::Image<float, 3>::DirectionType m;
  m[0][0] = c + a[0] * a[0] * t;
  m[0][1] = a[0] * a[1] * t - a[2] * s;
  m[0][2] = a[0] * a[2] * t + a[1] * s;
  m[1][0] = a[1] * a[0] * t + a[2] * s;
  m[1][1] = c + a[1] * a[1] * t;
  m[1][2] = a[1] * a[2] * t - a[0] * s;
  m[2][0] = a[2] * a[0] * t - a[1] * s;
  m[2][1] = a[2] * a[1] * t + a[0] * s;
  m[2][2] = c + a[2] * a[2] * t;
  return m;
}
} // namespace tvtest

#endif
