/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkTriangleMeshToInsideMaskImageFilter_hxx
#define itkTriangleMeshToInsideMaskImageFilter_hxx

#include "itkMultiThreaderBase.h"
#include "itkTriangleMeshToInsideMaskImageFilter.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <vector>

namespace itk
{
namespace TubeVoteDetail
{
/** splitmix64's finaliser: a well-mixed 64-bit hash of a 64-bit key. */
inline std::uint64_t
MixBits(std::uint64_t z)
{
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/** Side of the row point p = (u, v) against the edge a -> b (projected end
 * points, a of the lower vertex id), shifted by (e, e^2) when it lies on
 * the edge's line: +1 or -1; 0 only when a and b coincide. */
inline int
EdgeSide(const double a[2], const double b[2], double pu, double pv)
{
  const double e = (b[0] - a[0]) * (pv - a[1]) - (b[1] - a[1]) * (pu - a[0]);
  if (e != 0.0)
  {
    return e > 0.0 ? 1 : -1;
  }
  if (b[1] != a[1])
  {
    return b[1] < a[1] ? 1 : -1;
  }
  return b[0] == a[0] ? 0 : (b[0] > a[0] ? 1 : -1);
}

/** Triangles, quadrilaterals and polygons of at least three vertices: the
 * cells that bound the inside. */
template <typename TCell>
bool
IsSurfaceCell(const TCell & cell)
{
  const auto type = cell.GetType();
  return (type == CellGeometryEnum::TRIANGLE_CELL || type == CellGeometryEnum::QUADRILATERAL_CELL ||
          type == CellGeometryEnum::POLYGON_CELL) &&
         cell.GetNumberOfPoints() >= 3;
}

/** A crossing of a row of voxel centres with a face. */
struct InsideMaskCrossing
{
  SizeValueType row;
  double        x;
};
} // namespace TubeVoteDetail

template <typename TInputMesh, typename TOutputImage>
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::TriangleMeshToInsideMaskImageFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template <typename TInputMesh, typename TOutputImage>
void
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::SetInput(const InputMeshType * mesh)
{
  this->ProcessObject::SetNthInput(0, const_cast<InputMeshType *>(mesh));
}

template <typename TInputMesh, typename TOutputImage>
auto
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::GetInput() const -> const InputMeshType *
{
  return itkDynamicCastInDebugMode<const InputMeshType *>(this->ProcessObject::GetInput(0));
}

template <typename TInputMesh, typename TOutputImage>
bool
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::IsClosed(const InputMeshType * mesh)
{
  if (mesh == nullptr || mesh->GetCells() == nullptr)
  {
    return false;
  }
  std::uint64_t sum = 0;
  SizeValueType faces = 0;
  const auto *  cells = mesh->GetCells();
  for (auto it = cells->Begin(); it != cells->End(); ++it)
  {
    const auto * cell = it.Value();
    const auto   n = cell->GetNumberOfPoints();
    if (!TubeVoteDetail::IsSurfaceCell(*cell))
    {
      continue;
    }
    ++faces;
    const auto * ids = cell->PointIdsBegin();
    for (unsigned int i = 0; i < n; ++i)
    {
      const std::uint64_t a = ids[i];
      const std::uint64_t b = ids[(i + 1) % n];
      sum ^= TubeVoteDetail::MixBits(std::min(a, b) ^ TubeVoteDetail::MixBits(std::max(a, b)));
    }
  }
  return faces > 0 && sum == 0;
}

template <typename TInputMesh, typename TOutputImage>
void
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::ComputeBounds(double lower[3], double upper[3]) const
{
  const InputMeshType * mesh = this->GetInput();
  for (unsigned int d = 0; d < 3; ++d)
  {
    lower[d] = HUGE_VAL;
    upper[d] = -HUGE_VAL;
  }
  const auto * points = mesh->GetPoints();
  for (auto it = points->Begin(); it != points->End(); ++it)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      lower[d] = std::min(lower[d], static_cast<double>(it.Value()[d]));
      upper[d] = std::max(upper[d], static_cast<double>(it.Value()[d]));
    }
  }
}

