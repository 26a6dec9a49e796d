/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkSegmentationToOrientedPointsFilter_hxx
#define itkSegmentationToOrientedPointsFilter_hxx

#include "itkSegmentationToOrientedPointsFilter.h"

#include "itkBinaryImageToLabelMapFilter.h"
#include "itkExtractImageFilter.h"
#include "itkGradientRecursiveGaussianImageFilter.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkImageRegionIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkPlatformMultiThreader.h"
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

// The tiles of the box and the boundary voxels grouped by tile: voxel
// ByTile[k] for k in [Starts[t], Starts[t + 1]) lies in tile group t.
template <typename TInputImage, typename TOutputPointSet>
struct SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::TileGroups
{
  IndexType                  NumberOfTiles;
  SizeType                   TileSize;
  SizeType                   TileMargin;
  std::vector<SizeValueType> ByTile;
  std::vector<SizeValueType> Starts;
};

// The smoothed images of one tile; Smoothed and PositionGradient only for
// sub-voxel positioning.
template <typename TInputImage, typename TOutputPointSet>
struct SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::TileImages
{
  typename GradientImageType::ConstPointer Gradient;
  typename RealImageType::ConstPointer     Smoothed;
  typename GradientImageType::ConstPointer PositionGradient;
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
  const typename MaskImageType::Pointer mask = this->MakePaddedMask(input, foreground.Box, m_EffectiveSigma);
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

