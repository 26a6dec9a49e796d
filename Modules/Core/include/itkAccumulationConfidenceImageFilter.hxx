/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkAccumulationConfidenceImageFilter_hxx
#define itkAccumulationConfidenceImageFilter_hxx

#include "itkDigitalRayTraversal.h"
#include "itkLazyZeroImageContainer.h"
#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace itk
{
namespace TubeVoteDetail
{
/** Stores the zero that is already at `p` (relaxed atomic, so concurrent
 * touches of one voxel are well defined): faults its page in this thread. */
template <typename T>
inline void
TouchZero(T * p)
{
  T zero{};
  __atomic_store(p, &zero, __ATOMIC_RELAXED);
}
} // namespace TubeVoteDetail

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::
  AccumulationConfidenceImageFilter()
{
  this->SetNumberOfRequiredInputs(2);
  this->SetNumberOfRequiredOutputs(4);
  for (unsigned int i = 1; i < 4; ++i)
  {
    this->SetNthOutput(i, this->MakeOutput(i));
  }
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
DataObject::Pointer
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::MakeOutput(
  DataObjectPointerArraySizeType idx)
{
  switch (idx)
  {
    case 1:
      return VoteImageType::New().GetPointer();
    case 3:
      return RayMaximumObjectType::New().GetPointer();
    default:
      return OutputImageType::New().GetPointer();
  }
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
void
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::SetPointSet(
  const InputPointSetType * points)
{
  this->ProcessObject::SetNthInput(1, const_cast<InputPointSetType *>(points));
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
auto
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::GetPointSet() const
  -> const InputPointSetType *
{
  return itkDynamicCastInDebugMode<const InputPointSetType *>(this->ProcessObject::GetInput(1));
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
auto
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::GetVotesOutput()
  -> VoteImageType *
{
  return itkDynamicCastInDebugMode<VoteImageType *>(this->ProcessObject::GetOutput(1));
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
auto
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::GetRadiusOutput()
  -> OutputImageType *
{
  return this->GetOutput(2);
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
auto
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::GetRayMaximaOutput()
  -> RayMaximumObjectType *
{
  return itkDynamicCastInDebugMode<RayMaximumObjectType *>(this->ProcessObject::GetOutput(3));
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
auto
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::GetRayMaxima() const
  -> const RayMaximumContainer &
{
  return itkDynamicCastInDebugMode<const RayMaximumObjectType *>(this->ProcessObject::GetOutput(3))->Get();
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
void
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::VerifyPreconditions()
  ITKv5_CONST
{
  if (this->GetPointSet() == nullptr)
  {
    itkExceptionMacro("No oriented point set: call SetPointSet() with the points that made the accumulation");
  }
  Superclass::VerifyPreconditions();
  const double d = this->GetEffectiveAccumulationDistance();
  if (!std::isfinite(m_MaximumRadius) || m_MaximumRadius < 0.0 || !std::isfinite(m_AccumulationDistance) ||
      m_AccumulationDistance < 0.0 || !(d > 0.0))
  {
    itkExceptionMacro("The accumulation distance must be positive and finite: MaximumRadius = "
                      << m_MaximumRadius << " mm, AccumulationDistance = " << m_AccumulationDistance << " mm");
  }
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
void
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  auto * input = const_cast<AccumulationImageType *>(this->GetInput());
  if (input)
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
void
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::EnlargeOutputRequestedRegion(
  DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  if (auto * image = dynamic_cast<ImageBase<ImageDimension> *>(output))
  {
    image->SetRequestedRegionToLargestPossibleRegion();
  }
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
void
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::GenerateData()
{
  const AccumulationImageType * accumulation = this->GetInput();
  const InputPointSetType *     points = this->GetPointSet();
  NormalRayGeometry<ImageDimension>::VerifyOrientedPoints(points, this->GetNameOfClass());

  const auto region = accumulation->GetLargestPossibleRegion();
  auto       allocate = [&region](ImageBase<ImageDimension> * image) {
    image->SetBufferedRegion(region);
    image->SetRequestedRegion(region);
  };
  OutputImageType * confidence = this->GetOutput(0);
  VoteImageType *   votes = this->GetVotesOutput();
  OutputImageType * radius = this->GetRadiusOutput();
  allocate(confidence);
  allocate(votes);
  allocate(radius);
  // All three start at zero and are written only where a ray has its
  // maximum (at most one voxel per point): lazily mapped zero pages, so only
  // the pages that receive a vote are ever faulted; small pages, as the
  // maxima gather near the axes and most 4 KiB pages get none (huge pages
  // made the whole of each image resident: Performance.md, sixth round).
  AllocateLazyZero(confidence, false);
  AllocateLazyZero(votes, false);
  AllocateLazyZero(radius, false);

  const auto *        accBuffer = accumulation->GetBufferPointer();
  auto *              voteBuffer = votes->GetBufferPointer();
  auto *              radiusBuffer = radius->GetBufferPointer();
  auto *              confBuffer = confidence->GetBufferPointer();
  const auto *        coords = points->GetPoints();
  const auto *        normals = points->GetPointData();
  const SizeValueType n = coords->Size();

  RayMaximumContainer & maxima = this->GetRayMaximaOutput()->Get();
  maxima.assign(n, RayMaximum{});
  this->GetRayMaximaOutput()->Modified();

  // Pass 1, parallel: the first strict maximum along every ray. Each ray
  // writes only its own slot.
  const NormalRayGeometry<ImageDimension>   geometry(accumulation, this->GetEffectiveAccumulationDistance());
  const DigitalRayTraversal<ImageDimension> traversal(region.GetSize());
  MultiThreaderBase *                       threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  const SizeValueType chunkSize = 4096;
  const SizeValueType chunks = (n + chunkSize - 1) / chunkSize;
  threader->ParallelizeArray(
    0,
    chunks,
    [&](SizeValueType chunk) {
      typename DigitalRayTraversal<ImageDimension>::ContinuousIndexType a;
      typename DigitalRayTraversal<ImageDimension>::ContinuousIndexType b;
      const SizeValueType                                       end = std::min(n, (chunk + 1) * chunkSize);
      for (SizeValueType i = chunk * chunkSize; i < end; ++i)
      {
        const auto & p = coords->ElementAt(i);
        if (!geometry.GetRay(p, normals->ElementAt(i), a, b))
        {
          continue;
        }
        OffsetValueType best = -1;
        uint32_t        bestValue = 0;
        traversal.Traverse(a, b, [&](OffsetValueType offset, double) {
          const auto value = static_cast<uint32_t>(accBuffer[offset]);
          if (value > bestValue)
          {
            bestValue = value;
            best = offset;
          }
        });
        if (best >= 0)
        {
          const auto   centre = geometry.IndexToPhysical(accumulation->ComputeIndex(best));
          double       d2 = 0.0;
          for (unsigned int k = 0; k < ImageDimension; ++k)
          {
            const double dk = centre[k] - static_cast<double>(p[k]);
            d2 += dk * dk;
          }
          maxima[i] = RayMaximum{ best, static_cast<float>(std::sqrt(d2)), bestValue };
          // First touch of the voxel's pages in the three outputs, here in
          // the worker threads rather than in the sequential pass 2 (the
          // stored value is the zero already there).
          TubeVoteDetail::TouchZero(voteBuffer + best);
          TubeVoteDetail::TouchZero(radiusBuffer + best);
          TubeVoteDetail::TouchZero(confBuffer + best);
        }
      }
    },
    nullptr);
  this->UpdateProgress(0.7f);

  // The voted region: the bounding box of the maxima (serial, one index
  // per point).
  {
    using IndexType = typename AccumulationImageType::IndexType;
    IndexType lo;
    IndexType hi;
    lo.Fill(NumericTraits<IndexValueType>::max());
    hi.Fill(NumericTraits<IndexValueType>::NonpositiveMin());
    bool any = false;
    for (SizeValueType i = 0; i < n; ++i)
    {
      if (maxima[i].Offset >= 0)
      {
        const IndexType index = accumulation->ComputeIndex(maxima[i].Offset);
        for (unsigned int k = 0; k < ImageDimension; ++k)
        {
          lo[k] = std::min(lo[k], index[k]);
          hi[k] = std::max(hi[k], index[k]);
        }
        any = true;
      }
    }
    m_VotedRegion = RegionType();
    if (any)
    {
      typename RegionType::SizeType size;
      for (unsigned int k = 0; k < ImageDimension; ++k)
      {
        size[k] = static_cast<SizeValueType>(hi[k] - lo[k] + 1);
      }
      m_VotedRegion.SetIndex(lo);
      m_VotedRegion.SetSize(size);
    }
  }

  // Pass 2, sequential in point order: votes and radii (deterministic sums).
  const RadiusEstimatorEnum estimator = m_RadiusEstimator;
  // owner[i]: point i is the first (in point order) to vote for its voxel,
  // so that pass 3 finalises each voted voxel exactly once (1 bit per point).
  std::vector<bool> owner(n, false);
  if (estimator == RadiusEstimatorEnum::Median)
  {
    std::vector<uint32_t> order;
    order.reserve(n);
    for (SizeValueType i = 0; i < n; ++i)
    {
      if (maxima[i].Offset >= 0)
      {
        order.push_back(static_cast<uint32_t>(i));
      }
    }
    std::sort(order.begin(), order.end(), [&maxima](uint32_t x, uint32_t y) {
      return maxima[x].Offset != maxima[y].Offset ? maxima[x].Offset < maxima[y].Offset
                                                  : maxima[x].Distance < maxima[y].Distance;
    });
    for (std::size_t s = 0; s < order.size();)
    {
      std::size_t e = s;
      while (e < order.size() && maxima[order[e]].Offset == maxima[order[s]].Offset)
      {
        ++e;
      }
      const std::size_t count = e - s;
      const float       lo = maxima[order[s + (count - 1) / 2]].Distance;
      const float       hi = maxima[order[s + count / 2]].Distance;
      voteBuffer[maxima[order[s]].Offset] = static_cast<typename VoteImageType::PixelType>(count);
      radiusBuffer[maxima[order[s]].Offset] = 0.5f * (lo + hi);
      owner[order[s]] = true;
      s = e;
    }
  }
  else
  {
    for (SizeValueType i = 0; i < n; ++i)
    {
      const RayMaximum & m = maxima[i];
      if (m.Offset < 0)
      {
        continue;
      }
      const auto previous = voteBuffer[m.Offset]++;
      if (previous == 0)
      {
        owner[i] = true;
      }
      auto &     r = radiusBuffer[m.Offset];
      switch (estimator)
      {
        case RadiusEstimatorEnum::Minimum:
          r = previous == 0 ? m.Distance : std::min(r, m.Distance);
          break;
        case RadiusEstimatorEnum::Maximum:
          r = previous == 0 ? m.Distance : std::max(r, m.Distance);
          break;
        default:
          r += m.Distance;
      }
    }
  }
  this->UpdateProgress(0.9f);

  // Pass 3: confidence, and the mean radius, at the voted voxels only (each
  // once, through the point that owns it): every other voxel has no vote,
  // hence confidence 0 and radius 0, which the zero buffers already hold.
  // Per-voxel, independent.
  const auto minimum = std::max<uint32_t>(1, m_MinimumAccumulation);
  const bool mean = estimator == RadiusEstimatorEnum::Mean;
  threader->ParallelizeArray(
    0,
    chunks,
    [&](SizeValueType chunk) {
      const SizeValueType end = std::min(n, (chunk + 1) * chunkSize);
      for (SizeValueType i = chunk * chunkSize; i < end; ++i)
      {
        if (!owner[i])
        {
          continue;
        }
        const OffsetValueType v = maxima[i].Offset;
        const auto            a = static_cast<uint32_t>(accBuffer[v]);
        const auto            k = static_cast<uint32_t>(voteBuffer[v]);
        confBuffer[v] = a >= minimum ? static_cast<float>(static_cast<double>(k) / a) : 0.0f;
        if (mean)
        {
          radiusBuffer[v] = static_cast<float>(static_cast<double>(radiusBuffer[v]) / k);
        }
      }
    },
    nullptr);
  this->UpdateProgress(1.0f);
}

template <typename TInputPointSet, typename TAccumulationImage, typename TOutputImage>
void
AccumulationConfidenceImageFilter<TInputPointSet, TAccumulationImage, TOutputImage>::PrintSelf(std::ostream & os,
                                                                                               Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumRadius: " << m_MaximumRadius << " mm" << std::endl;
  os << indent << "AccumulationDistance: " << m_AccumulationDistance << " mm (effective "
     << this->GetEffectiveAccumulationDistance() << " mm)" << std::endl;
  os << indent << "MinimumAccumulation: " << m_MinimumAccumulation << std::endl;
  os << indent << "RadiusEstimator: " << static_cast<int>(m_RadiusEstimator) << std::endl;
  os << indent << "VotedRegion: " << m_VotedRegion << std::endl;
}
} // namespace itk

#endif
