/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDigitalRayTraversal_h
#define itkDigitalRayTraversal_h

#include "itkContinuousIndex.h"
#include "itkIndex.h"
#include "itkIntTypes.h"
#include "itkSize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace itk
{
/** \class DigitalRayTraversal
 * \brief Exact voxel traversal of a segment (Amanatides and Woo, 1987).
 *
 * Visits, in order from the first end point to the second, every voxel that
 * the straight segment [a, b] crosses, each exactly once. The segment is given
 * in continuous index space, where integer coordinates are voxel centres, so
 * voxel i covers [i - 0.5, i + 0.5) along each axis. The segment is clipped to
 * the image domain [-0.5, size - 0.5) first, so voxels outside are never
 * visited.
 *
 * The visitor is called as `visitor(offset, t)` where `offset` is the linear
 * offset of the voxel in a buffer of the given size (x fastest) and `t` in
 * [0, 1] is the segment parameter where the segment enters the voxel. The
 * traversal is symmetric: the reversed segment crosses the same voxels (except
 * on the measure-zero set of segments passing exactly through voxel edges or
 * corners, where a segment merely touches voxels it does not cross).
 *
 * ITK's own line iterators (LineConstIterator) follow Bresenham's rule, which
 * visits one voxel per step along the major axis and so skips voxels that the
 * segment crosses; the accumulation vote needs the exact traversal, hence this
 * small dedicated class.
 *
 * \sa NormalAccumulationImageFilter, AccumulationConfidenceImageFilter
 * \ingroup TubeVoteCore
 */
template <unsigned int VDimension = 3>
class DigitalRayTraversal
{
public:
  using ContinuousIndexType = ContinuousIndex<double, VDimension>;
  using SizeType = Size<VDimension>;

  /** Sets the domain size; precomputes buffer strides. */
  explicit DigitalRayTraversal(const SizeType & size)
    : m_Size(size)
  {
    OffsetValueType stride = 1;
    for (unsigned int k = 0; k < VDimension; ++k)
    {
      m_Stride[k] = stride;
      stride *= static_cast<OffsetValueType>(size[k]);
    }
  }

  /** Traverses [a, b]; returns the number of voxels visited. The visitor may
   * return void, or bool where false stops the traversal early. */
  template <typename TVisitor>
  SizeValueType
  Traverse(const ContinuousIndexType & a, const ContinuousIndexType & b, TVisitor && visitor) const
  {
    if constexpr (VDimension == 3)
    {
      return Traverse3(a, b, visitor);
    }
    else
    {
      return TraverseGeneric(a, b, visitor);
    }
  }

  /** The dimension-generic traversal. Traverse() uses it for VDimension != 3;
   * for 3D it is the reference the specialised walk must match voxel for
   * voxel (same clipping, same tie rules, same floating-point decisions). */
  template <typename TVisitor>
  SizeValueType
  TraverseGeneric(const ContinuousIndexType & a, const ContinuousIndexType & b, TVisitor && visitor) const
  {
    double d[VDimension];
    double t0 = 0.0;
    double t1 = 1.0;
    for (unsigned int k = 0; k < VDimension; ++k)
    {
      if (!std::isfinite(a[k]) || !std::isfinite(b[k]))
      {
        return 0;
      }
      d[k] = b[k] - a[k];
      const double lo = -0.5;
      const double hi = static_cast<double>(m_Size[k]) - 0.5;
      if (d[k] == 0.0)
      {
        if (!(a[k] >= lo && a[k] < hi))
        {
          return 0;
        }
      }
      else
      {
        double ta = (lo - a[k]) / d[k];
        double tb = (hi - a[k]) / d[k];
        if (ta > tb)
        {
          std::swap(ta, tb);
        }
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
    }
    if (!(t0 <= t1)) // also rejects NaN
    {
      return 0;
    }

    // Starting voxel, at the clipped entry point. On an exact voxel boundary,
    // take the voxel the segment moves into.
    OffsetValueType index[VDimension];
    OffsetValueType offset = 0;
    int             step[VDimension];
    double          tMax[VDimension];
    double          tDelta[VDimension];
    for (unsigned int k = 0; k < VDimension; ++k)
    {
      const double p = a[k] + t0 * d[k];
      double       c = std::floor(p + 0.5);
      if (d[k] < 0.0 && c == p + 0.5)
      {
        c -= 1.0;
      }
      const auto last = static_cast<OffsetValueType>(m_Size[k]) - 1;
      index[k] = std::min<OffsetValueType>(std::max<OffsetValueType>(static_cast<OffsetValueType>(c), 0), last);
      offset += index[k] * m_Stride[k];
      if (d[k] > 0.0)
      {
        step[k] = 1;
        tDelta[k] = 1.0 / d[k];
        tMax[k] = (static_cast<double>(index[k]) + 0.5 - a[k]) / d[k];
      }
      else if (d[k] < 0.0)
      {
        step[k] = -1;
        tDelta[k] = -1.0 / d[k];
        tMax[k] = (static_cast<double>(index[k]) - 0.5 - a[k]) / d[k];
      }
      else
      {
        step[k] = 0;
        tDelta[k] = std::numeric_limits<double>::infinity();
        tMax[k] = std::numeric_limits<double>::infinity();
      }
    }

    SizeValueType count = 0;
    double        tEnter = t0;
    for (;;)
    {
      ++count;
      if (!Call(visitor, offset, tEnter))
      {
        break;
      }
      unsigned int axis = 0;
      for (unsigned int k = 1; k < VDimension; ++k)
      {
        if (tMax[k] < tMax[axis])
        {
          axis = k;
        }
      }
      // Leaving exactly at the end point does not enter the next voxel.
      if (tMax[axis] >= t1)
      {
        break;
      }
      index[axis] += step[axis];
      if (index[axis] < 0 || index[axis] >= static_cast<OffsetValueType>(m_Size[axis]))
      {
        break; // rounding at the clipped border
      }
      offset += step[axis] * m_Stride[axis];
      tEnter = tMax[axis];
      tMax[axis] += tDelta[axis];
    }
    return count;
  }

private:
  /** 3D walk: the same decisions as TraverseGeneric, in the same order and
   * in the same double arithmetic, so it visits the same voxels with the same
   * entry parameters; only the bookkeeping differs. The per-axis state
   * (tMax, signed buffer offset, remaining in-domain steps) lives in scalars
   * that the compiler keeps in registers, the axis choice is a two-compare
   * branch, and the domain test is a countdown (no index arithmetic, no
   * stride multiplication per step). */
  template <typename TVisitor>
  SizeValueType
  Traverse3(const ContinuousIndexType & a, const ContinuousIndexType & b, TVisitor & visitor) const
  {
    constexpr double inf = std::numeric_limits<double>::infinity();
    double           d[3];
    double           t0 = 0.0;
    double           t1 = 1.0;
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (!std::isfinite(a[k]) || !std::isfinite(b[k]))
      {
        return 0;
      }
      d[k] = b[k] - a[k];
      const double lo = -0.5;
      const double hi = static_cast<double>(m_Size[k]) - 0.5;
      if (d[k] == 0.0)
      {
        if (!(a[k] >= lo && a[k] < hi))
        {
          return 0;
        }
      }
      else
      {
        double ta = (lo - a[k]) / d[k];
        double tb = (hi - a[k]) / d[k];
        if (ta > tb)
        {
          std::swap(ta, tb);
        }
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
      }
    }
    if (!(t0 <= t1)) // also rejects NaN
    {
      return 0;
    }

    OffsetValueType offset = 0;
    double          tMax[3];
    double          tDelta[3];
    OffsetValueType move[3];   // signed buffer offset of one step
    OffsetValueType remain[3]; // steps left before leaving the domain
    for (unsigned int k = 0; k < 3; ++k)
    {
      const double p = a[k] + t0 * d[k];
      double       c = std::floor(p + 0.5);
      if (d[k] < 0.0 && c == p + 0.5)
      {
        c -= 1.0;
      }
      const auto            last = static_cast<OffsetValueType>(m_Size[k]) - 1;
      const OffsetValueType index =
        std::min<OffsetValueType>(std::max<OffsetValueType>(static_cast<OffsetValueType>(c), 0), last);
      offset += index * m_Stride[k];
      if (d[k] > 0.0)
      {
        move[k] = m_Stride[k];
        remain[k] = last - index;
        tDelta[k] = 1.0 / d[k];
        tMax[k] = (static_cast<double>(index) + 0.5 - a[k]) / d[k];
      }
      else if (d[k] < 0.0)
      {
        move[k] = -m_Stride[k];
        remain[k] = index;
        tDelta[k] = -1.0 / d[k];
        tMax[k] = (static_cast<double>(index) - 0.5 - a[k]) / d[k];
      }
      else
      {
        move[k] = 0;
        remain[k] = 0;
        tDelta[k] = inf;
        tMax[k] = inf;
      }
    }

    double                tx = tMax[0], ty = tMax[1], tz = tMax[2];
    const double          dx = tDelta[0], dy = tDelta[1], dz = tDelta[2];
    const OffsetValueType mx = move[0], my = move[1], mz = move[2];
    OffsetValueType       rx = remain[0], ry = remain[1], rz = remain[2];
    SizeValueType         count = 0;
    double                tEnter = t0;
    for (;;)
    {
      ++count;
      if (!Call(visitor, offset, tEnter))
      {
        break;
      }
      // TraverseGeneric's choice: the first axis of smallest tMax.
      if (tx <= ty && tx <= tz)
      {
        if (tx >= t1 || rx == 0) // end point reached, or rounding at the clipped border
        {
          break;
        }
        --rx;
        offset += mx;
        tEnter = tx;
        tx += dx;
      }
      else if (ty <= tz)
      {
        if (ty >= t1 || ry == 0)
        {
          break;
        }
        --ry;
        offset += my;
        tEnter = ty;
        ty += dy;
      }
      else
      {
        if (tz >= t1 || rz == 0)
        {
          break;
        }
        --rz;
        offset += mz;
        tEnter = tz;
        tz += dz;
      }
    }
    return count;
  }

  template <typename TVisitor>
  static bool
  Call(TVisitor & visitor, OffsetValueType offset, double t)
  {
    if constexpr (std::is_same_v<decltype(visitor(offset, t)), void>)
    {
      visitor(offset, t);
      return true;
    }
    else
    {
      return static_cast<bool>(visitor(offset, t));
    }
  }

  SizeType        m_Size;
  OffsetValueType m_Stride[VDimension];
};
} // namespace itk

#endif
