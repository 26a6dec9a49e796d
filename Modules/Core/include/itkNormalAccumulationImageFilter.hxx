/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkNormalAccumulationImageFilter_hxx
#define itkNormalAccumulationImageFilter_hxx

#include "itkDigitalRayTraversal.h"
#include "itkLazyZeroImageContainer.h"
#include "itkMultiThreaderBase.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace itk
{
template <typename TInputPointSet, typename TOutputImage>
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::NormalAccumulationImageFilter()
{
  m_Direction.SetIdentity();
  this->SetNumberOfRequiredInputs(1);
}

template <typename TInputPointSet, typename TOutputImage>
void
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::SetInput(const InputPointSetType * points)
{
  this->ProcessObject::SetNthInput(0, const_cast<InputPointSetType *>(points));
}

template <typename TInputPointSet, typename TOutputImage>
auto
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::GetInput() const -> const InputPointSetType *
{
  return itkDynamicCastInDebugMode<const InputPointSetType *>(this->ProcessObject::GetInput(0));
}

template <typename TInputPointSet, typename TOutputImage>
double
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::GetEffectiveAccumulationDistance() const
{
  return m_AccumulationDistance > 0.0 ? m_AccumulationDistance : 1.2 * m_MaximumRadius;
}

template <typename TInputPointSet, typename TOutputImage>
void
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::SetOutputParametersFromImage(
  const ImageBase<ImageDimension> * image)
{
  this->SetSpacing(image->GetSpacing());
  this->SetOrigin(image->GetOrigin());
  this->SetDirection(image->GetDirection());
  this->SetSize(image->GetLargestPossibleRegion().GetSize());
}

template <typename TInputPointSet, typename TOutputImage>
void
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::VerifyPreconditions() ITKv5_CONST
{
  Superclass::VerifyPreconditions();
  const double d = this->GetEffectiveAccumulationDistance();
  if (!std::isfinite(m_MaximumRadius) || m_MaximumRadius < 0.0 || !std::isfinite(m_AccumulationDistance) ||
      m_AccumulationDistance < 0.0 || !(d > 0.0))
  {
    itkExceptionMacro("The accumulation distance must be positive and finite: MaximumRadius = "
                      << m_MaximumRadius << " mm, AccumulationDistance = " << m_AccumulationDistance << " mm");
  }
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    if (!(m_Spacing[k] > 0.0) || !std::isfinite(m_Spacing[k]))
    {
      itkExceptionMacro("The grid spacing must be positive and finite, got " << m_Spacing);
    }
  }
  if (!(m_MaximumNumberOfBytes > 0.0))
  {
    itkExceptionMacro("MaximumNumberOfBytes must be positive, got " << m_MaximumNumberOfBytes);
  }
  if (std::abs(vnl_determinant(m_Direction.GetVnlMatrix())) < 1e-6)
  {
    itkExceptionMacro("The grid direction matrix is singular: " << m_Direction);
  }
}

template <typename TInputPointSet, typename TOutputImage>
void
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::GenerateOutputInformation()
{
  OutputImageType * output = this->GetOutput();
  SizeType          size = m_Size;
  PointType         origin = m_Origin;
  bool              derive = false;
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    derive = derive || size[k] == 0;
  }

  double voxels = 1.0;
  if (derive)
  {
    // The grid depends on the points: bring them up to date now.
    auto * input = const_cast<InputPointSetType *>(this->GetInput());
    input->Update();
    NormalRayGeometry<ImageDimension>::VerifyOrientedPoints(input, this->GetNameOfClass());

    const auto   inverse = m_Direction.GetInverse();
    double       lo[ImageDimension];
    double       hi[ImageDimension];
    const auto * coords = input->GetPoints();
    for (unsigned int k = 0; k < ImageDimension; ++k)
    {
      lo[k] = std::numeric_limits<double>::infinity();
      hi[k] = -std::numeric_limits<double>::infinity();
    }
    for (auto it = coords->Begin(); it != coords->End(); ++it)
    {
      const auto & p = it.Value();
      for (unsigned int r = 0; r < ImageDimension; ++r)
      {
        double u = 0.0;
        for (unsigned int c = 0; c < ImageDimension; ++c)
        {
          u += inverse[r][c] * static_cast<double>(p[c]);
        }
        lo[r] = std::min(lo[r], u);
        hi[r] = std::max(hi[r], u);
      }
    }
    double maxSpacing = 0.0;
    for (unsigned int k = 0; k < ImageDimension; ++k)
    {
      maxSpacing = std::max(maxSpacing, m_Spacing[k]);
    }
    const double margin = this->GetEffectiveAccumulationDistance() + maxSpacing;
    double       corner[ImageDimension];
    for (unsigned int k = 0; k < ImageDimension; ++k)
    {
      corner[k] = lo[k] - margin;
      const double n = std::ceil((hi[k] - lo[k] + 2.0 * margin) / m_Spacing[k]) + 1.0;
      voxels *= n;
      size[k] = n < 1e15 ? static_cast<SizeValueType>(n) : 0;
    }
    for (unsigned int r = 0; r < ImageDimension; ++r)
    {
      double s = 0.0;
      for (unsigned int c = 0; c < ImageDimension; ++c)
      {
        s += m_Direction[r][c] * corner[c];
      }
      origin[r] = s;
    }
  }
  else
  {
    for (unsigned int k = 0; k < ImageDimension; ++k)
    {
      voxels *= static_cast<double>(size[k]);
    }
  }

  const double bytes = voxels * sizeof(OutputPixelType);
  if (!(bytes <= m_MaximumNumberOfBytes))
  {
    std::ostringstream grid;
    for (unsigned int k = 0; k < ImageDimension; ++k)
    {
      grid << (k ? " x " : "") << size[k];
    }
    itkExceptionMacro("The accumulation grid (" << grid.str() << " voxels at spacing " << m_Spacing << ") needs "
                                                 << bytes << " bytes, over the memory budget of "
                                                 << m_MaximumNumberOfBytes
                                                 << " bytes: use a coarser grid or a smaller radius");
  }

  RegionType region;
  region.SetSize(size);
  output->SetLargestPossibleRegion(region);
  output->SetSpacing(m_Spacing);
  output->SetOrigin(origin);
  output->SetDirection(m_Direction);
}

