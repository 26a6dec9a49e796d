/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvForegroundRule.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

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
} // namespace tubevote
