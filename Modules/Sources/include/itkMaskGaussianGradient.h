/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkMaskGaussianGradient_h
#define itkMaskGaussianGradient_h

#include "itkImage.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace itk
{
/** \class MaskGaussianGradient
 * \brief The Gaussian-smoothed value and gradient of a binary mask at single
 * voxels: a separable, sampled Gaussian and its derivative, evaluated only
 * where asked (the boundary voxels), not over an image.
 *
 * Per axis d the kernel is G(i) = exp(-(i s_d)^2 / (2 sigma^2)) for
 * |i| <= R_d = ceil(4 sigma / s_d), normalised to sum 1, and its derivative
 * D(i) = i s_d / sigma^2 G(i), normalised so that a linear ramp has slope 1
 * (sum of i s_d D(i) = 1). The value at voxel v is the sum over the
 * (2R + 1)^3 neighbourhood of m(v + i) Gx Gy Gz, the gradient component d
 * the same with D along d; the gradient is returned in physical space
 * (the image direction applied, as GradientRecursiveGaussianImageFilter with
 * UseImageDirection). One evaluation costs about 2 (2R + 1)^3 multiply-adds
 * (R = 7 at the default sigma: 6,750), rows of zeros skipped; the order of
 * the sums is fixed, so the result does not depend on the calling thread.
 *
 * The mask must hold the neighbourhood: R_d voxels of margin around every
 * voxel evaluated (GetRadius). Against ITK's recursive (Deriche) Gaussian
 * over the whole box, the normals differ by at most 0.09 degrees, 0.03 on
 * average (itkSegmentationToOrientedPointsFilterTest,
 * BoundaryGradientAgreesWithTheRecursiveGaussian).
 *
 * \sa SegmentationToOrientedPointsFilter, GradientRecursiveGaussianImageFilter
 * \ingroup TubeVoteSources
 */
class MaskGaussianGradient
{
public:
  using MaskImageType = Image<std::uint8_t, 3>;

  /** Kernels for `sigma` (mm) on the grid of `mask`. */
  MaskGaussianGradient(const MaskImageType * mask, double sigma)
    : m_Mask(mask)
  {
    const auto & spacing = mask->GetSpacing();
    for (unsigned int d = 0; d < 3; ++d)
    {
      const auto radius = static_cast<IndexValueType>(std::ceil(4.0 * sigma / spacing[d]));
      m_Radius[d] = radius;
      m_Value[d].resize(static_cast<std::size_t>(2 * radius + 1));
      m_Derivative[d].resize(m_Value[d].size());
      double sum = 0.0;
      for (IndexValueType i = -radius; i <= radius; ++i)
      {
        const double x = static_cast<double>(i) * spacing[d];
        m_Value[d][static_cast<std::size_t>(i + radius)] = std::exp(-x * x / (2.0 * sigma * sigma));
        sum += m_Value[d][static_cast<std::size_t>(i + radius)];
      }
      double slope = 0.0;
      for (IndexValueType i = -radius; i <= radius; ++i)
      {
        const double x = static_cast<double>(i) * spacing[d];
        double &     g = m_Value[d][static_cast<std::size_t>(i + radius)];
        g /= sum;
        m_Derivative[d][static_cast<std::size_t>(i + radius)] = x / (sigma * sigma) * g;
        slope += x * m_Derivative[d][static_cast<std::size_t>(i + radius)];
      }
      for (double & k : m_Derivative[d])
      {
        k /= slope;
      }
    }
  }

  /** Kernel radius along axis d, voxels: the margin the mask needs. */
  IndexValueType
  GetRadius(unsigned int d) const
  {
    return m_Radius[d];
  }

  /** Smoothed value and physical gradient (per mm) at voxel `index`. */
  void
  Evaluate(const Index<3> & index, double & value, double gradient[3]) const
  {
    const auto              region = m_Mask->GetBufferedRegion();
    const OffsetValueType   rowStride = static_cast<OffsetValueType>(region.GetSize(0));
    const OffsetValueType   sliceStride = rowStride * static_cast<OffsetValueType>(region.GetSize(1));
    const std::uint8_t *    base = m_Mask->GetBufferPointer() + m_Mask->ComputeOffset(index);
    const IndexValueType    rx = m_Radius[0], ry = m_Radius[1], rz = m_Radius[2];
    const double *          gx = m_Value[0].data();
    const double *          dx = m_Derivative[0].data();
    double                  v = 0.0, g[3] = { 0.0, 0.0, 0.0 };
    for (IndexValueType k = -rz; k <= rz; ++k)
    {
      double b00 = 0.0, b10 = 0.0, b01 = 0.0; // (value, d/dx, d/dy) of slice k
      for (IndexValueType j = -ry; j <= ry; ++j)
      {
        const std::uint8_t * row = base + k * sliceStride + j * rowStride - rx;
        double               a0 = 0.0, a1 = 0.0;
        bool                 any = false;
        for (IndexValueType i = 0; i <= 2 * rx; ++i)
        {
          if (row[i])
          {
            any = true;
            a0 += gx[i];
            a1 += dx[i];
          }
        }
        if (any)
        {
          const double wy = m_Value[1][static_cast<std::size_t>(j + ry)];
          b00 += a0 * wy;
          b10 += a1 * wy;
          b01 += a0 * m_Derivative[1][static_cast<std::size_t>(j + ry)];
        }
      }
      const double wz = m_Value[2][static_cast<std::size_t>(k + rz)];
      v += b00 * wz;
      g[0] += b10 * wz;
      g[1] += b01 * wz;
      g[2] += b00 * m_Derivative[2][static_cast<std::size_t>(k + rz)];
    }
    value = v;
    const auto & direction = m_Mask->GetDirection();
    for (unsigned int r = 0; r < 3; ++r)
    {
      gradient[r] = direction(r, 0) * g[0] + direction(r, 1) * g[1] + direction(r, 2) * g[2];
    }
  }

private:
  const MaskImageType * m_Mask;
  IndexValueType        m_Radius[3];
  std::vector<double>   m_Value[3];
  std::vector<double>   m_Derivative[3];
};
} // namespace itk

#endif
