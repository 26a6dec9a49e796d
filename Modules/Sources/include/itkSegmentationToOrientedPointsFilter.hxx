/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSegmentationToOrientedPointsFilter_hxx
#define itkSegmentationToOrientedPointsFilter_hxx

#include "itkSegmentationToOrientedPointsFilter.h"

#include "itkBinaryImageToLabelMapFilter.h"
#include "itkImageScanlineConstIterator.h"
#include "itkMaskGaussianGradient.h"
#include "itkMultiThreaderBase.h"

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
struct SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::ForegroundBox
{
  RegionType    Box;      // the foreground's bounding box
  SizeValueType Count{ 0 }; // foreground voxels
};

template <typename TInputImage, typename TOutputPointSet>
struct SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::BoundaryVoxels
{
  std::vector<IndexType> Voxels;          // slice, row, column order
  SizeValueType          Foreground{ 0 }; // foreground voxels after the cavities are filled
};

// Per boundary voxel: its normal, its point and whether it has them.
template <typename TInputImage, typename TOutputPointSet>
struct SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::OrientedVoxels
{
  std::vector<OutputNormalType> Normals;
  std::vector<OutputPointType>  Points;
  std::vector<std::uint8_t>     Valid;
};

template <typename TInputImage, typename TOutputPointSet>
void
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::GenerateData()
{
  const InputImageType * input = this->GetInput();
  this->GetMultiThreader()->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  m_NumberOfBoundaryVoxels = 0;
  m_NumberOfZeroGradientVoxels = 0;
  m_NumberOfFilledVoxels = 0;
  m_VoxelIndices.clear();

  const ForegroundBox foreground = this->FindForegroundBox(input);
  this->UpdateProgress(0.1f);
  m_EffectiveSigma = (m_Sigma > 0.0) ? m_Sigma : input->GetSpacing().GetNorm();
  m_EffectiveSubVoxelSigma =
    m_SubVoxelPositioning ? ((m_SubVoxelSigma > 0.0) ? m_SubVoxelSigma : 0.5 * m_EffectiveSigma) : 0.0;
  const typename MaskImageType::Pointer mask =
    this->MakePaddedMask(input, foreground.Box, std::max(m_EffectiveSigma, m_EffectiveSubVoxelSigma));
  this->UpdateProgress(0.2f);
  if (m_FillHoles)
  {
    this->FillCavities(mask);
  }
  this->UpdateProgress(0.35f);
  const BoundaryVoxels boundary = this->FindBoundaryVoxels(mask, foreground.Box);
  m_NumberOfBoundaryVoxels = boundary.Voxels.size();
  m_NumberOfFilledVoxels = boundary.Foreground - foreground.Count;
  this->UpdateProgress(0.4f);

  const OrientedVoxels oriented =
    this->OrientBoundaryVoxels(mask, boundary.Voxels, m_EffectiveSigma, m_EffectiveSubVoxelSigma);
  m_NumberOfZeroGradientVoxels = m_NumberOfBoundaryVoxels - Self::CountValid(oriented);
  m_VoxelIndices = this->WriteOutput(boundary.Voxels, oriented, m_EffectiveSigma);
  this->UpdateProgress(1.0f);
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::FindForegroundBox(const InputImageType * input) const
  -> ForegroundBox
{
  // Min, max and integer sums do not depend on the split.
  const RegionType largest = input->GetLargestPossibleRegion();
  IndexType        lower;
  IndexType        upper;
  lower.Fill(NumericTraits<IndexValueType>::max());
  upper.Fill(NumericTraits<IndexValueType>::NonpositiveMin());
  SizeValueType foregroundCount = 0;
  std::mutex    mutex;
  this->GetMultiThreader()->template ParallelizeImageRegion<3>(
    largest,
    [&](const RegionType & region) {
      // Row by row: the first and last foreground voxel of each row.
      IndexType     lo = lower;
      IndexType     hi = upper;
      SizeValueType count = 0;
      for (ImageScanlineConstIterator<InputImageType> it(input, region); !it.IsAtEnd(); it.NextLine())
      {
        const IndexType row = it.GetIndex();
        IndexValueType  first = 0, last = 0;
        SizeValueType   rowCount = 0;
        for (IndexValueType x = row[0]; !it.IsAtEndOfLine(); ++it, ++x)
        {
          if (this->IsForeground(it.Get()))
          {
            first = rowCount == 0 ? x : first;
            last = x;
            ++rowCount;
          }
        }
        if (rowCount > 0)
        {
          lo[0] = std::min(lo[0], first);
          hi[0] = std::max(hi[0], last);
          for (unsigned int d = 1; d < 3; ++d)
          {
            lo[d] = std::min(lo[d], row[d]);
            hi[d] = std::max(hi[d], row[d]);
          }
          count += rowCount;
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
  ForegroundBox foreground;
  for (unsigned int d = 0; d < 3; ++d)
  {
    foreground.Box.SetIndex(d, lower[d]);
    foreground.Box.SetSize(d, static_cast<SizeValueType>(upper[d] - lower[d] + 1));
  }
  foreground.Count = foregroundCount;
  return foreground;
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::MakePaddedMask(const InputImageType * input,
                                                                                 const RegionType &     box,
                                                                                 double sigma) const ->
  typename MaskImageType::Pointer
{
  // The box plus the margin of the Gaussian kernels, 4 sigma (at least 2
  // voxels), all background outside the input image.
  const auto spacing = input->GetSpacing();
  RegionType maskRegion = box;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const auto margin =
      std::max<IndexValueType>(2, static_cast<IndexValueType>(std::ceil(4.0 * sigma / spacing[d])) + 1);
    maskRegion.SetIndex(d, box.GetIndex(d) - margin);
    maskRegion.SetSize(d, box.GetSize(d) + 2 * static_cast<SizeValueType>(margin));
  }
  auto mask = MaskImageType::New();
  mask->SetRegions(maskRegion);
  mask->SetSpacing(spacing);
  mask->SetOrigin(input->GetOrigin());
  mask->SetDirection(input->GetDirection());
  mask->Allocate(true);
  this->GetMultiThreader()->template ParallelizeImageRegion<3>(
    box,
    [&](const RegionType & region) {
      ImageScanlineConstIterator<InputImageType> in(input, region);
      for (; !in.IsAtEnd(); in.NextLine())
      {
        std::uint8_t * out = mask->GetBufferPointer() + mask->ComputeOffset(in.GetIndex());
        for (; !in.IsAtEndOfLine(); ++in, ++out)
        {
          *out = this->IsForeground(in.Get()) ? 1 : 0;
        }
      }
    },
    nullptr);
  return mask;
}

template <typename TInputImage, typename TOutputPointSet>
void
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::FillCavities(MaskImageType * mask) const
{
  // The face-connected components of the background other than the one of
  // the padding (which surrounds the box, so its corner is in it). ITK's
  // run-length labelling of the background, then its runs are set in
  // place. This is what BinaryFillholeImageFilter (FullyConnected off)
  // computes, without its inverted copy, output image and shape attributes
  // (perimeters): on a 512^3 tree mask, 0.4 s less.
  using LabelizerType = BinaryImageToLabelMapFilter<MaskImageType>;
  auto labelizer = LabelizerType::New();
  labelizer->SetInput(mask);
  labelizer->SetInputForegroundValue(0);
  labelizer->SetFullyConnected(false);
  labelizer->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  labelizer->Update();
  const auto * components = labelizer->GetOutput();
  const auto   outside = components->GetPixel(mask->GetBufferedRegion().GetIndex());
  for (SizeValueType k = 0; k < components->GetNumberOfLabelObjects(); ++k)
  {
    const auto * object = components->GetNthLabelObject(k);
    if (object->GetLabel() == outside)
    {
      continue;
    }
    for (SizeValueType l = 0; l < object->GetNumberOfLines(); ++l)
    {
      const auto & line = object->GetLine(l);
      auto *       run = mask->GetBufferPointer() + mask->ComputeOffset(line.GetIndex());
      std::fill(run, run + line.GetLength(), std::uint8_t{ 1 });
    }
  }
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::FindBoundaryVoxels(const MaskImageType * mask,
                                                                                     const RegionType & box) const
  -> BoundaryVoxels
{
  // Collected per slice of the box and concatenated in slice, row, column
  // order.
  struct Slice
  {
    std::vector<IndexType> m_Boundary;
    SizeValueType          m_Foreground{ 0 };
  };
  const RegionType      maskRegion = mask->GetBufferedRegion();
  const SizeValueType   numberOfSlices = box.GetSize(2);
  std::vector<Slice>    slices(numberOfSlices);
  const std::uint8_t *  maskBuffer = mask->GetBufferPointer();
  const OffsetValueType stride[3] = { 1,
                                      static_cast<OffsetValueType>(maskRegion.GetSize(0)),
                                      static_cast<OffsetValueType>(maskRegion.GetSize(0) * maskRegion.GetSize(1)) };
  this->GetMultiThreader()->ParallelizeArray(
    0,
    numberOfSlices,
    [&](SizeValueType s) {
      Slice &   slice = slices[s];
      IndexType idx;
      idx[2] = box.GetIndex(2) + static_cast<IndexValueType>(s);
      for (idx[1] = box.GetIndex(1); idx[1] < box.GetUpperIndex()[1] + 1; ++idx[1])
      {
        const OffsetValueType rowStart = (idx[1] - maskRegion.GetIndex(1)) * stride[1] +
                                         (idx[2] - maskRegion.GetIndex(2)) * stride[2] - maskRegion.GetIndex(0);
        for (idx[0] = box.GetIndex(0); idx[0] < box.GetUpperIndex()[0] + 1; ++idx[0])
        {
          const OffsetValueType offset = rowStart + idx[0];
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
          if (boundary)
          {
            slice.m_Boundary.push_back(idx);
          }
        }
      }
    },
    nullptr);
  BoundaryVoxels boundary;
  for (Slice & slice : slices)
  {
    boundary.Foreground += slice.m_Foreground;
    boundary.Voxels.insert(boundary.Voxels.end(), slice.m_Boundary.begin(), slice.m_Boundary.end());
    slice.m_Boundary = std::vector<IndexType>();
  }
  return boundary;
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::OrientBoundaryVoxels(
  const MaskImageType *          mask,
  const std::vector<IndexType> & boundaryVoxels,
  double                         sigma,
  double                         subVoxelSigma) const -> OrientedVoxels
{
  // The normals need the smoothed mask at the boundary voxels only: the
  // separable Gaussian derivative is evaluated there (MaskGaussianGradient),
  // no smoothed image of the box or of tiles around it. Blocks of voxels run
  // in parallel; each voxel's sums are in a fixed order and each block
  // writes only its own entries, so the output does not depend on the split.
  OrientedVoxels oriented;
  oriented.Normals.resize(boundaryVoxels.size());
  oriented.Points.resize(boundaryVoxels.size());
  oriented.Valid.assign(boundaryVoxels.size(), 0);
  const MaskGaussianGradient normalKernel(mask, sigma);
  const bool                 subVoxel = m_SubVoxelPositioning;
  const MaskGaussianGradient positionKernel(mask, subVoxel ? subVoxelSigma : sigma);
  const double               minimumGradient = 1e-3 / sigma;
  const double               maximumStep = mask->GetSpacing().GetNorm();
  constexpr SizeValueType    BlockSize = 256;
  const SizeValueType        numberOfBlocks = (boundaryVoxels.size() + BlockSize - 1) / BlockSize;
  this->GetMultiThreader()->ParallelizeArray(
    0,
    numberOfBlocks,
    [&](SizeValueType block) {
      const SizeValueType end = std::min<SizeValueType>(boundaryVoxels.size(), (block + 1) * BlockSize);
      for (SizeValueType i = block * BlockSize; i < end; ++i)
      {
        const IndexType & idx = boundaryVoxels[i];
        double            value = 0.0;
        double            g[3];
        normalKernel.Evaluate(idx, value, g);
        const double norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        if (!(norm > minimumGradient) || !std::isfinite(norm))
        {
          continue;
        }
        const auto p = mask->template TransformIndexToPhysicalPoint<double>(idx);
        double     step = 0.0;
        double     stepDirection[3] = { 0.0, 0.0, 0.0 };
        if (subVoxel)
        {
          // Newton step along the light gradient onto the 0.5 iso-surface.
          double smoothed = value;
          double h[3] = { g[0], g[1], g[2] };
          if (subVoxelSigma != sigma)
          {
            positionKernel.Evaluate(idx, smoothed, h);
          }
          const double hNorm = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
          if (hNorm > 1e-3 / subVoxelSigma && std::isfinite(hNorm))
          {
            step = (0.5 - smoothed) / hNorm;
            step = std::max(-maximumStep, std::min(maximumStep, step));
            for (unsigned int d = 0; d < 3; ++d)
            {
              stepDirection[d] = h[d] / hNorm;
            }
          }
        }
        for (unsigned int d = 0; d < 3; ++d)
        {
          oriented.Normals[i][d] = static_cast<typename OutputNormalType::ValueType>(static_cast<float>(g[d] / norm));
          oriented.Points[i][d] = static_cast<typename OutputPointType::ValueType>(p[d] + step * stepDirection[d]);
        }
        oriented.Valid[i] = 1;
      }
    },
    nullptr);
  return oriented;
}

template <typename TInputImage, typename TOutputPointSet>
SizeValueType
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::CountValid(const OrientedVoxels & oriented)
{
  SizeValueType total = 0;
  for (const std::uint8_t v : oriented.Valid)
  {
    total += v ? 1 : 0;
  }
  return total;
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::WriteOutput(
  const std::vector<IndexType> & boundaryVoxels,
  const OrientedVoxels &         oriented,
  double                         sigma) -> std::vector<IndexType>
{
  const SizeValueType total = Self::CountValid(oriented);
  if (total == 0)
  {
    itkExceptionMacro("All " << boundaryVoxels.size() << " boundary voxels have a vanishing gradient at sigma "
                             << sigma << " mm.");
  }
  auto outPoints = OutputPointSetType::PointsContainer::New();
  auto outNormals = OutputPointSetType::PointDataContainer::New();
  outPoints->Reserve(total);
  outNormals->Reserve(total);
  std::vector<IndexType> voxelIndices;
  voxelIndices.reserve(total);
  SizeValueType id = 0;
  for (SizeValueType i = 0; i < boundaryVoxels.size(); ++i)
  {
    if (oriented.Valid[i])
    {
      outPoints->SetElement(id, oriented.Points[i]);
      outNormals->SetElement(id, oriented.Normals[i]);
      voxelIndices.push_back(boundaryVoxels[i]);
      ++id;
    }
  }
  OutputPointSetType * output = this->GetOutput();
  output->SetPoints(outPoints);
  output->SetPointData(outNormals);
  return voxelIndices;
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
