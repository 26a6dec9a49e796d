/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSegmentationToOrientedPointsFilter_hxx
#define itkSegmentationToOrientedPointsFilter_hxx

#include "itkSegmentationToOrientedPointsFilter.h"

#include "itkBinaryFillholeImageFilter.h"
#include "itkCastImageFilter.h"
#include "itkGradientRecursiveGaussianImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkSmoothingRecursiveGaussianImageFilter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>

namespace itk
{
template <typename TInputImage, typename TOutputPointSet>
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::SegmentationToOrientedPointsFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template <typename TInputImage, typename TOutputPointSet>
void
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::SetInput(const InputImageType * image)
{
  this->ProcessObject::SetNthInput(0, const_cast<InputImageType *>(image));
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::GetInput() const -> const InputImageType *
{
  return itkDynamicCastInDebugMode<const InputImageType *>(this->GetPrimaryInput());
}

template <typename TInputImage, typename TOutputPointSet>
bool
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::IsForeground(const InputPixelType value) const
{
  switch (m_ForegroundMode)
  {
    case ForegroundModeEnum::Label:
      return value == m_Label;
    case ForegroundModeEnum::Threshold:
      return m_InsideIsBelow ? (static_cast<double>(value) < m_Threshold)
                             : (static_cast<double>(value) > m_Threshold);
    default:
      return value != NumericTraits<InputPixelType>::ZeroValue();
  }
}

template <typename TInputImage, typename TOutputPointSet>
void
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!(m_Sigma >= 0.0) || std::isinf(m_Sigma))
  {
    itkExceptionMacro("Sigma is " << m_Sigma << " mm: it must be finite and >= 0 (0 = one voxel diagonal).");
  }
  if (!(m_SubVoxelSigma >= 0.0) || std::isinf(m_SubVoxelSigma))
  {
    itkExceptionMacro("SubVoxelSigma is " << m_SubVoxelSigma
                                          << " mm: it must be finite and >= 0 (0 = half the effective Sigma).");
  }
  if (m_ForegroundMode == ForegroundModeEnum::Threshold && !std::isfinite(m_Threshold))
  {
    itkExceptionMacro("Threshold is " << m_Threshold << ": it must be finite.");
  }
  const InputImageType * input = this->GetInput();
  if (input == nullptr)
  {
    itkExceptionMacro("The input is not an image of type " << typeid(InputImageType).name() << '.');
  }
  const auto spacing = input->GetSpacing();
  for (unsigned int d = 0; d < 3; ++d)
  {
    if (!(spacing[d] > 0.0) || std::isinf(spacing[d]))
    {
      itkExceptionMacro("Input spacing " << spacing << " is invalid: every component must be finite and > 0.");
    }
  }
}

