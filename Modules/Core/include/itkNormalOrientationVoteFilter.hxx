/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkNormalOrientationVoteFilter_hxx
#define itkNormalOrientationVoteFilter_hxx

#include "itkNormalOrientationVoteFilter.h"
#include "itkCellNeighbourhood.h"
#include "itkDigitalRayTraversal.h"
#include "itkMultiThreaderBase.h"
#include "itkNormalAccumulationImageFilter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace itk
{
template <typename TPointSet, typename TAccumulationImage>
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::NormalOrientationVoteFilter()
{
  this->SetNumberOfRequiredInputs(2);
}

template <typename TPointSet, typename TAccumulationImage>
void
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::SetInput(const PointSetType * points)
{
  this->ProcessObject::SetNthInput(0, const_cast<PointSetType *>(points));
}

template <typename TPointSet, typename TAccumulationImage>
auto
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::GetInput() const -> const PointSetType *
{
  return itkDynamicCastInDebugMode<const PointSetType *>(this->ProcessObject::GetInput(0));
}

template <typename TPointSet, typename TAccumulationImage>
void
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::SetAccumulationImage(const AccumulationImageType * image)
{
  this->ProcessObject::SetNthInput(1, const_cast<AccumulationImageType *>(image));
}

template <typename TPointSet, typename TAccumulationImage>
auto
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::GetAccumulationImage() const
  -> const AccumulationImageType *
{
  return itkDynamicCastInDebugMode<const AccumulationImageType *>(this->ProcessObject::GetInput(1));
}

template <typename TPointSet, typename TAccumulationImage>
void
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::VerifyPreconditions() ITKv5_CONST
{
  if (this->GetInput() == nullptr)
  {
    itkExceptionMacro("No oriented point set: call SetInput() with the points to orient");
  }
  if (this->GetAccumulationImage() == nullptr)
  {
    itkExceptionMacro("No accumulation image: call SetAccumulationImage() with the bidirectional accumulation "
                      "of the same points");
  }
  Superclass::VerifyPreconditions();
  if (!std::isfinite(m_ConsensusRadius))
  {
    itkExceptionMacro("ConsensusRadius is " << m_ConsensusRadius << " mm: it must be finite (negative = automatic, "
                                            << "0 = off)");
  }
  if (!m_PatchIds.empty() && m_PatchIds.size() != this->GetInput()->GetNumberOfPoints())
  {
    itkExceptionMacro("PatchIds has " << m_PatchIds.size() << " labels for " << this->GetInput()->GetNumberOfPoints()
                                      << " points: give one per point, or none");
  }
  const double d = this->GetEffectiveAccumulationDistance();
  if (!std::isfinite(m_MaximumRadius) || m_MaximumRadius < 0.0 || !std::isfinite(m_AccumulationDistance) ||
      m_AccumulationDistance < 0.0 || !(d > 0.0))
  {
    itkExceptionMacro("The accumulation distance must be positive and finite: MaximumRadius = "
                      << m_MaximumRadius << " mm, AccumulationDistance = " << m_AccumulationDistance << " mm");
  }
}

template <typename TPointSet, typename TAccumulationImage>
void
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::GenerateData()
{
  const PointSetType *          input = this->GetInput();
  const AccumulationImageType * accumulation = this->GetAccumulationImage();
  NormalRayGeometry<ImageDimension>::VerifyOrientedPoints(input, this->GetNameOfClass());
  const auto region = accumulation->GetLargestPossibleRegion();
  if (accumulation->GetBufferedRegion() != region || accumulation->GetBufferPointer() == nullptr)
  {
    itkExceptionMacro("The accumulation image must be buffered over its whole domain " << region);
  }

  const auto *        coords = input->GetPoints();
  const auto *        normals = input->GetPointData();
  const SizeValueType n = coords->Size();
  const auto *        accBuffer = accumulation->GetBufferPointer();

  const NormalRayGeometry<ImageDimension>   geometry(accumulation, this->GetEffectiveAccumulationDistance());
  const DigitalRayTraversal<ImageDimension> traversal(region.GetSize());
  const bool                                useSum = m_VoteMeasure == VoteMeasureEnum::Sum;

  // Score of the ray from p along v: the largest accumulation crossed, or
  // the sum (exact in double: integer counts far below 2^53).
  auto score = [&](const typename PointSetType::PointType & p, const NormalType & v) {
    typename DigitalRayTraversal<ImageDimension>::ContinuousIndexType a;
    typename DigitalRayTraversal<ImageDimension>::ContinuousIndexType b;
    double                                                    s = 0.0;
    if (geometry.GetRay(p, v, a, b))
    {
      traversal.Traverse(a, b, [&](OffsetValueType offset, double) {
        const auto value = static_cast<double>(accBuffer[offset]);
        s = useSum ? s + value : std::max(s, value);
      });
    }
    return s;
  };

  m_Margins.assign(n, 0.0);
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  const SizeValueType chunkSize = 4096;
  const SizeValueType chunks = (n + chunkSize - 1) / chunkSize;
  threader->ParallelizeArray(
    0,
    chunks,
    [&](SizeValueType chunk) {
      const SizeValueType end = std::min(n, (chunk + 1) * chunkSize);
      for (SizeValueType i = chunk * chunkSize; i < end; ++i)
      {
        const auto & p = coords->ElementAt(i);
        const auto & v = normals->ElementAt(i);
        m_Margins[i] = score(p, v) - score(p, -v);
      }
    },
    nullptr);

  // Consensus: the orientation of a surface varies slowly, so each point
  // sums the margins of its neighbours, each with the sign that aligns the
  // neighbour's normal with its own: sum_j (n_i . n_j) m_j, computed as
  // n_i . (sum_j m_j n_j), one vector sum per point.
  double maxSpacing = 0.0;
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    maxSpacing = std::max(maxSpacing, accumulation->GetSpacing()[k]);
  }
  const double radius = m_ConsensusRadius < 0.0 ? 2.0 * maxSpacing : m_ConsensusRadius;
  m_EffectiveConsensusRadius = radius;
  if (radius > 0.0)
  {
    const TubeVoteDetail::CellNeighbourhood<ImageDimension> neighbourhood(
      n, radius, [coords](SizeValueType i, unsigned int k) { return coords->ElementAt(i)[k]; });
    // At most CellNeighbourhood::MaximumMeanCandidates per point on
    // average: a sample of the neighbours on a dense surface.
    const SizeValueType stride = neighbourhood.SampleStride();
    // The margin-weighted normals in the cell order, so that the scans of
    // the neighbour cells read contiguous memory.
    std::vector<double> weightedNormals(n * ImageDimension);
    for (SizeValueType rank = 0; rank < n; ++rank)
    {
      const SizeValueType i = neighbourhood.GetPointAtRank(rank);
      for (unsigned int k = 0; k < ImageDimension; ++k)
      {
        weightedNormals[rank * ImageDimension + k] = m_Margins[i] * static_cast<double>(normals->ElementAt(i)[k]);
      }
    }
    // Walked in cell order, so that the points of a cell share one lookup
    // of their neighbour cells; each point's sum runs over the same cells in
    // the same order whatever the chunk, so it does not depend on threads.
    std::vector<double> consensus(n, 0.0);
    threader->ParallelizeArray(
      0,
      chunks,
      [&](SizeValueType chunk) {
        const SizeValueType end = std::min(n, (chunk + 1) * chunkSize);
        typename TubeVoteDetail::CellNeighbourhood<ImageDimension>::RangesType ranges;
        for (SizeValueType rank = chunk * chunkSize; rank < end; ++rank)
        {
          if (rank == chunk * chunkSize || !neighbourhood.SameCell(rank, rank - 1))
          {
            neighbourhood.NeighbourCells(rank, ranges);
          }
          double sum[ImageDimension] = {};
          neighbourhood.SumNeighbours(rank, ranges, weightedNormals.data(), sum, stride);
          const SizeValueType i = neighbourhood.GetPointAtRank(rank);
          const auto &        ni = normals->ElementAt(i);
          double              dot = 0.0;
          for (unsigned int k = 0; k < ImageDimension; ++k)
          {
            dot += static_cast<double>(ni[k]) * sum[k];
          }
          consensus[i] = dot;
        }
      },
      nullptr);
    m_Margins.swap(consensus);
  }

  // Patches decide together on the sum of their margins (serial, in point
  // order: the sums do not depend on the threads).
  if (!m_PatchIds.empty())
  {
    std::unordered_map<IdentifierType, double> patchSum;
    for (SizeValueType i = 0; i < n; ++i)
    {
      patchSum[m_PatchIds[i]] += m_Margins[i];
    }
    for (SizeValueType i = 0; i < n; ++i)
    {
      const double sum = patchSum[m_PatchIds[i]];
      if (sum != 0.0)
      {
        m_Margins[i] = sum;
      }
    }
  }

  // Serial, in point order: the output and the counts. Written through the
  // containers' vectors: SetElement calls Modified() for every point.
  auto outPoints = PointSetType::PointsContainer::New();
  auto outNormals = PointSetType::PointDataContainer::New();
  outPoints->Reserve(n);
  outNormals->Reserve(n);
  auto & outPointVector = outPoints->CastToSTLContainer();
  auto & outNormalVector = outNormals->CastToSTLContainer();
  m_NumberOfFlippedNormals = 0;
  m_NumberOfTies = 0;
  for (SizeValueType i = 0; i < n; ++i)
  {
    outPointVector[i] = coords->ElementAt(i);
    const NormalType & v = normals->ElementAt(i);
    if (m_Margins[i] < 0.0)
    {
      outNormalVector[i] = -v;
      ++m_NumberOfFlippedNormals;
    }
    else
    {
      outNormalVector[i] = v;
      m_NumberOfTies += m_Margins[i] == 0.0 ? 1 : 0;
    }
  }
  PointSetType * output = this->GetOutput();
  output->SetPoints(outPoints);
  output->SetPointData(outNormals);
}

