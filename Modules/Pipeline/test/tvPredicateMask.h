/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPredicateMask_h
#define tvPredicateMask_h

#include "itkImage.h"
#include "itkImageRegionIteratorWithIndex.h"

#include <cstdint>
#include <functional>

namespace tubevote
{
namespace testing
{
/** A uint8 mask of `size` voxels at `spacing` (origin 0, identity
 * direction): 1 where inside(p) holds at the voxel's physical point, with
 * one voxel of background around (as MakeForegroundMask pads a mask). */
inline itk::Image<uint8_t, 3>::Pointer
MakePredicateMask(const itk::Size<3> & size, const itk::Image<uint8_t, 3>::SpacingType & spacing,
                  const std::function<bool(const itk::Point<double, 3> &)> & inside)
{
  using MaskType = itk::Image<uint8_t, 3>;
  auto mask = MaskType::New();
  mask->SetRegions(size);
  mask->SetSpacing(spacing);
  mask->Allocate(true);
  for (itk::ImageRegionIteratorWithIndex<MaskType> it(mask, mask->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    const auto & idx = it.GetIndex();
    bool         border = false;
    for (int k = 0; k < 3; ++k)
      border = border || idx[k] == 0 || idx[k] + 1 == static_cast<itk::IndexValueType>(size[k]);
    itk::Point<double, 3> p;
    mask->TransformIndexToPhysicalPoint(idx, p);
    it.Set(!border && inside(p) ? 1 : 0);
  }
  return mask;
}
} // namespace testing
} // namespace tubevote

#endif
