/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvIsotropicResampling.h"

#include "tvInputError.h"
#include "tvUsageError.h"

#include "itkLinearInterpolateImageFunction.h"
#include "itkResampleImageFilter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace tubevote
{
namespace
{
double
FinestSpacing(const itk::ImageBase<3> & grid)
{
  const auto & s = grid.GetSpacing();
  return std::min({ s[0], s[1], s[2] });
}
} // namespace

bool
IsAnisotropic(const itk::ImageBase<3> & grid)
{
  const auto & s = grid.GetSpacing();
  return std::max({ s[0], s[1], s[2] }) > 1.01 * FinestSpacing(grid);
}

VolumeImageType::Pointer
VoteGrid(const PipelineInput & input, const PipelineParameters & parameters)
{
  if (input.kind != PipelineInputKind::Volume || !input.grid)
    return nullptr;
  if (parameters.nativeGrid || !IsAnisotropic(*input.grid))
    return input.grid;
  // Same origin and direction; as many voxels of the finest spacing as fit
  // in the old extent (1e-6: 0.7 x 10 / 0.5 is 14, not 13.999...).
  const double h = FinestSpacing(*input.grid);
  auto         grid = VolumeImageType::New();
  grid->CopyInformation(input.grid);
  VolumeImageType::SpacingType spacing;
  spacing.Fill(h);
  grid->SetSpacing(spacing);
  const auto       old = input.grid->GetLargestPossibleRegion();
  itk::Size<3>     size;
  for (unsigned k = 0; k < 3; ++k)
  {
    const double extent = static_cast<double>(old.GetSize()[k] - 1) * input.grid->GetSpacing()[k];
    size[k] = static_cast<itk::SizeValueType>(std::floor(extent / h + 1e-6)) + 1;
  }
  grid->SetRegions(itk::ImageRegion<3>(old.GetIndex(), size)); // never allocated
  return grid;
}

PipelineInput
ResampleVolumeInput(const PipelineInput & input, const ForegroundRule & rule, const VolumeImageType & grid,
                    double budgetBytes)
{
  const ForegroundMaskImageType::Pointer mask =
    input.mask ? input.mask : MakeForegroundMask(input.volume.GetPointer(), rule, input.name);

  // The mask's box (its voxel centres, plus one voxel) on the new lattice.
  const auto          box = mask->GetLargestPossibleRegion();
  const auto          full = grid.GetLargestPossibleRegion();
  itk::Index<3>       lo, hi;
  itk::Point<double, 3> corner;
  lo.Fill(std::numeric_limits<itk::IndexValueType>::max());
  hi.Fill(std::numeric_limits<itk::IndexValueType>::min());
  for (unsigned c = 0; c < 8; ++c)
  {
    itk::Index<3> index = box.GetIndex();
    for (unsigned k = 0; k < 3; ++k)
      index[k] += (c >> k) & 1u ? static_cast<itk::IndexValueType>(box.GetSize()[k]) - 1 : 0;
    mask->TransformIndexToPhysicalPoint(index, corner);
    const auto continuous = grid.TransformPhysicalPointToContinuousIndex<double, double>(corner);
    for (unsigned k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], static_cast<itk::IndexValueType>(std::floor(continuous[k])) - 1);
      hi[k] = std::max(hi[k], static_cast<itk::IndexValueType>(std::ceil(continuous[k])) + 1);
    }
  }
  itk::ImageRegion<3> region;
  for (unsigned k = 0; k < 3; ++k)
  {
    lo[k] = std::max(lo[k], full.GetIndex()[k]);
    hi[k] = std::min(hi[k], full.GetUpperIndex()[k]);
    region.SetIndex(k, lo[k]);
    region.SetSize(k, static_cast<itk::SizeValueType>(std::max<itk::IndexValueType>(hi[k] - lo[k] + 1, 1)));
  }
  const double bytes = static_cast<double>(region.GetNumberOfPixels()) * (sizeof(float) + 1.0);
  if (bytes > budgetBytes)
  {
    std::ostringstream message;
    message << "resampling the anisotropic grid to " << grid.GetSpacing()[0] << " mm needs "
            << static_cast<long long>(bytes) << " bytes, over the memory budget of "
            << static_cast<long long>(budgetBytes) << " bytes: raise --max-memory or use --native-grid";
    throw UsageError(message.str());
  }

  // The crop of the new grid, with index 0 at its first voxel as the
  // ForegroundBox's crop (PasteIntoGrid finds it by its origin).
  itk::Point<double, 3> origin;
  grid.TransformIndexToPhysicalPoint(lo, origin);
  using Resample = itk::ResampleImageFilter<ForegroundMaskImageType, VolumeImageType, double>;
  auto resample = Resample::New();
  resample->SetInput(mask);
  resample->SetInterpolator(itk::LinearInterpolateImageFunction<ForegroundMaskImageType, double>::New());
  resample->SetDefaultPixelValue(0.0f);
  resample->SetOutputOrigin(origin);
  resample->SetOutputSpacing(grid.GetSpacing());
  resample->SetOutputDirection(grid.GetDirection());
  resample->SetSize(region.GetSize());
  resample->Update();

  PipelineInput output = input;
  output.mask = nullptr;
  output.volume = resample->GetOutput();
  output.volume->DisconnectPipeline();
  output.grid = VolumeImageType::New();
  output.grid->CopyInformation(&grid);
  output.grid->SetRegions(grid.GetLargestPossibleRegion());
  std::ostringstream note;
  const auto &       s = input.grid->GetSpacing();
  note << "the " << s[0] << " x " << s[1] << " x " << s[2] << " mm grid was resampled to " << grid.GetSpacing()[0]
       << " mm (--native-grid keeps it)";
  output.notes.push_back(note.str());
  return output;
}

PipelineParameters
ResampledVolumeParameters(const PipelineParameters & parameters)
{
  PipelineParameters p = parameters;
  // >= 0.5: a sample midway between an inside and an outside voxel (on a
  // grid refined 2:1, every other one at a wall) is inside, so that two
  // voxels of a thin oblique branch that touch along an edge stay
  // connected on the finer grid.
  p.threshold = 0.5 - 1e-4;
  p.insideBelow = false;
  p.label = std::numeric_limits<double>::quiet_NaN();
  return p;
}
} // namespace tubevote