template <typename TPointSet, typename TAccumulationImage>
auto
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::OrientNormals(const PointSetType * points,
                                                                          double               maximumRadius,
                                                                          const SpacingType &  spacing,
                                                                          SizeValueType *      flipped)
  -> PointSetPointer
{
  auto accumulation = NormalAccumulationImageFilter<PointSetType, AccumulationImageType>::New();
  accumulation->SetInput(points);
  accumulation->SetMaximumRadius(maximumRadius);
  accumulation->SetSpacing(spacing);
  accumulation->BidirectionalOn();
  auto vote = Self::New();
  vote->SetInput(points);
  vote->SetAccumulationImage(accumulation->GetOutput());
  vote->SetMaximumRadius(maximumRadius);
  vote->Update();
  if (flipped != nullptr)
  {
    *flipped = vote->GetNumberOfFlippedNormals();
  }
  PointSetPointer result = vote->GetOutput();
  result->DisconnectPipeline();
  return result;
}

template <typename TPointSet, typename TAccumulationImage>
void
NormalOrientationVoteFilter<TPointSet, TAccumulationImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumRadius: " << m_MaximumRadius << " mm" << std::endl;
  os << indent << "AccumulationDistance: " << m_AccumulationDistance << " mm (effective "
     << this->GetEffectiveAccumulationDistance() << " mm)" << std::endl;
  os << indent << "VoteMeasure: " << m_VoteMeasure << std::endl;
  os << indent << "ConsensusRadius: " << m_ConsensusRadius << " mm (last used " << m_EffectiveConsensusRadius
     << " mm)" << std::endl;
  os << indent << "PatchIds: " << m_PatchIds.size() << " labels" << std::endl;
  os << indent << "NumberOfFlippedNormals: " << m_NumberOfFlippedNormals << std::endl;
  os << indent << "NumberOfTies: " << m_NumberOfTies << std::endl;
}
} // namespace itk

#endif
