/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvVoxelize.h"

#include "itkImageRegionConstIterator.h"
#include "vnl/vnl_det.h"
#include "vnl/vnl_inverse.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace tubevote
{
namespace testing
{
namespace
{
[[noreturn]] void
Fail(const std::string & message)
{
  throw std::invalid_argument("Voxelize: " + message);
}
} // namespace

MaskImageType::Pointer
Voxelize(const TubeTree & tree, const VoxelizeOptions & options)
{
  if (tree.GetNumberOfBranches() == 0)
  {
    Fail("the tube tree is empty");
  }
  for (unsigned d = 0; d < 3; ++d)
  {
    if (!(options.Spacing[d] > 0.0) || !std::isfinite(options.Spacing[d]))
    {
      std::ostringstream os;
      os << "spacing must be positive (axis " << d << ": " << options.Spacing[d] << ")";
      Fail(os.str());
    }
  }
  const vnl_matrix_fixed<double, 3, 3> D = options.Direction.GetVnlMatrix();
  const double                         det = vnl_det(D);
  if (!(std::abs(det) > 1e-9))
  {
    Fail("the direction matrix is singular");
  }

  MaskImageType::PointType origin;
  MaskImageType::SizeType  size;
  if (options.ExplicitGeometry)
  {
    origin = options.Origin;
    size = options.Size;
    if (size[0] == 0 || size[1] == 0 || size[2] == 0)
    {
      Fail("an explicit size must be non-zero on every axis");
    }
  }
  else
  {
    const vnl_matrix_fixed<double, 3, 3> DtD = D.transpose() * D;
    for (unsigned i = 0; i < 3; ++i)
    {
      for (unsigned j = 0; j < 3; ++j)
      {
        if (std::abs(DtD(i, j) - (i == j ? 1.0 : 0.0)) > 1e-6)
        {
          Fail("the direction must be orthonormal for automatic geometry");
        }
      }
    }
    if (!(options.Margin >= 0.0))
    {
      std::ostringstream os;
      os << "margin must be >= 0 (got " << options.Margin << ")";
      Fail(os.str());
    }
    // Extent of the object along each image axis (column k of D).
    double lower[3], upper[3];
    for (unsigned k = 0; k < 3; ++k)
    {
      lower[k] = std::numeric_limits<double>::infinity();
      upper[k] = -std::numeric_limits<double>::infinity();
    }
    for (const auto & b : tree.GetBranches())
    {
      for (std::size_t i = 0; i < b.Points.size(); ++i)
      {
        for (unsigned k = 0; k < 3; ++k)
        {
          double proj = 0.0;
          for (unsigned d = 0; d < 3; ++d)
          {
            proj += D(d, k) * b.Points[i][d];
          }
          lower[k] = std::min(lower[k], proj - b.Radii[i]);
          upper[k] = std::max(upper[k], proj + b.Radii[i]);
        }
      }
    }
    origin.Fill(0.0);
    for (unsigned k = 0; k < 3; ++k)
    {
      lower[k] -= options.Margin;
      upper[k] += options.Margin;
      size[k] = static_cast<itk::SizeValueType>(std::ceil((upper[k] - lower[k]) / options.Spacing[k])) + 1;
      for (unsigned d = 0; d < 3; ++d)
      {
        origin[d] += D(d, k) * lower[k];
      }
    }
  }

  auto mask = MaskImageType::New();
  mask->SetRegions(MaskImageType::RegionType(size));
  mask->SetSpacing(options.Spacing);
  mask->SetOrigin(origin);
  MaskImageType::DirectionType direction;
  direction = options.Direction;
  mask->SetDirection(direction);
  mask->Allocate(true);

  // physical = origin + M * index, with M = D * diag(spacing).
  vnl_matrix_fixed<double, 3, 3> M;
  for (unsigned i = 0; i < 3; ++i)
  {
    for (unsigned j = 0; j < 3; ++j)
    {
      M(i, j) = D(i, j) * options.Spacing[j];
    }
  }
  const vnl_matrix_fixed<double, 3, 3> Minv = vnl_inverse(M);
  unsigned char * const                buffer = mask->GetBufferPointer();
  const std::size_t                    sx = size[0], sy = size[1], sz = size[2];

  for (std::size_t b = 0; b < tree.GetNumberOfBranches(); ++b)
  {
    const TubeBranch & br = tree.GetBranches()[b];
    const std::size_t  n = br.Points.size();
    for (std::size_t s = 0; s < br.GetNumberOfSegments(); ++s)
    {
      const std::size_t j = (s + 1) % n;
      const double      r = std::max(br.Radii[s], br.Radii[j]);
      // Index-space bounding box of the segment's physical bounding box.
      double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
      for (unsigned corner = 0; corner < 8; ++corner)
      {
        double p[3];
        for (unsigned d = 0; d < 3; ++d)
        {
          const double a = std::min(br.Points[s][d], br.Points[j][d]) - r;
          const double c = std::max(br.Points[s][d], br.Points[j][d]) + r;
          p[d] = ((corner >> d) & 1u) ? c : a;
          p[d] -= origin[d];
        }
        for (unsigned k = 0; k < 3; ++k)
        {
          const double idx = Minv(k, 0) * p[0] + Minv(k, 1) * p[1] + Minv(k, 2) * p[2];
          lo[k] = std::min(lo[k], idx);
          hi[k] = std::max(hi[k], idx);
        }
      }
      long first[3], last[3];
      const std::size_t extent[3] = { sx, sy, sz };
      bool              empty = false;
      for (unsigned k = 0; k < 3; ++k)
      {
        first[k] = std::max(0L, static_cast<long>(std::floor(lo[k])));
        last[k] = std::min(static_cast<long>(extent[k]) - 1, static_cast<long>(std::ceil(hi[k])));
        empty = empty || first[k] > last[k];
      }
      if (empty)
      {
        continue;
      }
      for (long z = first[2]; z <= last[2]; ++z)
      {
        for (long y = first[1]; y <= last[1]; ++y)
        {
          for (long x = first[0]; x <= last[0]; ++x)
          {
            unsigned char & voxel = buffer[(static_cast<std::size_t>(z) * sy + static_cast<std::size_t>(y)) * sx +
                                           static_cast<std::size_t>(x)];
            if (voxel)
            {
              continue;
            }
            Point3 p;
            for (unsigned d = 0; d < 3; ++d)
            {
              p[d] = origin[d] + M(d, 0) * static_cast<double>(x) + M(d, 1) * static_cast<double>(y) +
                     M(d, 2) * static_cast<double>(z);
            }
            if (tree.SegmentCanalDistance(p, b, s) <= 0.0)
            {
              voxel = 1;
            }
          }
        }
      }
    }
  }
  return mask;
}

MaskImageType::Pointer
Voxelize(const TubeTree &                  tree,
         const itk::Vector<double, 3> &    spacing,
         const itk::Matrix<double, 3, 3> & direction,
         double                            margin)
{
  VoxelizeOptions options;
  options.Spacing = spacing;
  options.Direction = direction;
  options.Margin = margin;
  return Voxelize(tree, options);
}

double
MaskVolume(const MaskImageType * mask)
{
  if (mask == nullptr)
  {
    throw std::invalid_argument("MaskVolume: null mask");
  }
  std::size_t count = 0;
  for (itk::ImageRegionConstIterator<MaskImageType> it(mask, mask->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    count += it.Get() != 0 ? 1 : 0;
  }
  const auto & s = mask->GetSpacing();
  return static_cast<double>(count) * s[0] * s[1] * s[2];
}

} // namespace testing
} // namespace tubevote