template <typename TInputImage, typename TOutputPointSet>
void
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::GenerateData()
{
  using RealImageType = Image<float, 3>;
  using GradientImageType = Image<CovariantVector<float, 3>, 3>;

  const InputImageType * input = this->GetInput();
  const RegionType       largest = input->GetLargestPossibleRegion();
  MultiThreaderBase *    threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  m_NumberOfBoundaryVoxels = 0;
  m_NumberOfZeroGradientVoxels = 0;
  m_NumberOfFilledVoxels = 0;
  m_VoxelIndices.clear();

  // 1. Bounding box and count of the foreground (min, max and integer sums do
  //    not depend on the split).
  IndexType lower;
  IndexType upper;
  lower.Fill(NumericTraits<IndexValueType>::max());
  upper.Fill(NumericTraits<IndexValueType>::NonpositiveMin());
  SizeValueType foregroundCount = 0;
  std::mutex    mutex;
  threader->template ParallelizeImageRegion<3>(
    largest,
    [&](const RegionType & region) {
      IndexType     lo = lower;
      IndexType     hi = upper;
      SizeValueType count = 0;
      for (ImageRegionConstIteratorWithIndex<InputImageType> it(input, region); !it.IsAtEnd(); ++it)
      {
        if (this->IsForeground(it.Get()))
        {
          const IndexType & idx = it.GetIndex();
          for (unsigned int d = 0; d < 3; ++d)
          {
            lo[d] = std::min(lo[d], idx[d]);
            hi[d] = std::max(hi[d], idx[d]);
          }
          ++count;
        }
      }
      const std::lock_guard<std::mutex> lock(mutex);
      for (unsigned int d = 0; d < 3; ++d)
      {
        lower[d] = std::min(lower[d], lo[d]);
        upper[d] = std::max(upper[d], hi[d]);
      }
      foregroundCount += count;
    },
    nullptr);
  if (foregroundCount == 0)
  {
    itkExceptionMacro("The mask has no foreground voxels (ForegroundMode " << m_ForegroundMode << ", image region "
                                                                           << largest << ").");
  }
  if (foregroundCount == largest.GetNumberOfPixels())
  {
    itkExceptionMacro("The foreground fills the whole image (" << foregroundCount << " voxels): no boundary.");
  }
  RegionType box;
  for (unsigned int d = 0; d < 3; ++d)
  {
    box.SetIndex(d, lower[d]);
    box.SetSize(d, static_cast<SizeValueType>(upper[d] - lower[d] + 1));
  }
  this->UpdateProgress(0.1f);

  // 2. Padded mask: the box plus a margin of 3 sigma (at least 2 voxels), all
  //    background outside the input image.
  const auto spacing = input->GetSpacing();
  m_EffectiveSigma = (m_Sigma > 0.0) ? m_Sigma : spacing.GetNorm();
  RegionType maskRegion = box;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const auto margin = std::max<IndexValueType>(
      2, static_cast<IndexValueType>(std::ceil(3.0 * m_EffectiveSigma / spacing[d])) + 1);
    maskRegion.SetIndex(d, box.GetIndex(d) - margin);
    maskRegion.SetSize(d, box.GetSize(d) + 2 * static_cast<SizeValueType>(margin));
  }
  auto mask = MaskImageType::New();
  mask->SetRegions(maskRegion);
  mask->SetSpacing(spacing);
  mask->SetOrigin(input->GetOrigin());
  mask->SetDirection(input->GetDirection());
  mask->Allocate(true);
  threader->template ParallelizeImageRegion<3>(
    box,
    [&](const RegionType & region) {
      ImageRegionConstIterator<InputImageType> in(input, region);
      ImageRegionIterator<MaskImageType>       out(mask, region);
      for (; !in.IsAtEnd(); ++in, ++out)
      {
        out.Set(this->IsForeground(in.Get()) ? 1 : 0);
      }
    },
    nullptr);
  this->UpdateProgress(0.2f);

  // 3. Fill enclosed cavities (background not connected to the padding).
  if (m_FillHoles)
  {
    using FillholeType = BinaryFillholeImageFilter<MaskImageType>;
    auto fill = FillholeType::New();
    fill->SetInput(mask);
    fill->SetForegroundValue(1);
    fill->SetFullyConnected(false);
    fill->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    fill->Update();
    MaskImageType::Pointer filled = fill->GetOutput();
    filled->DisconnectPipeline();
    mask = filled;
  }
  this->UpdateProgress(0.35f);

  // 4. Gradient (and, for sub-voxel positions, value) of the smoothed mask.
  using CastType = CastImageFilter<MaskImageType, RealImageType>;
  auto cast = CastType::New();
  cast->SetInput(mask);
  cast->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  using GradientFilterType = GradientRecursiveGaussianImageFilter<RealImageType, GradientImageType>;
  auto gradientFilter = GradientFilterType::New();
  gradientFilter->SetInput(cast->GetOutput());
  gradientFilter->SetSigma(m_EffectiveSigma);
  gradientFilter->SetUseImageDirection(true);
  gradientFilter->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  gradientFilter->Update();
  const GradientImageType * gradient = gradientFilter->GetOutput();
  // The Newton step uses a lighter smoothing: the 0.5 level of a smoothed
  // indicator is displaced inward by about sigma^2 times the curvature.
  RealImageType::Pointer     smoothed;
  GradientImageType::Pointer positionGradient;
  if (m_SubVoxelPositioning)
  {
    m_EffectiveSubVoxelSigma = (m_SubVoxelSigma > 0.0) ? m_SubVoxelSigma : 0.5 * m_EffectiveSigma;
    using SmoothingType = SmoothingRecursiveGaussianImageFilter<RealImageType, RealImageType>;
    auto smoothing = SmoothingType::New();
    smoothing->SetInput(cast->GetOutput());
    smoothing->SetSigma(m_EffectiveSubVoxelSigma);
    smoothing->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
    smoothing->Update();
    smoothed = smoothing->GetOutput();
    if (m_EffectiveSubVoxelSigma == m_EffectiveSigma)
    {
      positionGradient = gradientFilter->GetOutput();
    }
    else
    {
      auto lightGradient = GradientFilterType::New();
      lightGradient->SetInput(cast->GetOutput());
      lightGradient->SetSigma(m_EffectiveSubVoxelSigma);
      lightGradient->SetUseImageDirection(true);
      lightGradient->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
      lightGradient->Update();
      positionGradient = lightGradient->GetOutput();
    }
  }
  else
  {
    m_EffectiveSubVoxelSigma = 0.0;
  }
  if (gradient->GetBufferedRegion() != maskRegion || mask->GetBufferedRegion() != maskRegion ||
      (smoothed && smoothed->GetBufferedRegion() != maskRegion) ||
      (positionGradient && positionGradient->GetBufferedRegion() != maskRegion))
  {
    itkExceptionMacro("Internal error: smoothed mask region " << gradient->GetBufferedRegion()
                                                              << " differs from the mask region " << maskRegion);
  }
  this->UpdateProgress(0.8f);

  // 5. Boundary voxels, collected per slice of the box and concatenated in
  //    slice order.
  struct Sample
  {
    IndexType             m_Index;
    std::array<double, 3> m_Point;
    std::array<float, 3>  m_Normal;
  };
  struct Slice
  {
    std::vector<Sample> m_Samples;
    SizeValueType       m_Foreground{ 0 };
    SizeValueType       m_Boundary{ 0 };
    SizeValueType       m_ZeroGradient{ 0 };
  };
  const SizeValueType        numberOfSlices = box.GetSize(2);
  std::vector<Slice>         slices(numberOfSlices);
  const std::uint8_t *       maskBuffer = mask->GetBufferPointer();
  const auto *               gradientBuffer = gradient->GetBufferPointer();
  const float *              smoothedBuffer = smoothed ? smoothed->GetBufferPointer() : nullptr;
  const auto *               positionGradientBuffer = positionGradient ? positionGradient->GetBufferPointer() : nullptr;
  const OffsetValueType      stride[3] = { 1,
                                      static_cast<OffsetValueType>(maskRegion.GetSize(0)),
                                      static_cast<OffsetValueType>(maskRegion.GetSize(0) * maskRegion.GetSize(1)) };
  const double               minimumGradient = 1e-3 / m_EffectiveSigma;
  const double               maximumStep = spacing.GetNorm();
  const MaskImageType *      maskImage = mask.GetPointer();
  threader->ParallelizeArray(
    0,
    numberOfSlices,
    [&](SizeValueType s) {
      Slice &   slice = slices[s];
      IndexType idx;
      idx[2] = box.GetIndex(2) + static_cast<IndexValueType>(s);
      for (idx[1] = box.GetIndex(1); idx[1] < box.GetUpperIndex()[1] + 1; ++idx[1])
      {
        for (idx[0] = box.GetIndex(0); idx[0] < box.GetUpperIndex()[0] + 1; ++idx[0])
        {
          OffsetValueType offset = 0;
          for (unsigned int d = 0; d < 3; ++d)
          {
            offset += (idx[d] - maskRegion.GetIndex(d)) * stride[d];
          }
          if (maskBuffer[offset] == 0)
          {
            continue;
          }
          ++slice.m_Foreground;
          bool boundary = false;
          for (unsigned int d = 0; d < 3 && !boundary; ++d)
          {
            boundary = maskBuffer[offset - stride[d]] == 0 || maskBuffer[offset + stride[d]] == 0;
          }
          if (!boundary)
          {
            continue;
          }
          ++slice.m_Boundary;
          const auto & g = gradientBuffer[offset];
          const double norm = std::sqrt(double(g[0]) * g[0] + double(g[1]) * g[1] + double(g[2]) * g[2]);
          if (!(norm > minimumGradient) || !std::isfinite(norm))
          {
            ++slice.m_ZeroGradient;
            continue;
          }
          Sample     sample;
          const auto p = maskImage->template TransformIndexToPhysicalPoint<double>(idx);
          double     step = 0.0;
          double     stepDirection[3] = { 0.0, 0.0, 0.0 };
          if (smoothedBuffer != nullptr)
          {
            // Newton step along the light gradient onto the 0.5 iso-surface.
            const auto & h = positionGradientBuffer[offset];
            const double hNorm = std::sqrt(double(h[0]) * h[0] + double(h[1]) * h[1] + double(h[2]) * h[2]);
            if (hNorm > 1e-3 / m_EffectiveSubVoxelSigma && std::isfinite(hNorm))
            {
              step = (0.5 - static_cast<double>(smoothedBuffer[offset])) / hNorm;
              step = std::max(-maximumStep, std::min(maximumStep, step));
              for (unsigned int d = 0; d < 3; ++d)
              {
                stepDirection[d] = h[d] / hNorm;
              }
            }
          }
          sample.m_Index = idx;
          for (unsigned int d = 0; d < 3; ++d)
          {
            const double unit = g[d] / norm;
            sample.m_Normal[d] = static_cast<float>(unit);
            sample.m_Point[d] = p[d] + step * stepDirection[d];
          }
          slice.m_Samples.push_back(sample);
        }
      }
    },
    nullptr);
  this->UpdateProgress(0.95f);

  // 6. Output in slice order.
  SizeValueType total = 0;
  SizeValueType foregroundAfter = 0;
  for (const Slice & slice : slices)
  {
    total += slice.m_Samples.size();
    foregroundAfter += slice.m_Foreground;
    m_NumberOfBoundaryVoxels += slice.m_Boundary;
    m_NumberOfZeroGradientVoxels += slice.m_ZeroGradient;
  }
  m_NumberOfFilledVoxels = foregroundAfter - foregroundCount;
  if (total == 0)
  {
    itkExceptionMacro("All " << m_NumberOfBoundaryVoxels << " boundary voxels have a vanishing gradient at sigma "
                             << m_EffectiveSigma << " mm.");
  }
  auto outPoints = OutputPointSetType::PointsContainer::New();
  auto outNormals = OutputPointSetType::PointDataContainer::New();
  outPoints->Reserve(total);
  outNormals->Reserve(total);
  m_VoxelIndices.reserve(total);
  SizeValueType id = 0;
  for (Slice & slice : slices)
  {
    for (const Sample & sample : slice.m_Samples)
    {
      OutputPointType  p;
      OutputNormalType n;
      for (unsigned int d = 0; d < 3; ++d)
      {
        p[d] = static_cast<typename OutputPointType::ValueType>(sample.m_Point[d]);
        n[d] = static_cast<typename OutputNormalType::ValueType>(sample.m_Normal[d]);
      }
      outPoints->SetElement(id, p);
      outNormals->SetElement(id, n);
      m_VoxelIndices.push_back(sample.m_Index);
      ++id;
    }
    slice.m_Samples = std::vector<Sample>();
  }
  OutputPointSetType * output = this->GetOutput();
  output->SetPoints(outPoints);
  output->SetPointData(outNormals);
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputPointSet>
void
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "ForegroundMode: " << m_ForegroundMode << std::endl;
  os << indent << "Label: " << static_cast<typename NumericTraits<InputPixelType>::PrintType>(m_Label) << std::endl;
  os << indent << "Threshold: " << m_Threshold << std::endl;
  os << indent << "InsideIsBelow: " << m_InsideIsBelow << std::endl;
  os << indent << "FillHoles: " << m_FillHoles << std::endl;
  os << indent << "SubVoxelPositioning: " << m_SubVoxelPositioning << std::endl;
  os << indent << "Sigma: " << m_Sigma << std::endl;
  os << indent << "SubVoxelSigma: " << m_SubVoxelSigma << std::endl;
  os << indent << "EffectiveSigma: " << m_EffectiveSigma << std::endl;
  os << indent << "EffectiveSubVoxelSigma: " << m_EffectiveSubVoxelSigma << std::endl;
  os << indent << "NumberOfBoundaryVoxels: " << m_NumberOfBoundaryVoxels << std::endl;
  os << indent << "NumberOfZeroGradientVoxels: " << m_NumberOfZeroGradientVoxels << std::endl;
  os << indent << "NumberOfFilledVoxels: " << m_NumberOfFilledVoxels << std::endl;
}

} // namespace itk

#endif