template <typename TInputMesh, typename TOutputImage>
auto
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::ComputeOutputSize() const ->
  typename OutputImageType::SizeType
{
  typename OutputImageType::SizeType size;
  size.Fill(0);
  const InputMeshType * mesh = this->GetInput();
  if (mesh == nullptr || mesh->GetPoints() == nullptr || mesh->GetPoints()->Size() == 0 || !(m_Spacing > 0.0) ||
      !std::isfinite(m_Spacing))
  {
    return size;
  }
  double lower[3], upper[3];
  this->ComputeBounds(lower, upper);
  for (unsigned int d = 0; d < 3; ++d)
  {
    const double n = std::ceil((upper[d] - lower[d]) / m_Spacing) + 1.0 + 2.0 * static_cast<double>(m_Margin);
    size[d] = std::isfinite(n) && n < 1e15 ? static_cast<SizeValueType>(n) : NumericTraits<SizeValueType>::max();
  }
  return size;
}

template <typename TInputMesh, typename TOutputImage>
void
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  const InputMeshType * mesh = this->GetInput();
  if (mesh == nullptr || mesh->GetPoints() == nullptr || mesh->GetPoints()->Size() == 0)
  {
    itkExceptionMacro("The input mesh has no points.");
  }
  if (!(m_Spacing > 0.0) || !std::isfinite(m_Spacing))
  {
    itkExceptionMacro("Spacing must be positive and finite, got " << m_Spacing << '.');
  }
  for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (!std::isfinite(static_cast<double>(it.Value()[d])))
      {
        itkExceptionMacro("Input mesh point " << it.Index() << " has a non-finite coordinate.");
      }
    }
  }
  const auto size = this->ComputeOutputSize();
  const double voxels = static_cast<double>(size[0]) * static_cast<double>(size[1]) * static_cast<double>(size[2]);
  if (!(voxels <= static_cast<double>(m_MaximumNumberOfVoxels)))
  {
    itkExceptionMacro("The inside mask would have " << voxels << " voxels (" << size << ") at a spacing of " << m_Spacing
                                                    << ", more than the " << m_MaximumNumberOfVoxels << " allowed.");
  }
}

template <typename TInputMesh, typename TOutputImage>
void
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::GenerateOutputInformation()
{
  OutputImageType * output = this->GetOutput();
  const InputMeshType * mesh = this->GetInput();
  if (output == nullptr || mesh == nullptr || mesh->GetPoints() == nullptr || mesh->GetPoints()->Size() == 0)
  {
    return;
  }
  double lower[3], upper[3];
  this->ComputeBounds(lower, upper);
  typename OutputImageType::PointType   origin;
  typename OutputImageType::SpacingType spacing;
  for (unsigned int d = 0; d < 3; ++d)
  {
    origin[d] = lower[d] - static_cast<double>(m_Margin) * m_Spacing;
    spacing[d] = m_Spacing > 0.0 ? m_Spacing : 1.0;
  }
  typename OutputImageType::RegionType region;
  region.SetSize(this->ComputeOutputSize());
  output->SetOrigin(origin);
  output->SetSpacing(spacing);
  typename OutputImageType::DirectionType direction;
  direction.SetIdentity();
  output->SetDirection(direction);
  output->SetLargestPossibleRegion(region);
}

