/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvPointSpacing.h"

#include "itkNanoflannPointAdaptor.h"
#include "tvInputError.h"

#include <cmath>
#include <vector>

namespace tubevote
{
double
MeanNearestNeighbourDistance(const itk::OrientedPointSet3 * points)
{
  std::vector<double> xyz;
  const auto          n = points->GetNumberOfPoints();
  xyz.reserve(3 * n);
  for (auto it = points->GetPoints()->Begin(); it != points->GetPoints()->End(); ++it)
  {
    for (int k = 0; k < 3; ++k)
    {
      xyz.push_back(it.Value()[k]);
    }
  }
  itk::TubeVoteDetail::FlatPointArrayAdaptor adaptor{ &xyz };
  itk::TubeVoteDetail::FlatPointKdTree       tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();
  double      sum = 0.0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    std::size_t ids[2];
    double      d2[2];
    if (tree.knnSearch(&xyz[3 * i], 2, ids, d2) == 2 && d2[1] > 0.0)
    {
      sum += std::sqrt(d2[1]);
      ++counted;
    }
  }
  if (counted == 0)
  {
    throw InputError("the point cloud has no two distinct points: cannot derive a grid step");
  }
  return sum / static_cast<double>(counted);
}
} // namespace tubevote
