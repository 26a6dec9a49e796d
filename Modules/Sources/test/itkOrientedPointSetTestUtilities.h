/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkOrientedPointSetTestUtilities_h
#define itkOrientedPointSetTestUtilities_h

// Shared by the tests of the oriented-point sources: the check behind their
// "result independent of the thread count" tests.

#include "itkOrientedPointSet.h"

#include <gtest/gtest.h>

namespace itk
{
namespace testing
{
/** Success if \a a and \a b hold the same points and normals, bit for bit,
 * in the same order; otherwise the message names the first difference. */
inline ::testing::AssertionResult
IdenticalOrientedPoints(const OrientedPointSet3 & a, const OrientedPointSet3 & b)
{
  if (a.GetNumberOfPoints() != b.GetNumberOfPoints())
  {
    return ::testing::AssertionFailure() << a.GetNumberOfPoints() << " points against " << b.GetNumberOfPoints();
  }
  for (IdentifierType i = 0; i < a.GetNumberOfPoints(); ++i)
  {
    if (a.GetPoint(i) != b.GetPoint(i))
    {
      return ::testing::AssertionFailure() << "point " << i << ": " << a.GetPoint(i) << " against " << b.GetPoint(i);
    }
    if (a.GetPointData()->ElementAt(i) != b.GetPointData()->ElementAt(i))
    {
      return ::testing::AssertionFailure() << "normal " << i << ": " << a.GetPointData()->ElementAt(i) << " against "
                                           << b.GetPointData()->ElementAt(i);
    }
  }
  return ::testing::AssertionSuccess();
}
} // namespace testing
} // namespace itk

#endif