template <typename TInputPointSet, typename TOutputImage>
void
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::GenerateData()
{
  const InputPointSetType * input = this->GetInput();
  m_NumberOfSkippedPoints = NormalRayGeometry<ImageDimension>::VerifyOrientedPoints(input, this->GetNameOfClass());

  OutputImageType * output = this->GetOutput();
  output->SetBufferedRegion(output->GetLargestPossibleRegion());
  // Zero pages, faulted lazily by the ray walkers. Huge pages (2 MB, fewer
  // faults) when the rays can cross a good part of the grid; small ones
  // (4 KB) when they cross under 1/8 of it, as on a fine grid over a large
  // sparse object (the hemibrain neuron at 10 units: 8e9 voxels, of which
  // the rays cross about 1e8), where every huge page the shell touches
  // would be resident in full.
  double minimumSpacing = NumericTraits<double>::max();
  for (unsigned int k = 0; k < ImageDimension; ++k)
  {
    minimumSpacing = std::min(minimumSpacing, static_cast<double>(output->GetSpacing()[k]));
  }
  AllocateLazyZero(output,
                   MapsHugePages(static_cast<double>(input->GetNumberOfPoints()), m_Bidirectional,
                                 this->GetEffectiveAccumulationDistance(), minimumSpacing,
                                 static_cast<double>(output->GetLargestPossibleRegion().GetNumberOfPixels())));
  OutputPixelType * buffer = output->GetBufferPointer();

  const NormalRayGeometry<ImageDimension> geometry(output, this->GetEffectiveAccumulationDistance());
  const DigitalRayTraversal<ImageDimension> traversal(output->GetLargestPossibleRegion().GetSize());
  const auto *                              coords = input->GetPoints();
  const auto *                              normals = input->GetPointData();
  const SizeValueType                       n = coords->Size();

  MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());
  const bool          atomic = this->GetNumberOfWorkUnits() > 1;
  const SizeValueType chunkSize = 4096;
  const SizeValueType chunks = (n + chunkSize - 1) / chunkSize;
  std::vector<SizeValueType> visits(chunks, 0);
  const bool                 both = m_Bidirectional;

  threader->ParallelizeArray(
    0,
    chunks,
    [&](SizeValueType chunk) {
      if (this->GetAbortGenerateData())
      {
        return; // seen within one chunk of rays; thrown below
      }
      SizeValueType                                             count = 0;
      typename DigitalRayTraversal<ImageDimension>::ContinuousIndexType a;
      typename DigitalRayTraversal<ImageDimension>::ContinuousIndexType b;
      const SizeValueType                                       end = std::min(n, (chunk + 1) * chunkSize);
      for (SizeValueType i = chunk * chunkSize; i < end; ++i)
      {
        const auto & p = coords->ElementAt(i);
        auto         normal = normals->ElementAt(i);
        for (int side = 0; side < (both ? 2 : 1); ++side)
        {
          if (side == 1)
          {
            normal = -normal;
          }
          if (!geometry.GetRay(p, normal, a, b))
          {
            break;
          }
          if (atomic)
          {
            // Integer increments commute: the result does not depend on the
            // thread count or the order of the rays.
            count += traversal.Traverse(a, b, [buffer](OffsetValueType offset, double) {
              __atomic_fetch_add(buffer + offset, OutputPixelType{ 1 }, __ATOMIC_RELAXED);
            });
          }
          else
          {
            count += traversal.Traverse(a, b, [buffer](OffsetValueType offset, double) { ++buffer[offset]; });
          }
        }
      }
      visits[chunk] = count;
    },
    this);

  if (this->GetAbortGenerateData())
  {
    ProcessAborted e(__FILE__, __LINE__);
    e.SetDescription("accumulation aborted");
    throw e;
  }
  m_NumberOfVisits = 0;
  for (const auto v : visits)
  {
    m_NumberOfVisits += v;
  }
}

template <typename TInputPointSet, typename TOutputImage>
void
NormalAccumulationImageFilter<TInputPointSet, TOutputImage>::PrintSelf(std::ostream & os, Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "MaximumRadius: " << m_MaximumRadius << " mm" << std::endl;
  os << indent << "AccumulationDistance: " << m_AccumulationDistance << " mm (effective "
     << this->GetEffectiveAccumulationDistance() << " mm)" << std::endl;
  os << indent << "Spacing: " << m_Spacing << std::endl;
  os << indent << "Origin: " << m_Origin << std::endl;
  os << indent << "Direction: " << m_Direction << std::endl;
  os << indent << "Size: " << m_Size << std::endl;
  os << indent << "Bidirectional: " << (m_Bidirectional ? "On" : "Off") << std::endl;
  os << indent << "MaximumNumberOfBytes: " << m_MaximumNumberOfBytes << std::endl;
  os << indent << "NumberOfSkippedPoints: " << m_NumberOfSkippedPoints << std::endl;
  os << indent << "NumberOfVisits: " << m_NumberOfVisits << std::endl;
}
} // namespace itk

#endif
