/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkOrientedPointSetNormalSmoothingFilter_hxx
#define itkOrientedPointSetNormalSmoothingFilter_hxx

#include "itkOrientedPointSetNormalSmoothingFilter.h"
#include "itkCellNeighbourhood.h"
#include "itkNormalRayGeometry.h"

#include "itkImageRegion.h"

#include <cmath>
#include <string>

namespace itk
{
namespace TubeVoteDetail
{
inline void
SmoothNormalsWithinRadius(const std::vector<double> & coordinates,
                          const std::vector<double> & normals,
                          const std::vector<double> & weights,
                          double                      radius,
                          MultiThreaderBase *         threader,
                          std::vector<double> &       smoothed,
                          const ProcessObject *       filter)
{
  const std::size_t n = coordinates.size() / 3;
  smoothed = normals;
  if (n < 2 || !(radius > 0.0))
  {
    return;
  }
  // Strictly within the radius (the open ball), as the k-d tree's radius
  // search that this replaced.
  const CellNeighbourhood<3> neighbourhood(
    n, radius, [&coordinates](SizeValueType i, unsigned int k) { return coordinates[3 * i + k]; }, false);
  // At most CellNeighbourhood::MaximumMeanCandidates per point on average:
  // a sample of the neighbours on a dense surface.
  const SizeValueType stride = neighbourhood.SampleStride();
  // The weighted normals in the cell order: the scans of the neighbour
  // cells read contiguous memory.
  const bool          unitWeights = weights.empty();
  std::vector<double> sortedWeighted(3 * n);
  for (SizeValueType rank = 0; rank < n; ++rank)
  {
    const SizeValueType j = neighbourhood.GetPointAtRank(rank);
    const double        w = unitWeights ? 1.0 : weights[j];
    for (unsigned int d = 0; d < 3; ++d)
    {
      sortedWeighted[3 * rank + d] = w * normals[3 * j + d];
    }
  }

  // Ranks [first, last): each point's sum runs over the same cells in the
  // same order whatever the chunk, so it does not depend on threads.
  auto smoothRange = [&](std::size_t first, std::size_t last) {
    CellNeighbourhood<3>::RangesType ranges;
    for (std::size_t rank = first; rank < last; ++rank)
    {
      if (rank == first || !neighbourhood.SameCell(rank, rank - 1))
      {
        neighbourhood.NeighbourCells(rank, ranges);
      }
      double sum[3] = { 0.0, 0.0, 0.0 };
      neighbourhood.SumNeighbours(rank, ranges, sortedWeighted.data(), sum, stride);
      const std::size_t i = neighbourhood.GetPointAtRank(rank);
      const double      norm = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
      const double      own = unitWeights ? 1.0 : weights[i];
      // The neighbours cancel out (e.g. both sides of a thin sheet): keep the input normal.
      if (norm > 1e-12 * own && std::isfinite(norm))
      {
        for (unsigned int d = 0; d < 3; ++d)
        {
          smoothed[3 * i + d] = sum[d] / norm;
        }
      }
    }
  };

  // Blocks of ranks, so that an abort is seen within one block (a few ms).
  constexpr std::size_t block = 8192;
  const std::size_t     blocks = (n + block - 1) / block;
  auto                  smoothBlock = [&](SizeValueType b) {
    if (filter == nullptr || !filter->GetAbortGenerateData())
    {
      smoothRange(b * block, std::min(n, (b + 1) * block));
    }
  };
  if (threader == nullptr)
  {
    for (std::size_t b = 0; b < blocks; ++b)
    {
      smoothBlock(b);
    }
  }
  else
  {
    threader->ParallelizeArray(0, blocks, smoothBlock, nullptr);
  }
  if (filter != nullptr && filter->GetAbortGenerateData())
  {
    ProcessAborted e(__FILE__, __LINE__);
    e.SetDescription("normal smoothing aborted");
    throw e;
  }
}
} // namespace TubeVoteDetail

template <typename TPointSet>
OrientedPointSetNormalSmoothingFilter<TPointSet>::OrientedPointSetNormalSmoothingFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template <typename TPointSet>
void
OrientedPointSetNormalSmoothingFilter<TPointSet>::SetInput(const PointSetType * points)
{
  this->ProcessObject::SetNthInput(0, const_cast<PointSetType *>(points));
}

template <typename TPointSet>
auto
OrientedPointSetNormalSmoothingFilter<TPointSet>::GetInput() const -> const PointSetType *
{
  return itkDynamicCastInDebugMode<const PointSetType *>(this->GetPrimaryInput());
}

template <typename TPointSet>
void
OrientedPointSetNormalSmoothingFilter<TPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_NormalSmoothingRadius >= 0.0) || std::isinf(m_NormalSmoothingRadius))
  {
    itkExceptionMacro("NormalSmoothingRadius is " << m_NormalSmoothingRadius
                                                  << " mm: it must be finite and non-negative (0 = pass-through).");
  }
  for (std::size_t i = 0; i < m_Weights.size(); ++i)
  {
    if (!(m_Weights[i] >= 0.0) || std::isinf(m_Weights[i]))
    {
      itkExceptionMacro("Weight " << i << " is " << m_Weights[i] << ": weights must be finite and non-negative.");
    }
  }
}