template <typename TInputMesh, typename TOutputImage>
void
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::GenerateData()
{
  using TubeVoteDetail::EdgeSide;
  using TubeVoteDetail::InsideMaskCrossing;

  OutputImageType * output = this->GetOutput();
  output->SetBufferedRegion(output->GetLargestPossibleRegion());
  output->Allocate(false); // every row is written below
  const auto          size = output->GetLargestPossibleRegion().GetSize();
  const SizeValueType nx = size[0], ny = size[1], nz = size[2];
  const double        ox = output->GetOrigin()[0], oy = output->GetOrigin()[1], oz = output->GetOrigin()[2];
  const double        h = m_Spacing;

  // 1. The faces as triangles of vertex ids (fan-triangulated polygons).
  const InputMeshType * mesh = this->GetInput();
  const auto *          points = mesh->GetPoints();
  std::vector<IdentifierType> triangles;
  triangles.reserve(3 * mesh->GetNumberOfCells());
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    const auto * cell = it.Value();
    const auto   n = cell->GetNumberOfPoints();
    if (!TubeVoteDetail::IsSurfaceCell(*cell))
    {
      continue;
    }
    const auto * ids = cell->PointIdsBegin();
    for (unsigned int i = 1; i + 1 < n; ++i)
    {
      if (!points->IndexExists(ids[0]) || !points->IndexExists(ids[i]) || !points->IndexExists(ids[i + 1]))
      {
        itkExceptionMacro("Cell " << it.Index() << " refers to a point the mesh does not have.");
      }
      triangles.insert(triangles.end(), { ids[0], ids[i], ids[i + 1] });
    }
  }
  const SizeValueType numberOfTriangles = triangles.size() / 3;

  // 2. The crossings of the rows (voxel centres at y = oy + j h,
  //    z = oz + k h) with every face, per chunk of faces. Row coordinates:
  //    u = (y - oy) / h, v = (z - oz) / h, so the rows sit at integer (u, v).
  constexpr SizeValueType                     chunkSize = 8192;
  const SizeValueType                         chunks = (numberOfTriangles + chunkSize - 1) / chunkSize;
  std::vector<std::vector<InsideMaskCrossing>> crossings(chunks);
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  this->GetMultiThreader()->ParallelizeArray(
    0,
    chunks,
    [&](SizeValueType chunk) {
      std::vector<InsideMaskCrossing> & out = crossings[chunk];
      const SizeValueType               end = std::min(numberOfTriangles, (chunk + 1) * chunkSize);
      for (SizeValueType t = chunk * chunkSize; t < end; ++t)
      {
        const IdentifierType * id = &triangles[3 * t];
        double                 uv[3][2], x[3];
        for (unsigned int i = 0; i < 3; ++i)
        {
          const auto & p = points->ElementAt(id[i]);
          x[i] = static_cast<double>(p[0]);
          uv[i][0] = (static_cast<double>(p[1]) - oy) / h;
          uv[i][1] = (static_cast<double>(p[2]) - oz) / h;
        }
        const double umin = std::min({ uv[0][0], uv[1][0], uv[2][0] });
        const double umax = std::max({ uv[0][0], uv[1][0], uv[2][0] });
        const double vmin = std::min({ uv[0][1], uv[1][1], uv[2][1] });
        const double vmax = std::max({ uv[0][1], uv[1][1], uv[2][1] });
        const auto   j0 = static_cast<SizeValueType>(std::max(0.0, std::floor(umin)));
        const auto   j1 = static_cast<SizeValueType>(std::min(static_cast<double>(ny - 1), std::ceil(umax)));
        const auto   k0 = static_cast<SizeValueType>(std::max(0.0, std::floor(vmin)));
        const auto   k1 = static_cast<SizeValueType>(std::min(static_cast<double>(nz - 1), std::ceil(vmax)));
        for (SizeValueType k = k0; k <= k1; ++k)
        {
          for (SizeValueType j = j0; j <= j1; ++j)
          {
            const double pu = static_cast<double>(j), pv = static_cast<double>(k);
            // Each edge's side, computed from its end points in id order,
            // then turned to the face's own order.
            int    side[3];
            double e[3];
            bool   inside = true;
            for (unsigned int i = 0; i < 3 && inside; ++i)
            {
              const unsigned int a = i, b = (i + 1) % 3;
              const bool         ordered = id[a] < id[b];
              const double *     lo = ordered ? uv[a] : uv[b];
              const double *     hi = ordered ? uv[b] : uv[a];
              const int          s = EdgeSide(lo, hi, pu, pv);
              side[i] = ordered ? s : -s;
              e[i] = (uv[b][0] - uv[a][0]) * (pv - uv[a][1]) - (uv[b][1] - uv[a][1]) * (pu - uv[a][0]);
              inside = s != 0 && side[i] == side[0];
            }
            if (!inside)
            {
              continue;
            }
            // Barycentric weights from the edge functions (edge i is
            // opposite vertex (i + 2) % 3).
            const double area = e[0] + e[1] + e[2];
            double       xc;
            if (area != 0.0)
            {
              const double w2 = std::clamp(e[0] / area, 0.0, 1.0);
              const double w0 = std::clamp(e[1] / area, 0.0, 1.0);
              const double w1 = std::clamp(e[2] / area, 0.0, 1.0);
              xc = (w0 * x[0] + w1 * x[1] + w2 * x[2]) / std::max(w0 + w1 + w2, 1e-300);
            }
            else
            {
              xc = (x[0] + x[1] + x[2]) / 3.0;
            }
            out.push_back({ j + ny * k, xc });
          }
        }
      }
    },
    nullptr);

  // 3. Bucket the crossings by row (counting sort, in chunk order).
  const SizeValueType        rows = ny * nz;
  std::vector<SizeValueType> start(rows + 1, 0);
  for (const auto & list : crossings)
  {
    for (const auto & c : list)
    {
      ++start[c.row + 1];
    }
  }
  for (SizeValueType r = 0; r < rows; ++r)
  {
    start[r + 1] += start[r];
  }
  std::vector<double>        xs(start[rows]);
  std::vector<SizeValueType> fill(start.begin(), start.end() - 1);
  for (const auto & list : crossings)
  {
    for (const auto & c : list)
    {
      xs[fill[c.row]++] = c.x;
    }
  }
  crossings.clear();
  crossings.shrink_to_fit();

  // 4. Fill each row by parity, in parallel over blocks of rows.
  OutputPixelType *          buffer = output->GetBufferPointer();
  const OutputPixelType      insideValue = NumericTraits<OutputPixelType>::OneValue();
  std::atomic<SizeValueType> oddRows{ 0 };
  constexpr SizeValueType    rowBlock = 256;
  this->GetMultiThreader()->ParallelizeArray(
    0,
    (rows + rowBlock - 1) / rowBlock,
    [&](SizeValueType block) {
      SizeValueType odd = 0;
      for (SizeValueType r = block * rowBlock; r < std::min(rows, (block + 1) * rowBlock); ++r)
      {
        OutputPixelType * row = buffer + r * nx;
        std::fill(row, row + nx, OutputPixelType{});
        double * first = xs.data() + start[r];
        double * last = xs.data() + start[r + 1];
        if ((last - first) % 2 != 0)
        {
          ++odd;
          continue;
        }
        std::sort(first, last);
        for (double * c = first; c != last; c += 2)
        {
          // Voxels i with ox + i h in [c[0], c[1]): the centre shifted by
          // +e along x too, so a centre on the surface counts once.
          const double  a = std::ceil((c[0] - ox) / h);
          const double  b = std::ceil((c[1] - ox) / h) - 1.0;
          const auto    i0 = static_cast<SizeValueType>(std::max(0.0, a));
          const double  i1 = std::min(static_cast<double>(nx) - 1.0, b);
          if (i1 >= static_cast<double>(i0))
          {
            std::fill(row + i0, row + static_cast<SizeValueType>(i1) + 1, insideValue);
          }
        }
      }
      oddRows += odd;
    },
    this);
  m_NumberOfOddRows = oddRows;
}

template <typename TInputMesh, typename TOutputImage>
void
TriangleMeshToInsideMaskImageFilter<TInputMesh, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Spacing: " << m_Spacing << std::endl;
  os << indent << "Margin: " << m_Margin << std::endl;
  os << indent << "MaximumNumberOfVoxels: " << m_MaximumNumberOfVoxels << std::endl;
  os << indent << "NumberOfOddRows: " << m_NumberOfOddRows << std::endl;
}
} // namespace itk

#endif