  m_EffectiveSubVoxelSigma =
    m_SubVoxelPositioning ? ((m_SubVoxelSigma > 0.0) ? m_SubVoxelSigma : 0.5 * m_EffectiveSigma) : 0.0;
  const TileGroups tiles = this->GroupByTile(
    boundary.Voxels, foreground.Box, input->GetSpacing(), std::max(m_EffectiveSigma, m_EffectiveSubVoxelSigma));
  const OrientedVoxels oriented = this->OrientBoundaryVoxels(
    mask, foreground.Box, boundary.Voxels, tiles, m_EffectiveSigma, m_EffectiveSubVoxelSigma);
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
  // The box plus a margin of 3 sigma (at least 2 voxels), all background
  // outside the input image.
  const auto spacing = input->GetSpacing();
  RegionType maskRegion = box;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const auto margin =
      std::max<IndexValueType>(2, static_cast<IndexValueType>(std::ceil(3.0 * sigma / spacing[d])) + 1);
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
      ImageRegionConstIterator<InputImageType> in(input, region);
      ImageRegionIterator<MaskImageType>       out(mask, region);
      for (; !in.IsAtEnd(); ++in, ++out)
      {
        out.Set(this->IsForeground(in.Get()) ? 1 : 0);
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
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::GroupByTile(
  const std::vector<IndexType> & boundaryVoxels,
  const RegionType &             box,
  const SpacingType &            spacing,
  double                         largestSigma) const -> TileGroups
{
  TileGroups tiles;
  for (unsigned int d = 0; d < 3; ++d)
  {
    tiles.TileSize[d] = (m_GradientTileSize > 0) ? m_GradientTileSize : box.GetSize(d);
    tiles.NumberOfTiles[d] =
      static_cast<IndexValueType>((box.GetSize(d) + tiles.TileSize[d] - 1) / tiles.TileSize[d]);
    tiles.TileMargin[d] = static_cast<SizeValueType>(std::ceil(4.0 * largestSigma / spacing[d])) + 1;
  }
  auto tileOf = [&](const IndexType & idx) {
    SizeValueType id = 0;
    for (int d = 2; d >= 0; --d)
    {
      id = id * static_cast<SizeValueType>(tiles.NumberOfTiles[d]) +
           static_cast<SizeValueType>(idx[d] - box.GetIndex(d)) / tiles.TileSize[d];
    }
    return id;
  };
  // Within a tile the voxels keep their order.
  std::vector<SizeValueType> & byTile = tiles.ByTile;
  byTile.resize(boundaryVoxels.size());
  for (SizeValueType i = 0; i < byTile.size(); ++i)
  {
    byTile[i] = i;
  }
  std::stable_sort(byTile.begin(), byTile.end(), [&](SizeValueType a, SizeValueType b) {
    return tileOf(boundaryVoxels[a]) < tileOf(boundaryVoxels[b]);
  });
  for (SizeValueType i = 0; i < byTile.size(); ++i)
  {
    if (i == 0 || tileOf(boundaryVoxels[byTile[i]]) != tileOf(boundaryVoxels[byTile[i - 1]]))
    {
      tiles.Starts.push_back(i);
    }
  }
  tiles.Starts.push_back(byTile.size());
  return tiles;
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::OrientBoundaryVoxels(
  const MaskImageType *          mask,
  const RegionType &             box,
  const std::vector<IndexType> & boundaryVoxels,
  const TileGroups &             tiles,
  double                         sigma,
  double                         subVoxelSigma) const -> OrientedVoxels
{
  // The normals need the smoothed mask only near the boundary, a thin shell
  // of a thick-walled box. Each tile holding boundary voxels is cut out of
  // the padded mask with a margin of 4 sigma (clipped to the padded mask,
  // whose own edges are background as before) and smoothed on its own. The
  // recursive filter extends a line by its end value; the error this makes
  // at the tile core, where the true neighbours were cut off, decays with
  // the filter's exponential tail: under 1e-3 of a unit normal (0.06
  // degrees) at 4 sigma, even for 3-voxel tiles (tested). The tile images
  // stay small (no full-box float and vector images, a 512^3 mask: 1.2 GB
  // less), and the tiles depend on the box only, not on the work units.
  OrientedVoxels oriented;
  oriented.Normals.resize(boundaryVoxels.size());
  oriented.Points.resize(boundaryVoxels.size());
  oriented.Valid.assign(boundaryVoxels.size(), 0);
  const SizeValueType numberOfTileGroups = tiles.Starts.size() - 1;
  // The tiles run in parallel, each through single-work-unit filters. The
  // gradient filter's internal passes still use the global default threader
  // (it does not pass its work units on), so the tile loop runs on platform
  // threads: from the pool's own workers, those passes would wait on the
  // pool they occupy. Each tile writes only its own voxels' entries.
  const RegionType maskRegion = mask->GetBufferedRegion();
  auto             tileThreader = PlatformMultiThreader::New();
  tileThreader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  tileThreader->ParallelizeArray(
    0,
    numberOfTileGroups,
    [&](SizeValueType t) {
      const RegionType tile =
        Self::TileRegion(boundaryVoxels[tiles.ByTile[tiles.Starts[t]]], box, maskRegion, tiles);
      const TileImages images = this->SmoothTile(mask, tile, sigma, subVoxelSigma);
      Self::OrientTileVoxels(mask, boundaryVoxels, tiles, t, images, sigma, subVoxelSigma, oriented);
    },
    nullptr);
  return oriented;
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::TileRegion(const IndexType &  first,
                                                                             const RegionType & box,
                                                                             const RegionType & maskRegion,
                                                                             const TileGroups & tiles) -> RegionType
{
  // The tile's core (clipped to the box) plus the margin, inside the padded
  // mask.
  RegionType tile;
  for (unsigned int d = 0; d < 3; ++d)
  {
    const IndexValueType core =
      box.GetIndex(d) +
      static_cast<IndexValueType>(((first[d] - box.GetIndex(d)) / tiles.TileSize[d]) * tiles.TileSize[d]);
    const IndexValueType coreEnd =
      std::min<IndexValueType>(core + static_cast<IndexValueType>(tiles.TileSize[d]), box.GetUpperIndex()[d] + 1);
    const IndexValueType lo =
      std::max<IndexValueType>(core - static_cast<IndexValueType>(tiles.TileMargin[d]), maskRegion.GetIndex(d));
    const IndexValueType hi = std::min<IndexValueType>(coreEnd + static_cast<IndexValueType>(tiles.TileMargin[d]),
                                                       maskRegion.GetUpperIndex()[d] + 1);
    tile.SetIndex(d, lo);
    tile.SetSize(d, static_cast<SizeValueType>(hi - lo));
  }
  return tile;
}

template <typename TInputImage, typename TOutputPointSet>
auto
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::SmoothTile(const MaskImageType * mask,
                                                                             const RegionType &    tile,
                                                                             double                sigma,
                                                                             double subVoxelSigma) const -> TileImages
{
  using ExtractType = ExtractImageFilter<MaskImageType, RealImageType>;
  using GradientFilterType = GradientRecursiveGaussianImageFilter<RealImageType, GradientImageType>;
  using SmoothingType = SmoothingRecursiveGaussianImageFilter<RealImageType, RealImageType>;
  // A graft per tile: the pipelines of concurrent tiles must not share one
  // input object (each sets its requested region).
  auto maskView = MaskImageType::New();
  maskView->Graft(mask);
  auto extract = ExtractType::New();
  extract->SetInput(maskView);
  extract->SetExtractionRegion(tile);
  extract->SetDirectionCollapseToSubmatrix();
  extract->SetNumberOfWorkUnits(1);
  auto gradientFilter = GradientFilterType::New();
  gradientFilter->SetInput(extract->GetOutput());
  gradientFilter->SetSigma(sigma);
  gradientFilter->SetUseImageDirection(true);
  gradientFilter->SetNumberOfWorkUnits(1);
  gradientFilter->Update();
  TileImages images;
  images.Gradient = gradientFilter->GetOutput();
  // The Newton step uses a lighter smoothing: the 0.5 level of a smoothed
  // indicator is displaced inward by about sigma^2 times the curvature.
  if (m_SubVoxelPositioning)
  {
    auto smoothing = SmoothingType::New();
    smoothing->SetInput(extract->GetOutput());
    smoothing->SetSigma(subVoxelSigma);
    smoothing->SetNumberOfWorkUnits(1);
    smoothing->Update();
    images.Smoothed = smoothing->GetOutput();
    if (subVoxelSigma == sigma)
    {
      images.PositionGradient = gradientFilter->GetOutput();
    }
    else
    {
      auto lightGradient = GradientFilterType::New();
      lightGradient->SetInput(extract->GetOutput());
      lightGradient->SetSigma(subVoxelSigma);
      lightGradient->SetUseImageDirection(true);
      lightGradient->SetNumberOfWorkUnits(1);
      lightGradient->Update();
      images.PositionGradient = lightGradient->GetOutput();
    }
  }
  return images;
}

template <typename TInputImage, typename TOutputPointSet>
void
SegmentationToOrientedPointsFilter<TInputImage, TOutputPointSet>::OrientTileVoxels(
  const MaskImageType *          mask,
  const std::vector<IndexType> & boundaryVoxels,
  const TileGroups &             tiles,
  SizeValueType                  t,
  const TileImages &             images,
  double                         sigma,
  double                         subVoxelSigma,
  OrientedVoxels &               oriented)
{
  const double minimumGradient = 1e-3 / sigma;
  const double maximumStep = mask->GetSpacing().GetNorm();
  for (SizeValueType k = tiles.Starts[t]; k < tiles.Starts[t + 1]; ++k)
  {
    const SizeValueType i = tiles.ByTile[k];
    const IndexType &   idx = boundaryVoxels[i];
    const auto &        g = images.Gradient->GetPixel(idx);
    const double        norm = std::sqrt(double(g[0]) * g[0] + double(g[1]) * g[1] + double(g[2]) * g[2]);
    if (!(norm > minimumGradient) || !std::isfinite(norm))
    {
      continue;
    }
    const auto p = mask->template TransformIndexToPhysicalPoint<double>(idx);
    double     step = 0.0;
    double     stepDirection[3] = { 0.0, 0.0, 0.0 };
    if (images.Smoothed)
    {
      // Newton step along the light gradient onto the 0.5 iso-surface.
      const auto & h = images.PositionGradient->GetPixel(idx);
      const double hNorm = std::sqrt(double(h[0]) * h[0] + double(h[1]) * h[1] + double(h[2]) * h[2]);
      if (hNorm > 1e-3 / subVoxelSigma && std::isfinite(hNorm))
      {
        step = (0.5 - static_cast<double>(images.Smoothed->GetPixel(idx))) / hNorm;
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
  os << indent << "GradientTileSize: " << m_GradientTileSize << std::endl;
  os << indent << "EffectiveSigma: " << m_EffectiveSigma << std::endl;
  os << indent << "EffectiveSubVoxelSigma: " << m_EffectiveSubVoxelSigma << std::endl;
  os << indent << "NumberOfBoundaryVoxels: " << m_NumberOfBoundaryVoxels << std::endl;
  os << indent << "NumberOfZeroGradientVoxels: " << m_NumberOfZeroGradientVoxels << std::endl;
  os << indent << "NumberOfFilledVoxels: " << m_NumberOfFilledVoxels << std::endl;
}

} // namespace itk

#endif
