/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkNormalRayGeometry_h
#define itkNormalRayGeometry_h

#include "itkImageBase.h"
#include "itkMacro.h"
#include "itksys/SystemInformation.hxx"

#include <cmath>
#include <sstream>

namespace itk
{
/** \class NormalRayGeometry
 * \brief Maps an oriented point to its digital ray in an image's index space.
 *
 * The ray of a point p with normal n is the segment from p to
 * p + d * n / |n| (d: the accumulation distance, mm). Physical space maps to
 * continuous index space by the image's affine map (origin, spacing and
 * direction), so the physical segment maps to a segment and an exact traversal
 * there crosses exactly the voxels the physical segment crosses.
 *
 * Both the accumulation and the confidence filters use this class, so the two
 * passes cast identical rays.
 *
 * VerifyOrientedPoints() is the shared input check: it throws on an empty set,
 * missing point data, or a NaN/Inf coordinate or normal, and returns how many
 * points have a zero normal (those cast no ray and are skipped).
 *
 * \ingroup TubeVoteCore
 */
template <unsigned int VDimension = 3>
class NormalRayGeometry
{
public:
  using ImageBaseType = ImageBase<VDimension>;
  using ContinuousIndexType = ContinuousIndex<double, VDimension>;
  using MatrixType = typename ImageBaseType::DirectionType;
  using PhysicalPointType = Point<double, VDimension>;

  NormalRayGeometry(const ImageBaseType * image, double distance)
    : m_Distance(distance)
  {
    // ITK 5.2 keeps these matrices private: rebuild them from the geometry.
    MatrixType scale;
    scale.Fill(0.0);
    for (unsigned int k = 0; k < VDimension; ++k)
    {
      scale[k][k] = image->GetSpacing()[k];
    }
    m_IndexToPhysical = image->GetDirection() * scale;
    m_PhysicalToIndex = m_IndexToPhysical.GetInverse();
    m_Origin = image->GetOrigin();
  }

  /** Ray end points in continuous index space; false for a zero normal. */
  template <typename TPoint, typename TNormal>
  bool
  GetRay(const TPoint & p, const TNormal & n, ContinuousIndexType & a, ContinuousIndexType & b) const
  {
    double norm2 = 0.0;
    for (unsigned int k = 0; k < VDimension; ++k)
    {
      norm2 += static_cast<double>(n[k]) * static_cast<double>(n[k]);
    }
    if (!(norm2 > 0.0))
    {
      return false;
    }
    const double scale = m_Distance / std::sqrt(norm2);
    double       pa[VDimension];
    double       pb[VDimension];
    for (unsigned int k = 0; k < VDimension; ++k)
    {
      pa[k] = static_cast<double>(p[k]) - m_Origin[k];
      pb[k] = pa[k] + scale * static_cast<double>(n[k]);
    }
    for (unsigned int r = 0; r < VDimension; ++r)
    {
      double sa = 0.0;
      double sb = 0.0;
      for (unsigned int c = 0; c < VDimension; ++c)
      {
        sa += m_PhysicalToIndex[r][c] * pa[c];
        sb += m_PhysicalToIndex[r][c] * pb[c];
      }
      a[r] = sa;
      b[r] = sb;
    }
    return true;
  }

  /** Physical position of the continuous index of a voxel. */
  template <typename TIndex>
  PhysicalPointType
  IndexToPhysical(const TIndex & index) const
  {
    PhysicalPointType q;
    for (unsigned int r = 0; r < VDimension; ++r)
    {
      double s = m_Origin[r];
      for (unsigned int c = 0; c < VDimension; ++c)
      {
        s += m_IndexToPhysical[r][c] * static_cast<double>(index[c]);
      }
      q[r] = s;
    }
    return q;
  }

  double
  GetDistance() const
  {
    return m_Distance;
  }

  /** Shared input check for oriented point sets; see the class comment. */
  template <typename TPointSet>
  static SizeValueType
  VerifyOrientedPoints(const TPointSet * points, const char * who)
  {
    std::ostringstream msg;
    if (points == nullptr || points->GetNumberOfPoints() == 0)
    {
      msg << who << ": the oriented point set is empty";
      throw ExceptionObject(__FILE__, __LINE__, msg.str(), ITK_LOCATION);
    }
    const auto * coords = points->GetPoints();
    const auto * normals = points->GetPointData();
    if (normals == nullptr || normals->Size() != coords->Size())
    {
      msg << who << ": the point set has " << coords->Size() << " points but "
          << (normals ? normals->Size() : 0) << " normals (point data)";
      throw ExceptionObject(__FILE__, __LINE__, msg.str(), ITK_LOCATION);
    }
    if (coords->Size() >= (SizeValueType{ 1 } << 32))
    {
      msg << who << ": " << coords->Size() << " points exceed the 32-bit accumulation counters";
      throw ExceptionObject(__FILE__, __LINE__, msg.str(), ITK_LOCATION);
    }
    SizeValueType zeroNormals = 0;
    auto          pit = coords->Begin();
    auto          nit = normals->Begin();
    for (; pit != coords->End(); ++pit, ++nit)
    {
      const auto & p = pit.Value();
      const auto & n = nit.Value();
      double       norm2 = 0.0;
      for (unsigned int k = 0; k < VDimension; ++k)
      {
        if (!std::isfinite(static_cast<double>(p[k])) || !std::isfinite(static_cast<double>(n[k])))
        {
          msg << who << ": point " << pit.Index() << " has a non-finite coordinate or normal (" << p << ", " << n
              << ")";
          throw ExceptionObject(__FILE__, __LINE__, msg.str(), ITK_LOCATION);
        }
        norm2 += static_cast<double>(n[k]) * static_cast<double>(n[k]);
      }
      if (!(norm2 > 0.0))
      {
        ++zeroNormals;
      }
    }
    if (zeroNormals == coords->Size())
    {
      msg << who << ": all " << zeroNormals << " normals are zero";
      throw ExceptionObject(__FILE__, __LINE__, msg.str(), ITK_LOCATION);
    }
    return zeroNormals;
  }

private:
  double            m_Distance;
  MatrixType        m_PhysicalToIndex;
  MatrixType        m_IndexToPhysical;
  PhysicalPointType m_Origin;
};



/** Default memory budget for one filter's output images: an eighth of the
 * physical memory, so the four images of the vote (accumulation, votes,
 * confidence, radius) and the graph's working images fit in about half of it.
 * Falls back to 2 GiB when the amount cannot be queried. */
inline double
GetDefaultTubeVoteMemoryBudget()
{
  itksys::SystemInformation info;
  info.RunMemoryCheck();
  const double mib = static_cast<double>(info.GetTotalPhysicalMemory());
  return mib > 0.0 ? mib * 1024.0 * 1024.0 / 8.0 : 2.0 * 1024.0 * 1024.0 * 1024.0;
}
} // namespace itk

#endif
