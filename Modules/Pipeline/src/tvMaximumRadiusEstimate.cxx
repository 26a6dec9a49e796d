/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvMaximumRadiusEstimate.h"

#include "itkImageRegionConstIterator.h"
#include "itkMultiThreaderBase.h"
#include "itkSignedMaurerDistanceMapImageFilter.h"

#include <algorithm>
#include <cmath>
#include <mutex>

namespace tubevote
{
double
EstimateMaximumRadius(const itk::Image<uint8_t, 3> * mask)
{
  using FloatImage = itk::Image<float, 3>;
  const auto box = mask->GetBufferedRegion();
  auto       distance = itk::SignedMaurerDistanceMapImageFilter<itk::Image<uint8_t, 3>, FloatImage>::New();
  distance->SetInput(mask);
  distance->SetUseImageSpacing(true);
  distance->SetInsideIsPositive(true);
  distance->SetSquaredDistance(true); // one square root, of the maximum
  distance->Update();
  float      largestSquared = 0.0f;
  std::mutex merge;
  itk::MultiThreaderBase::New()->ParallelizeImageRegion<3>(
    box,
    [&](const itk::ImageRegion<3> & part) {
      float partLargest = 0.0f;
      for (itk::ImageRegionConstIterator<FloatImage> dit(distance->GetOutput(), part); !dit.IsAtEnd(); ++dit)
      {
        partLargest = std::max(partLargest, dit.Get());
      }
      std::lock_guard<std::mutex> lock(merge);
      largestSquared = std::max(largestSquared, partLargest);
    },
    nullptr);
  const double largest = std::sqrt(static_cast<double>(largestSquared));
  const auto & spacing = mask->GetSpacing();
  return 1.2 * (largest + std::max({ spacing[0], spacing[1], spacing[2] }));
}
} // namespace tubevote
