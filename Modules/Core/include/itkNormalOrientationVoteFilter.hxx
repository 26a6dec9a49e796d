/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkNormalOrientationVoteFilter_hxx
#define itkNormalOrientationVoteFilter_hxx

#include "itkNormalOrientationVoteFilter.h"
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
namespace TubeVoteDetail
{
/** Fixed-radius neighbours of points by bucketing them in cubic cells of the
 * radius' size (physical space): a query visits the 3^D cells around the
 * point's own, in a fixed order, so results do not depend on threads. */
template <unsigned int VDimension>
class CellNeighbourhood
{
public:
  using KeyType = std::array<std::int64_t, VDimension>;

  template <typename TPoints>
  CellNeighbourhood(const TPoints * points, double radius)
    : m_SquaredRadius(radius * radius)
  {
    const SizeValueType n = points->Size();
    m_Keys.resize(n);
    m_Order.resize(n);
    for (SizeValueType i = 0; i < n; ++i)
    {
      const auto & p = points->ElementAt(i);
      for (unsigned int k = 0; k < VDimension; ++k)
      {
        const double c = std::floor(static_cast<double>(p[k]) / radius);
        m_Keys[i][k] = static_cast<std::int64_t>(std::min(1e15, std::max(-1e15, c)));
      }
      m_Order[i] = i;
    }
    std::sort(m_Order.begin(), m_Order.end(), [this](SizeValueType a, SizeValueType b) {
      return m_Keys[a] != m_Keys[b] ? m_Keys[a] < m_Keys[b] : a < b;
    });
    m_SortedKeys.resize(n);
    for (SizeValueType i = 0; i < n; ++i)
    {
      m_SortedKeys[i] = m_Keys[m_Order[i]];
    }
  }

  /** The point at position `rank` of the cell order (by cell, then id):
   * walking the ranks visits the points cell by cell. */
  SizeValueType
  PointAtRank(SizeValueType rank) const
  {
    return m_Order[rank];
  }

  /** The 3^D cells around point i's own, in a fixed order, as ranges of
   * ranks. Points of one cell share them: a walk in rank order looks them up
   * once per cell instead of once per point. */
  using RangeType = std::pair<SizeValueType, SizeValueType>;
  static constexpr unsigned int NumberOfCells = VDimension == 1 ? 3 : (VDimension == 2 ? 9 : 27);
  using RangesType = std::array<RangeType, NumberOfCells>;
  void
  NeighbourCells(SizeValueType i, RangesType & ranges) const
  {
    static_assert(VDimension <= 3, "CellNeighbourhood handles 1 to 3 dimensions.");
    for (unsigned int c = 0; c < NumberOfCells; ++c)
    {
      KeyType      key = m_Keys[i];
      unsigned int code = c;
      for (unsigned int k = 0; k < VDimension; ++k, code /= 3)
      {
        key[k] += static_cast<std::int64_t>(code % 3) - 1;
      }
      const auto range = std::equal_range(m_SortedKeys.begin(), m_SortedKeys.end(), key);
      ranges[c] = RangeType(static_cast<SizeValueType>(range.first - m_SortedKeys.begin()),
                            static_cast<SizeValueType>(range.second - m_SortedKeys.begin()));
    }
  }

  /** Whether points i and j (ids) fall in the same cell. */
  bool
  SameCell(SizeValueType i, SizeValueType j) const
  {
    return m_Keys[i] == m_Keys[j];
  }

  /** Calls visit(j) for every point j (i included) within the radius of i,
   * among the cells `ranges` (NeighbourCells(i)), in their fixed order. */
  template <typename TPoints, typename TVisitor>
  void
  ForEachNeighbour(const TPoints * points, SizeValueType i, const RangesType & ranges, TVisitor && visit) const
  {
    const auto & p = points->ElementAt(i);
    for (const RangeType & range : ranges)
    {
      for (SizeValueType r = range.first; r < range.second; ++r)
      {
        const SizeValueType j = m_Order[r];
        const auto &        q = points->ElementAt(j);
        double              d2 = 0.0;
        for (unsigned int k = 0; k < VDimension; ++k)
        {
          const double d = static_cast<double>(q[k]) - static_cast<double>(p[k]);
          d2 += d * d;
        }
        if (d2 <= m_SquaredRadius)
        {
          visit(j);
        }
      }
    }
  }

private:
  double                     m_SquaredRadius;
  std::vector<KeyType>       m_Keys;
  std::vector<SizeValueType> m_Order;
  std::vector<KeyType>       m_SortedKeys;
};
} // namespace TubeVoteDetail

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
  // neighbour's normal with its own. The sums are of integers (exact).
  double maxSpacing = 0.0;
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    maxSpacing = std::max(maxSpacing, accumulation->GetSpacing()[k]);
  }
  const double radius = m_ConsensusRadius < 0.0 ? 2.0 * maxSpacing : m_ConsensusRadius;
  m_EffectiveConsensusRadius = radius;
  if (radius > 0.0)
  {
    std::vector<double> own;
    own.swap(m_Margins);
    m_Margins.assign(n, 0.0);
    const TubeVoteDetail::CellNeighbourhood<ImageDimension> neighbourhood(coords, radius);
    // Walked in cell order, so that the points of a cell share one lookup
    // of their neighbour cells; each point's sum runs over the same cells in
    // the same order whatever the chunk, so it does not depend on threads.
    threader->ParallelizeArray(
      0,
      chunks,
      [&](SizeValueType chunk) {
        const SizeValueType end = std::min(n, (chunk + 1) * chunkSize);
        typename TubeVoteDetail::CellNeighbourhood<ImageDimension>::RangesType ranges;
        SizeValueType                                                          rangesOf = n;
        for (SizeValueType rank = chunk * chunkSize; rank < end; ++rank)
        {
          const SizeValueType i = neighbourhood.PointAtRank(rank);
          if (rangesOf == n || !neighbourhood.SameCell(i, rangesOf))
          {
            neighbourhood.NeighbourCells(i, ranges);
            rangesOf = i;
          }
          const auto & ni = normals->ElementAt(i);
          double       sum = 0.0;
          neighbourhood.ForEachNeighbour(coords, i, ranges, [&](SizeValueType j) {
            const auto & nj = normals->ElementAt(j);
            double       dot = 0.0;
            for (unsigned int k = 0; k < ImageDimension; ++k)
            {
              dot += static_cast<double>(ni[k]) * static_cast<double>(nj[k]);
            }
            sum += dot * own[j];
          });
          m_Margins[i] = sum;
        }
      },
      nullptr);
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

  // Serial, in point order: the output and the counts.
  auto outPoints = PointSetType::PointsContainer::New();
  auto outNormals = PointSetType::PointDataContainer::New();
  outPoints->Reserve(n);
  outNormals->Reserve(n);
  m_NumberOfFlippedNormals = 0;
  m_NumberOfTies = 0;
  for (SizeValueType i = 0; i < n; ++i)
  {
    outPoints->SetElement(i, coords->ElementAt(i));
    const NormalType & v = normals->ElementAt(i);
    if (m_Margins[i] < 0.0)
    {
      outNormals->SetElement(i, -v);
      ++m_NumberOfFlippedNormals;
    }
    else
    {
      outNormals->SetElement(i, v);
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
