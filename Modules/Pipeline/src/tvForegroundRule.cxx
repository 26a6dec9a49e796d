/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvForegroundRule.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "tvUsageError.h"

#include <cmath>
#include <set>
#include <sstream>

namespace tubevote
{
ForegroundMaskImageType::Pointer
MakeForegroundMask(const VolumeImageType * volume, const ForegroundRule & rule, const std::string & name)
{
  auto box = ForegroundBoundingRegion(volume, rule);
  if (box.GetNumberOfPixels() == 0)
  {
    throw InputError(name, "the foreground is empty: no voxel matches the label or threshold");
  }
  box.PadByRadius(1);
  auto mask = ForegroundMaskImageType::New();
  mask->CopyInformation(volume);
  mask->SetRegions(box);
  mask->Allocate(true);
  // The padding outside the volume stays 0; inside, one parallel pass.
  auto inside = box;
  inside.Crop(volume->GetBufferedRegion());
  itk::MultiThreaderBase::New()->ParallelizeImageRegion<3>(
    inside,
    [&](const itk::ImageRegion<3> & part) {
      itk::ImageRegionConstIterator<VolumeImageType> vit(volume, part);
      itk::ImageRegionIterator<ForegroundMaskImageType> mit(mask, part);
      for (; !vit.IsAtEnd(); ++vit, ++mit)
      {
        mit.Set(rule.Inside(vit.Get()) ? 1 : 0);
      }
    },
    nullptr);
  return mask;
}

std::vector<int>
FindLabels(const itk::Image<float, 3> * image)
{
  std::set<float>                                     values;
  itk::ImageRegionConstIterator<itk::Image<float, 3>> it(image, image->GetBufferedRegion());
  for (; !it.IsAtEnd(); ++it)
  {
    if (it.Get() != 0.0f)
    {
      values.insert(it.Get());
    }
  }
  std::vector<int> labels;
  for (const float v : values)
  {
    if (!std::isfinite(v) || v != std::round(v))
    {
      std::ostringstream s;
      s << "--label all needs an integer label map, found the value " << v;
      throw UsageError(s.str());
    }
    labels.push_back(static_cast<int>(v));
  }
  return labels;
}
} // namespace tubevote
