/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkConfidenceToCenterlineGraphFilter_hxx
#define itkConfidenceToCenterlineGraphFilter_hxx

#include "itkFlatStructuringElement.h"
#include "itkMultiThreaderBase.h"
#include "itkSparseFaceComponents.h"
#include "itkSparseFastMarching.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <unordered_set>
#include <vector>

namespace itk
{
template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::
  ConfidenceToCenterlineGraphFilter()
{
  this->SetNumberOfRequiredInputs(3);
  this->SetNumberOfRequiredOutputs(1);
  this->SetNthOutput(0, this->MakeOutput(0));
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
DataObject::Pointer
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::MakeOutput(
  DataObjectPointerArraySizeType)
{
  return GraphType::New().GetPointer();
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::SetStartPoint(
  const PointType & point)
{
  if (!m_HasStartPoint || point != m_StartPoint)
  {
    m_StartPoint = point;
    m_HasStartPoint = true;
    this->Modified();
  }
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::ClearStartPoint()
{
  if (m_HasStartPoint)
  {
    m_HasStartPoint = false;
    this->Modified();
  }
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
double
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::GetGridStep() const
{
  const auto * image = this->GetConfidenceImage();
  double       h = 0.0;
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    h = std::max(h, image ? image->GetSpacing()[k] : 1.0);
  }
  return h;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::GetDilationOffsets(
  const SpacingType & spacing,
  double              distance) -> std::vector<OffsetType>
{
  using KernelType = FlatStructuringElement<ImageDimension>;
  typename KernelType::RadiusType radius;
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    radius[k] = static_cast<SizeValueType>(std::floor(distance / spacing[k]));
  }
  KernelType kernel;
  kernel.SetRadius(radius);
  std::vector<OffsetType> active;
  for (unsigned int i = 0; i < kernel.Size(); ++i)
  {
    const auto offset = kernel.GetOffset(i);
    double     squared = 0.0;
    for (unsigned int k = 0; k < ImageDimension; ++k)
    {
      squared += (offset[k] * spacing[k]) * (offset[k] * spacing[k]);
    }
    if (squared < distance * distance * (1.0 - 1e-9))
    {
      active.push_back(offset);
    }
  }
  return active;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
double
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::GetEffectiveDilationDistance()
  const
{
  return m_DilationDistance > 0.0 ? m_DilationDistance : 2.0 * this->GetGridStep();
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
double
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::GetEffectiveGeodesicInterval()
  const
{
  return m_GeodesicInterval > 0.0 ? m_GeodesicInterval : 3.0 * this->GetGridStep();
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::VerifyPreconditions()
  ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  if (!std::isfinite(m_ConfidenceThreshold) || m_ConfidenceThreshold < 0.0 || m_ConfidenceThreshold > 1.0)
  {
    itkExceptionMacro("ConfidenceThreshold must lie in [0, 1], got " << m_ConfidenceThreshold);
  }
  if (!std::isfinite(m_MinimumAccumulation) || m_MinimumAccumulation < 0.0)
  {
    itkExceptionMacro("MinimumAccumulation must be non-negative, got " << m_MinimumAccumulation);
  }
  if (!std::isfinite(m_DilationDistance) || m_DilationDistance < 0.0)
  {
    itkExceptionMacro("DilationDistance must be non-negative and finite, got " << m_DilationDistance << " mm");
  }
  if (!std::isfinite(m_GeodesicInterval) || m_GeodesicInterval < 0.0)
  {
    itkExceptionMacro("GeodesicInterval must be non-negative and finite, got " << m_GeodesicInterval << " mm");
  }
  const double h = this->GetGridStep();
  if (this->GetEffectiveGeodesicInterval() < h)
  {
    itkExceptionMacro("GeodesicInterval (" << this->GetEffectiveGeodesicInterval()
                                           << " mm) must be at least the largest voxel spacing (" << h << " mm)");
  }
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::GenerateInputRequestedRegion()
{
  for (unsigned int i = 0; i < 3; ++i)
  {
    if (auto * image = dynamic_cast<ImageBase<ImageDimension> *>(this->ProcessObject::GetInput(i)))
    {
      image->SetRequestedRegionToLargestPossibleRegion();
    }
  }
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
struct ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::CenterlineVoxels
{
  std::vector<SizeValueType> Offsets; // full-image offsets, raster order
  IndexType                  Lower;   // their bounding box
  IndexType                  Upper;
  double                     LargestConfidence{ 0.0 }; // over all voted voxels, for the error message
};

// The crop: the centerline voxels' bounding box grown by the dilation
// distance. Every set below is a sorted list of crop offsets (x fastest);
// the geometry image has no buffer, it only maps an index to its point.
template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
struct ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::CropGrid
{
  RegionType                          Full; // the input images' grid
  RegionType                          Crop;
  typename RegionType::SizeType       Size;
  SizeValueType                       Strides[3];
  SizeValueType                       Dims[3];
  typename GeometryImageType::Pointer Geometry;

  IndexType
  IndexOf(SizeValueType v) const
  {
    IndexType idx;
    idx[0] = static_cast<IndexValueType>(v % Size[0]);
    idx[1] = static_cast<IndexValueType>((v / Size[0]) % Size[1]);
    idx[2] = static_cast<IndexValueType>(v / (Size[0] * Size[1]));
    return idx;
  }

  typename GeometryImageType::PointType
  PointOf(SizeValueType v) const
  {
    typename GeometryImageType::PointType p;
    Geometry->TransformIndexToPhysicalPoint(this->IndexOf(v), p);
    return p;
  }

  // Crop offset v in the full input buffers.
  SizeValueType
  FullOffsetOf(SizeValueType v) const
  {
    const auto idx = this->IndexOf(v);
    const auto cropStart = Crop.GetIndex();
    const auto fullStart = Full.GetIndex();
    const auto fullSize = Full.GetSize();
    return static_cast<SizeValueType>(cropStart[0] - fullStart[0] + idx[0]) +
           fullSize[0] * (static_cast<SizeValueType>(cropStart[1] - fullStart[1] + idx[1]) +
                          fullSize[1] * static_cast<SizeValueType>(cropStart[2] - fullStart[2] + idx[2]));
  }

  // Full-buffer offset f in the crop (f must lie in the crop).
  SizeValueType
  CropOffsetOf(SizeValueType f) const
  {
    const auto          fs = Full.GetSize();
    const SizeValueType x = f % fs[0] + Full.GetIndex()[0] - Crop.GetIndex()[0];
    const SizeValueType y = (f / fs[0]) % fs[1] + Full.GetIndex()[1] - Crop.GetIndex()[1];
    const SizeValueType z = f / (fs[0] * fs[1]) + Full.GetIndex()[2] - Crop.GetIndex()[2];
    return x + Strides[1] * y + Strides[2] * z;
  }
};

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
struct ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::Components
{
  uint32_t              Count{ 0 }; // components labelled, kept or not
  std::vector<uint32_t> OfVoxel;    // per dilated voxel: its component
  std::vector<uint32_t> OfCenter;   // per centerline voxel: its component
  std::vector<uint8_t>  IsCenter;   // per dilated voxel: a centerline voxel
};

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
struct ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::Regions
{
  uint32_t              Count{ 0 };
  std::vector<uint32_t> Of; // per dilated voxel: its region, 0 when unreached
};

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
struct ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::RegionStatistics
{
  double        center[3]{ 0, 0, 0 };
  double        all[3]{ 0, 0, 0 };
  double        centerCount{ 0 };
  double        allCount{ 0 };
  double        radiusSum{ 0 };
  double        radiusWeight{ 0 };
  double        confidenceSum{ 0 };
  double        maxCenterAccumulation{ 0 };
  double        maxAccumulation{ 0 };
  uint32_t      level{ 0 };
  uint32_t      component{ 0 };
  SizeValueType first{ 0 }; // raster position of its first voxel
};

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
struct ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::RegionVertices
{
  std::vector<GraphType::VertexIdType> OfRegion;  // per region: its vertex
  std::vector<bool>                    HasRadius; // per vertex: its region holds a voted voxel
};

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::GenerateData()
{
  const ConfidenceImageType *   confidence = this->GetConfidenceImage();
  const AccumulationImageType * accumulation = this->GetAccumulationImage();
  const RadiusImageType *       radius = this->GetRadiusImage();
  GraphType *                   graph = this->GetOutput();
  graph->Initialize();
  this->CheckSameGrid(confidence, accumulation, radius);

  m_NumberOfCenterlineVoxels = 0;
  const CenterlineVoxels centerline = this->FindCenterlineVoxels(confidence, accumulation);
  m_NumberOfCenterlineVoxels = centerline.Offsets.size();
  this->UpdateProgress(0.1f);

  const double                     dilation = this->GetEffectiveDilationDistance();
  const CropGrid                   grid = Self::MakeCropGrid(centerline, confidence, dilation);
  const std::vector<SizeValueType> centerVoxels = Self::ToCropOffsets(centerline.Offsets, grid);
  std::vector<SizeValueType>       domain =
    Self::DilateCenterlineVoxels(centerVoxels, grid, confidence->GetSpacing(), dilation);
  this->UpdateProgress(0.25f);

  Components                  components = this->LabelComponents(domain, centerVoxels, grid);
  const std::vector<uint32_t> ranked = this->RankComponents(components);
  m_NumberOfComponents = ranked.size();
  m_NumberOfDroppedComponents = components.Count - ranked.size();
  const std::vector<uint32_t> kept = this->DropUnrankedComponents(ranked, domain, components);
  const std::vector<SizeValueType> seed =
    this->FindStartVoxels(centerVoxels, domain, components, kept, ranked.size(), grid, accumulation, radius);

  const std::vector<uint32_t> levelOf = Self::GeodesicLevels(
    Self::GeodesicDistance(domain, seed, grid, confidence->GetSpacing()), this->GetEffectiveGeodesicInterval());
  this->UpdateProgress(0.55f);
  const Regions regions = Self::SplitLevelsIntoRegions(domain, levelOf, grid);
  this->UpdateProgress(0.75f);

  const std::vector<RegionStatistics> stats =
    Self::MeasureRegions(domain, components, kept, levelOf, regions, grid, confidence, accumulation, radius);
  const RegionVertices vertices = Self::AddRegionVertices(stats, graph);
  Self::AddRegionEdges(domain, regions, stats, vertices.OfRegion, grid, graph);
  Self::PropagateRadius(vertices.HasRadius, graph);
  this->UpdateProgress(1.0f);
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::CheckSameGrid(
  const ConfidenceImageType *   confidence,
  const AccumulationImageType * accumulation,
  const RadiusImageType *       radius) const
{
  const RegionType region = confidence->GetLargestPossibleRegion();
  if (accumulation->GetLargestPossibleRegion() != region || radius->GetLargestPossibleRegion() != region)
  {
    itkExceptionMacro("The confidence, accumulation and radius images must share one grid: sizes "
                      << region.GetSize() << ", " << accumulation->GetLargestPossibleRegion().GetSize() << ", "
                      << radius->GetLargestPossibleRegion().GetSize());
  }
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
bool
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::IsCenterlineVoxel(
  double confidence,
  double accumulation) const
{
  return confidence > 0.0 && confidence >= m_ConfidenceThreshold && accumulation >= m_MinimumAccumulation;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::FindCenterlineVoxels(
  const ConfidenceImageType *   confidence,
  const AccumulationImageType * accumulation) const -> CenterlineVoxels
{
  CenterlineVoxels centerline = this->GetRayMaxima() != nullptr
                                  ? this->FindVotedCenterlineVoxels(confidence, accumulation)
                                  : this->ScanCenterlineVoxels(confidence, accumulation);
  if (centerline.Offsets.empty())
  {
    itkExceptionMacro("No centerline voxel: no voxel has confidence >= "
                      << m_ConfidenceThreshold << " and accumulation >= " << m_MinimumAccumulation
                      << " (largest confidence: " << centerline.LargestConfidence << ")");
  }
  return centerline;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::FindVotedCenterlineVoxels(
  const ConfidenceImageType *   confidence,
  const AccumulationImageType * accumulation) const -> CenterlineVoxels
{
  // Only the rays' maxima can hold a vote: their voxels, sorted and made
  // unique, are the raster-order scan restricted to where the confidence
  // can be nonzero (serial: about one voxel per ray).
  const RegionType region = confidence->GetLargestPossibleRegion();
  CenterlineVoxels out;
  out.Lower.Fill(NumericTraits<IndexValueType>::max());
  out.Upper.Fill(NumericTraits<IndexValueType>::NonpositiveMin());
  const auto &               maxima = this->GetRayMaxima()->Get();
  const SizeValueType        pixels = region.GetNumberOfPixels();
  std::vector<SizeValueType> voted;
  voted.reserve(maxima.size());
  for (const RayMaximum & m : maxima)
  {
    if (m.Offset >= 0)
    {
      if (static_cast<SizeValueType>(m.Offset) >= pixels)
      {
        itkExceptionMacro("A ray maximum lies at offset " << m.Offset << ", outside the confidence image of "
                                                          << pixels << " voxels: give the maxima of the rays "
                                                          << "that voted for this confidence image");
      }
      voted.push_back(static_cast<SizeValueType>(m.Offset));
    }
  }
  std::sort(voted.begin(), voted.end());
  voted.erase(std::unique(voted.begin(), voted.end()), voted.end());
  const auto * cbuf = confidence->GetBufferPointer();
  const auto * abuf = accumulation->GetBufferPointer();
  const auto   fullSize = region.GetSize();
  for (const SizeValueType v : voted)
  {
    const double c = cbuf[v];
    if (!(c > 0.0))
    {
      continue;
    }
    out.LargestConfidence = std::max(out.LargestConfidence, c);
    if (this->IsCenterlineVoxel(c, abuf[v]))
    {
      out.Offsets.push_back(v);
      const IndexValueType idx[3] = { static_cast<IndexValueType>(v % fullSize[0]),
                                      static_cast<IndexValueType>((v / fullSize[0]) % fullSize[1]),
                                      static_cast<IndexValueType>(v / (fullSize[0] * fullSize[1])) };
      for (unsigned int k = 0; k < ImageDimension; ++k)
      {
        out.Lower[k] = std::min(out.Lower[k], idx[k] + region.GetIndex()[k]);
        out.Upper[k] = std::max(out.Upper[k], idx[k] + region.GetIndex()[k]);
      }
    }
  }
  return out;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::ScanCenterlineVoxels(
  const ConfidenceImageType *   confidence,
  const AccumulationImageType * accumulation) const -> CenterlineVoxels
{
  // Parallel over z slabs; each keeps its own bounding box, count, largest
  // confidence and the in-slab offsets (x fastest) of its centerline voxels.
  // Merged in slab order: the list is in raster order, as a serial scan.
  const RegionType    region = confidence->GetLargestPossibleRegion();
  const auto          fullSize = region.GetSize();
  const SizeValueType slice = fullSize[0] * fullSize[1];
  const SizeValueType slabs = fullSize[2];
  struct Slab
  {
    IndexType                  lo;
    IndexType                  hi;
    double                     largest{ 0.0 };
    std::vector<SizeValueType> offsets;
  };
  std::vector<Slab>   slab(slabs);
  const auto *        cbuf = confidence->GetBufferPointer();
  const auto *        abuf = accumulation->GetBufferPointer();
  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  threader->ParallelizeArray(
    0,
    slabs,
    [&](SizeValueType z) {
      Slab & out = slab[z];
      out.lo.Fill(NumericTraits<IndexValueType>::max());
      out.hi.Fill(NumericTraits<IndexValueType>::NonpositiveMin());
      const SizeValueType base = z * slice;
      for (SizeValueType v = base; v < base + slice; ++v)
      {
        const double c = cbuf[v];
        if (!(c > 0.0)) // most voxels: no vote, and not a centerline voxel
        {
          continue;
        }
        out.largest = std::max(out.largest, c);
        if (this->IsCenterlineVoxel(c, abuf[v]))
        {
          out.offsets.push_back(v);
          const IndexValueType x = static_cast<IndexValueType>((v - base) % fullSize[0]);
          const IndexValueType y = static_cast<IndexValueType>((v - base) / fullSize[0]);
          const IndexValueType zz = static_cast<IndexValueType>(z);
          const IndexValueType idx[3] = { x, y, zz };
          for (unsigned int k = 0; k < ImageDimension; ++k)
          {
            out.lo[k] = std::min(out.lo[k], idx[k] + region.GetIndex()[k]);
            out.hi[k] = std::max(out.hi[k], idx[k] + region.GetIndex()[k]);
          }
        }
      }
    },
    nullptr);
  CenterlineVoxels out;
  out.Lower.Fill(NumericTraits<IndexValueType>::max());
  out.Upper.Fill(NumericTraits<IndexValueType>::NonpositiveMin());
  for (const Slab & sl : slab)
  {
    out.LargestConfidence = std::max(out.LargestConfidence, sl.largest);
    out.Offsets.insert(out.Offsets.end(), sl.offsets.begin(), sl.offsets.end());
    if (!sl.offsets.empty())
    {
      for (unsigned int k = 0; k < ImageDimension; ++k)
      {
        out.Lower[k] = std::min(out.Lower[k], sl.lo[k]);
        out.Upper[k] = std::max(out.Upper[k], sl.hi[k]);
      }
    }
  }
  return out;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::MakeCropGrid(
  const CenterlineVoxels &    centerline,
  const ConfidenceImageType * confidence,
  double                      dilation) -> CropGrid
{
  const RegionType region = confidence->GetLargestPossibleRegion();
  const auto       spacing = confidence->GetSpacing();
  CropGrid         grid;
  grid.Full = region;
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    const auto margin = static_cast<IndexValueType>(std::ceil(dilation / spacing[k])) + 1;
    const auto first = std::max(centerline.Lower[k] - margin, region.GetIndex()[k]);
    const auto last = std::min(centerline.Upper[k] + margin,
                               region.GetIndex()[k] + static_cast<IndexValueType>(region.GetSize()[k]) - 1);
    grid.Crop.SetIndex(k, first);
    grid.Crop.SetSize(k, static_cast<SizeValueType>(last - first + 1));
  }
  typename ConfidenceImageType::PointType cropOrigin;
  confidence->TransformIndexToPhysicalPoint(grid.Crop.GetIndex(), cropOrigin);
  grid.Geometry = GeometryImageType::New();
  grid.Geometry->SetRegions(grid.Crop.GetSize());
  grid.Geometry->SetSpacing(spacing);
  grid.Geometry->SetOrigin(cropOrigin);
  grid.Geometry->SetDirection(confidence->GetDirection());
  grid.Size = grid.Crop.GetSize();
  grid.Strides[0] = 1;
  grid.Strides[1] = grid.Size[0];
  grid.Strides[2] = grid.Size[0] * grid.Size[1];
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    grid.Dims[k] = grid.Size[k];
  }
  return grid;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
std::vector<SizeValueType>
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::ToCropOffsets(
  const std::vector<SizeValueType> & fullOffsets,
  const CropGrid &                   grid)
{
  std::vector<SizeValueType> cropOffsets; // raster order, as the full offsets
  cropOffsets.reserve(fullOffsets.size());
  for (const SizeValueType f : fullOffsets)
  {
    cropOffsets.push_back(grid.CropOffsetOf(f));
  }
  return cropOffsets;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
std::vector<SizeValueType>
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::DilateCenterlineVoxels(
  const std::vector<SizeValueType> & centerVoxels,
  const CropGrid &                   grid,
  const SpacingType &                spacing,
  double                             dilation)
{
  // Dilation by a ball of the dilation distance in physical space: the
  // flat structuring element of the voxel offsets o with |spacing * o| < d
  // (a true ball for anisotropic spacing too; strictly closer: including the
  // voxels at exactly 2 steps merged more spurious branches on the real-data
  // cases, see Documentation/Performance.md), painted around each
  // centerline voxel. Hand-painted rather than BinaryDilateImageFilter: that
  // filter scans the whole crop with neighbourhood iterators (80 ms for the
  // 474 centerline voxels of the 1M-point tree in a 5.6M-voxel crop, more
  // than the accumulation), where painting costs centerline voxels x kernel,
  // into a sorted list rather than a mask of the crop.
  const auto &               cropSize = grid.Size;
  const SizeValueType *      strides = grid.Strides;
  std::vector<SizeValueType> domain; // crop offsets of the dilated set, raster order
  const std::vector<OffsetType> active = Self::GetDilationOffsets(spacing, dilation);
  // The balls' voxels are listed in batches; each batch is sorted, made
  // unique and merged into the domain, so the memory is the domain plus
  // one batch whatever the overlap of the balls.
  constexpr std::size_t      batchSize = std::size_t{ 1 } << 22;
  std::vector<SizeValueType> batch;
  std::vector<SizeValueType> merged;
  auto                       flush = [&]() {
    std::sort(batch.begin(), batch.end());
    batch.erase(std::unique(batch.begin(), batch.end()), batch.end());
    merged.clear();
    merged.reserve(domain.size() + batch.size());
    std::set_union(domain.begin(), domain.end(), batch.begin(), batch.end(), std::back_inserter(merged));
    domain.swap(merged);
    batch.clear();
  };
  batch.reserve(std::min(batchSize + active.size(), centerVoxels.size() * active.size()));
  for (const SizeValueType v : centerVoxels)
  {
    const auto idx = grid.IndexOf(v);
    for (const auto & o : active)
    {
      bool inside = true;
      for (unsigned int k = 0; k < ImageDimension; ++k)
      {
        const IndexValueType c = idx[k] + o[k];
        inside = inside && c >= 0 && c < static_cast<IndexValueType>(cropSize[k]);
      }
      if (inside)
      {
        batch.push_back(v + o[0] + static_cast<OffsetValueType>(strides[1]) * o[1] +
                        static_cast<OffsetValueType>(strides[2]) * o[2]);
      }
    }
    if (batch.size() >= batchSize)
    {
      flush();
    }
  }
  flush();
  return domain;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::LabelComponents(
  const std::vector<SizeValueType> & domain,
  const std::vector<SizeValueType> & centerVoxels,
  const CropGrid &                   grid) const -> Components
{
  // Face-connected, as fast marching propagates through faces. The centre
  // of a ball is in it, so every centerline voxel is in the domain.
  Components components;
  components.Count = TubeVoteDetail::SparseFaceComponents(
    domain, grid.Dims, [](std::size_t) { return true; }, components.OfVoxel);
  components.OfCenter.assign(centerVoxels.size(), 0);
  components.IsCenter.assign(domain.size(), 0);
  for (std::size_t j = 0; j < centerVoxels.size(); ++j)
  {
    const auto it = std::lower_bound(domain.begin(), domain.end(), centerVoxels[j]);
    if (it == domain.end() || *it != centerVoxels[j])
    {
      itkExceptionMacro("Internal error: a centerline voxel is missing from its dilation");
    }
    components.OfCenter[j] = components.OfVoxel[static_cast<std::size_t>(it - domain.begin())];
    components.IsCenter[static_cast<std::size_t>(it - domain.begin())] = 1;
  }
  return components;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
std::vector<uint32_t>
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::RankComponents(
  const Components & components) const
{
  std::vector<SizeValueType> centerCount(components.Count + 1, 0);
  for (const uint32_t c : components.OfCenter)
  {
    ++centerCount[c];
  }
  std::vector<uint32_t> ranked;
  for (uint32_t c = 1; c <= components.Count; ++c)
  {
    if (centerCount[c] >= std::max<SizeValueType>(1, m_MinimumComponentSize))
    {
      ranked.push_back(c);
    }
  }
  std::stable_sort(ranked.begin(), ranked.end(), [&centerCount](uint32_t a, uint32_t b) {
    return centerCount[a] > centerCount[b];
  });
  if (m_MaximumNumberOfComponents > 0 && ranked.size() > m_MaximumNumberOfComponents)
  {
    ranked.resize(m_MaximumNumberOfComponents);
  }
  return ranked;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
std::vector<uint32_t>
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::DropUnrankedComponents(
  const std::vector<uint32_t> & ranked,
  std::vector<SizeValueType> &  domain,
  Components &                  components) const
{
  if (ranked.empty())
  {
    itkExceptionMacro("No component of the centerline set has at least " << m_MinimumComponentSize
                                                                          << " centerline voxels");
  }
  // kept[c]: rank + 1 of component c, 0 when dropped.
  std::vector<uint32_t> kept(components.Count + 1, 0);
  for (std::size_t i = 0; i < ranked.size(); ++i)
  {
    kept[ranked[i]] = static_cast<uint32_t>(i + 1);
  }
  // The per-voxel lists stay aligned with the domain; OfCenter keeps every
  // centerline voxel (kept says which count).
  std::size_t out = 0;
  for (std::size_t i = 0; i < domain.size(); ++i)
  {
    if (kept[components.OfVoxel[i]] != 0)
    {
      domain[out] = domain[i];
      components.OfVoxel[out] = components.OfVoxel[i];
      components.IsCenter[out] = components.IsCenter[i];
      ++out;
    }
  }
  domain.resize(out);
  components.OfVoxel.resize(out);
  components.IsCenter.resize(out);
  return kept;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
std::vector<SizeValueType>
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::FindStartVoxels(
  const std::vector<SizeValueType> & centerVoxels,
  const std::vector<SizeValueType> & domain,
  const Components &                 components,
  const std::vector<uint32_t> &      kept,
  std::size_t                        numberOfKept,
  const CropGrid &                   grid,
  const AccumulationImageType *      accumulation,
  const RadiusImageType *            radius) const
{
  // seed[k]: the start voxel of the kept component of rank k - 1.
  const auto *               accBuffer = accumulation->GetBufferPointer();
  const auto *               radBuffer = radius->GetBufferPointer();
  std::vector<SizeValueType> seed(numberOfKept + 1, std::numeric_limits<SizeValueType>::max());
  std::vector<double>        seedScore(numberOfKept + 1, -1.0);
  for (std::size_t j = 0; j < centerVoxels.size(); ++j)
  {
    const uint32_t k = kept[components.OfCenter[j]];
    if (k == 0)
    {
      continue;
    }
    const SizeValueType v = centerVoxels[j];
    const SizeValueType f = grid.FullOffsetOf(v);
    const double score = m_StartRule == StartRuleEnum::MaximumRadius ? static_cast<double>(radBuffer[f])
                                                                     : static_cast<double>(accBuffer[f]);
    if (score > seedScore[k])
    {
      seedScore[k] = score;
      seed[k] = v;
    }
  }
  if (m_HasStartPoint)
  {
    double      best = std::numeric_limits<double>::infinity();
    std::size_t bestIndex = 0;
    for (std::size_t i = 0; i < domain.size(); ++i)
    {
      const double d = grid.PointOf(domain[i]).EuclideanDistanceTo(m_StartPoint);
      if (d < best)
      {
        best = d;
        bestIndex = i;
      }
    }
    seed[kept[components.OfVoxel[bestIndex]]] = domain[bestIndex];
  }
  return seed;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
std::vector<float>
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::GeodesicDistance(
  const std::vector<SizeValueType> & domain,
  const std::vector<SizeValueType> & seed,
  const CropGrid &                   grid,
  const SpacingType &                spacing)
{
  // Fast marching at speed 1 on the set, as FastMarchingImageFilter with a
  // speed of 1 there and 0 elsewhere, but over the set's list rather than
  // dense images of the crop (itkSparseFastMarching.h says why).
  std::vector<float>       arrival;
  std::vector<std::size_t> seedPositions;
  for (std::size_t k = 1; k < seed.size(); ++k)
  {
    seedPositions.push_back(
      static_cast<std::size_t>(std::lower_bound(domain.begin(), domain.end(), seed[k]) - domain.begin()));
  }
  const double spacingArray[3] = { spacing[0], spacing[1], spacing[2] };
  TubeVoteDetail::SparseFastMarching(domain, grid.Dims, spacingArray, seedPositions, arrival);
  return arrival;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
std::vector<uint32_t>
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::GeodesicLevels(
  const std::vector<float> & arrival,
  double                     interval)
{
  const float           unreached = TubeVoteDetail::SparseFastMarchingUnreached();
  std::vector<uint32_t> levelOf(arrival.size(), 0); // interval + 1, 0: unreached
  for (std::size_t i = 0; i < arrival.size(); ++i)
  {
    const float ti = arrival[i];
    levelOf[i] = ti < unreached ? static_cast<uint32_t>(std::floor(ti / interval)) + 1 : 0;
  }
  return levelOf;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::SplitLevelsIntoRegions(
  const std::vector<SizeValueType> & domain,
  const std::vector<uint32_t> &      levelOf,
  const CropGrid &                   grid) -> Regions
{
  // The arrival time of face neighbours differs by at most their spacing
  // (the front reaches a voxel at most one step after its neighbour), and
  // the interval is at least the largest spacing (VerifyPreconditions), so
  // two face-adjacent voxels lie in the same or in consecutive intervals.
  // The regions of even intervals therefore never touch each other, nor do
  // those of odd ones: the face-connected components of the even and of the
  // odd intervals (SparseFaceComponents) are the regions of equal interval.
  // Labels of the even intervals first, then of the odd ones.
  Regions  regions;
  uint32_t parityCount[2] = { 0, 0 };
  regions.Of.assign(domain.size(), 0);
  for (unsigned int parity = 0; parity < 2; ++parity)
  {
    std::vector<uint32_t> labels;
    parityCount[parity] = TubeVoteDetail::SparseFaceComponents(
      domain, grid.Dims, [&](std::size_t i) { return levelOf[i] > 0 && levelOf[i] % 2 == parity; }, labels);
    for (std::size_t i = 0; i < domain.size(); ++i)
    {
      if (labels[i] > 0)
      {
        regions.Of[i] = labels[i] + (parity == 1 ? parityCount[0] : 0);
      }
    }
  }
  regions.Count = parityCount[0] + parityCount[1];
  return regions;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::MeasureRegions(
  const std::vector<SizeValueType> & domain,
  const Components &                 components,
  const std::vector<uint32_t> &      kept,
  const std::vector<uint32_t> &      levelOf,
  const Regions &                    regions,
  const CropGrid &                   grid,
  const ConfidenceImageType *        confidence,
  const AccumulationImageType *      accumulation,
  const RadiusImageType *            radius) -> std::vector<RegionStatistics>
{
  const auto *                  confBuffer = confidence->GetBufferPointer();
  const auto *                  accBuffer = accumulation->GetBufferPointer();
  const auto *                  radBuffer = radius->GetBufferPointer();
  std::vector<RegionStatistics> stats(regions.Count + 1);
  for (std::size_t i = 0; i < domain.size(); ++i)
  {
    const uint32_t r = regions.Of[i];
    if (r == 0)
    {
      continue;
    }
    const SizeValueType                         v = domain[i];
    RegionStatistics &                          s = stats[r];
    const typename GeometryImageType::PointType p = grid.PointOf(v);
    const SizeValueType                         f = grid.FullOffsetOf(v);
    const double                                a = accBuffer[f];
    if (s.allCount == 0)
    {
      s.first = v;
    }
    s.level = levelOf[i];
    s.component = kept[components.OfVoxel[i]];
    for (unsigned int k = 0; k < 3; ++k)
    {
      s.all[k] += p[k];
    }
    s.allCount += 1.0;
    s.maxAccumulation = std::max(s.maxAccumulation, a);
    if (components.IsCenter[i])
    {
      const double c = confBuffer[f];
      const double rr = radBuffer[f];
      for (unsigned int k = 0; k < 3; ++k)
      {
        s.center[k] += p[k];
      }
      s.centerCount += 1.0;
      s.confidenceSum += c;
      s.maxCenterAccumulation = std::max(s.maxCenterAccumulation, a);
      if (rr > 0.0)
      {
        s.radiusSum += c * a * rr;
        s.radiusWeight += c * a;
      }
    }
  }
  return stats;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
auto
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::AddRegionVertices(
  const std::vector<RegionStatistics> & stats,
  GraphType *                           graph) -> RegionVertices
{
  // Vertex order: by component, then geodesic level, then the raster
  // position of the region's first voxel.
  const auto            numberOfRegions = static_cast<uint32_t>(stats.size() - 1);
  std::vector<uint32_t> order;
  for (uint32_t r = 1; r <= numberOfRegions; ++r)
  {
    if (stats[r].allCount > 0)
    {
      order.push_back(r);
    }
  }
  std::sort(order.begin(), order.end(), [&stats](uint32_t a, uint32_t b) {
    if (stats[a].component != stats[b].component)
    {
      return stats[a].component < stats[b].component;
    }
    if (stats[a].level != stats[b].level)
    {
      return stats[a].level < stats[b].level;
    }
    return stats[a].first < stats[b].first;
  });
  RegionVertices vertices;
  vertices.OfRegion.assign(numberOfRegions + 1, 0);
  for (const uint32_t r : order)
  {
    const RegionStatistics & s = stats[r];
    GraphType::Vertex        vertex;
    const bool               centred = s.centerCount > 0;
    for (unsigned int k = 0; k < 3; ++k)
    {
      vertex.Position[k] = centred ? s.center[k] / s.centerCount : s.all[k] / s.allCount;
    }
    vertex.Radius = s.radiusWeight > 0 ? s.radiusSum / s.radiusWeight : 0.0;
    vertex.Accumulation = centred ? s.maxCenterAccumulation : s.maxAccumulation;
    vertex.Confidence = centred ? s.confidenceSum / s.centerCount : 0.0;
    vertices.OfRegion[r] = graph->AddVertex(vertex);
    vertices.HasRadius.push_back(s.radiusWeight > 0);
  }
  return vertices;
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::AddRegionEdges(
  const std::vector<SizeValueType> &           domain,
  const Regions &                              regions,
  const std::vector<RegionStatistics> &        stats,
  const std::vector<GraphType::VertexIdType> & vertexOf,
  const CropGrid &                             grid,
  GraphType *                                  graph)
{
  // The forward face neighbour of domain[i] along axis k is found by a
  // binary search in the (sorted) domain.
  std::unordered_set<uint64_t> pairs;
  for (std::size_t i = 0; i < domain.size(); ++i)
  {
    const uint32_t a = regions.Of[i];
    if (a == 0)
    {
      continue;
    }
    const SizeValueType v = domain[i];
    const auto          idx = grid.IndexOf(v);
    for (unsigned int k = 0; k < 3; ++k)
    {
      if (static_cast<SizeValueType>(idx[k]) + 1 >= grid.Size[k])
      {
        continue;
      }
      const auto it = std::lower_bound(domain.begin() + static_cast<std::ptrdiff_t>(i) + 1, domain.end(),
                                       v + grid.Strides[k]);
      if (it == domain.end() || *it != v + grid.Strides[k])
      {
        continue;
      }
      const uint32_t b = regions.Of[static_cast<std::size_t>(it - domain.begin())];
      if (b == 0 || b == a)
      {
        continue;
      }
      const auto la = static_cast<int64_t>(stats[a].level);
      const auto lb = static_cast<int64_t>(stats[b].level);
      if (std::abs(la - lb) == 1)
      {
        const uint64_t va = vertexOf[a];
        const uint64_t vb = vertexOf[b];
        pairs.insert((std::min(va, vb) << 32) | std::max(va, vb));
      }
    }
  }
  std::vector<uint64_t> sorted(pairs.begin(), pairs.end());
  std::sort(sorted.begin(), sorted.end());
  for (const uint64_t key : sorted)
  {
    graph->AddEdge(static_cast<GraphType::VertexIdType>(key >> 32),
                   static_cast<GraphType::VertexIdType>(key & 0xffffffffu));
  }
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::PropagateRadius(
  std::vector<bool> hasRadius,
  GraphType *       graph)
{
  // Breadth-first, in vertex order: deterministic.
  const auto adjacency = graph->GetAdjacency();
  bool       changed = true;
  while (changed)
  {
    changed = false;
    for (GraphType::VertexIdType i = 0; i < graph->GetNumberOfVertices(); ++i)
    {
      if (hasRadius[i])
      {
        continue;
      }
      for (const auto j : adjacency[i])
      {
        if (hasRadius[j])
        {
          auto vertex = graph->GetVertex(i);
          vertex.Radius = graph->GetVertex(j).Radius;
          graph->SetVertex(i, vertex);
          hasRadius[i] = true;
          changed = true;
          break;
        }
      }
    }
  }
}

template <typename TConfidenceImage, typename TAccumulationImage, typename TRadiusImage>
void
ConfidenceToCenterlineGraphFilter<TConfidenceImage, TAccumulationImage, TRadiusImage>::PrintSelf(std::ostream & os,
                                                                                                 Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "ConfidenceThreshold: " << m_ConfidenceThreshold << std::endl;
  os << indent << "MinimumAccumulation: " << m_MinimumAccumulation << std::endl;
  os << indent << "DilationDistance: " << m_DilationDistance << " mm (effective "
     << this->GetEffectiveDilationDistance() << " mm)" << std::endl;
  os << indent << "GeodesicInterval: " << m_GeodesicInterval << " mm (effective "
     << this->GetEffectiveGeodesicInterval() << " mm)" << std::endl;
  os << indent << "RayMaxima: "
     << (this->GetRayMaxima() != nullptr ? std::to_string(this->GetRayMaxima()->Get().size()) + " rays"
                                         : std::string("(none: the whole confidence image is scanned)"))
     << std::endl;
  os << indent << "StartRule: " << static_cast<int>(m_StartRule) << std::endl;
  os << indent << "MaximumNumberOfComponents: " << m_MaximumNumberOfComponents << std::endl;
  os << indent << "MinimumComponentSize: " << m_MinimumComponentSize << std::endl;
  os << indent << "StartPoint: " << (m_HasStartPoint ? "" : "(none) ") << m_StartPoint << std::endl;
  os << indent << "NumberOfCenterlineVoxels: " << m_NumberOfCenterlineVoxels << std::endl;
  os << indent << "NumberOfComponents: " << m_NumberOfComponents << std::endl;
  os << indent << "NumberOfDroppedComponents: " << m_NumberOfDroppedComponents << std::endl;
}
} // namespace itk

#endif
