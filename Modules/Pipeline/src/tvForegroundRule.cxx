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