template <typename TPointSet>
void
OrientedPointSetNormalSmoothingFilter<TPointSet>::GenerateData()
{
  const PointSetType * input = this->GetInput();
  NormalRayGeometry<3>::VerifyOrientedPoints(input, this->GetNameOfClass());
  const auto *        coords = input->GetPoints();
  const auto *        normals = input->GetPointData();
  const SizeValueType n = coords->Size();
  if (!m_Weights.empty() && m_Weights.size() != n)
  {
    itkExceptionMacro("There are " << m_Weights.size() << " weights for " << n
                                   << " points: give one weight per point, or none.");
  }

  auto outPoints = PointSetType::PointsContainer::New();
  auto outNormals = PointSetType::PointDataContainer::New();
  // Written through the containers' vectors (SetElement calls Modified()
  // for every point).
  outPoints->Reserve(n);
  outNormals->Reserve(n);
  for (SizeValueType i = 0; i < n; ++i)
  {
    outPoints->CastToSTLContainer()[i] = coords->ElementAt(i);
    outNormals->CastToSTLContainer()[i] = normals->ElementAt(i);
  }

  if (m_NormalSmoothingRadius > 0.0)
  {
    std::vector<double> coordinates(3 * n);
    std::vector<double> unit(3 * n, 0.0);
    for (SizeValueType i = 0; i < n; ++i)
    {
      const auto & p = coords->ElementAt(i);
      const auto & v = normals->ElementAt(i);
      double       norm2 = 0.0;
      for (unsigned int d = 0; d < 3; ++d)
      {
        coordinates[3 * i + d] = static_cast<double>(p[d]);
        norm2 += static_cast<double>(v[d]) * static_cast<double>(v[d]);
      }
      if (norm2 > 0.0)
      {
        const double norm = std::sqrt(norm2);
        for (unsigned int d = 0; d < 3; ++d)
        {
          unit[3 * i + d] = static_cast<double>(v[d]) / norm;
        }
      }
    }
    this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    std::vector<double> smoothed;
    TubeVoteDetail::SmoothNormalsWithinRadius(
      coordinates, unit, m_Weights, m_NormalSmoothingRadius, this->GetMultiThreader(), smoothed, this);
    for (SizeValueType i = 0; i < n; ++i)
    {
      const double * u = &unit[3 * i];
      if (u[0] == 0.0 && u[1] == 0.0 && u[2] == 0.0)
      {
        continue; // a point without a normal stays without one
      }
      NormalType v;
      for (unsigned int d = 0; d < 3; ++d)
      {
        v[d] = static_cast<typename NormalType::ValueType>(smoothed[3 * i + d]);
      }
      outNormals->CastToSTLContainer()[i] = v;
    }
  }

  PointSetType * output = this->GetOutput();
  output->SetPoints(outPoints);
  output->SetPointData(outNormals);
}

template <typename TPointSet>
void
OrientedPointSetNormalSmoothingFilter<TPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "NormalSmoothingRadius: " << m_NormalSmoothingRadius << " mm" << std::endl;
  os << indent << "Weights: " << (m_Weights.empty() ? std::string("all 1") : std::to_string(m_Weights.size()))
     << std::endl;
}
} // namespace itk

#endif
