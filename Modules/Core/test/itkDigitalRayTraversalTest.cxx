/*=========================================================================
 *  TubeVote: tests of the exact voxel traversal (Amanatides-Woo).
 *=========================================================================*/
#include "itkDigitalRayTraversal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace
{
using Traversal = itk::DigitalRayTraversal<3>;
using CI = Traversal::ContinuousIndexType;

CI
MakeIndex(double x, double y, double z)
{
  CI c;
  c[0] = x;
  c[1] = y;
  c[2] = z;
  return c;
}

std::vector<itk::OffsetValueType>
Visit(const Traversal & t, const CI & a, const CI & b)
{
  std::vector<itk::OffsetValueType> out;
  t.Traverse(a, b, [&out](itk::OffsetValueType o, double) { out.push_back(o); });
  return out;
}

// Brute force: a voxel is crossed when the segment passes through its
// interior; sample the segment densely and collect voxels (misses only
// corner grazes, which the random segments avoid with probability 1).
std::set<itk::OffsetValueType>
Sampled(const itk::Size<3> & size, const CI & a, const CI & b)
{
  std::set<itk::OffsetValueType> out;
  const int                      steps = 20000;
  for (int s = 0; s <= steps; ++s)
  {
    const double t = static_cast<double>(s) / steps;
    long         idx[3];
    bool         inside = true;
    for (int k = 0; k < 3; ++k)
    {
      const double p = a[k] + t * (b[k] - a[k]);
      idx[k] = static_cast<long>(std::floor(p + 0.5));
      inside = inside && p >= -0.5 && idx[k] >= 0 && idx[k] < static_cast<long>(size[k]);
    }
    if (inside)
    {
      out.insert(idx[0] + static_cast<long>(size[0]) * (idx[1] + static_cast<long>(size[1]) * idx[2]));
    }
  }
  return out;
}
} // namespace

TEST(DigitalRayTraversal, AxisAlignedRayVisitsEachVoxelOnce)
{
  const itk::Size<3> size{ { 10, 10, 10 } };
  const Traversal    t(size);
  const auto         v = Visit(t, MakeIndex(1.0, 2.0, 3.0), MakeIndex(6.2, 2.0, 3.0));
  ASSERT_EQ(v.size(), 6u); // voxels 1..6 along x
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    EXPECT_EQ(v[i], static_cast<itk::OffsetValueType>(1 + i + 10 * (2 + 10 * 3)));
  }
}

TEST(DigitalRayTraversal, MatchesDenseSamplingAndVisitsOnce)
{
  const itk::Size<3>                     size{ { 17, 13, 11 } };
  const Traversal                        t(size);
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> u(-3.0, 18.0);
  for (int trial = 0; trial < 300; ++trial)
  {
    const CI   a = MakeIndex(u(rng), u(rng) * 0.8, u(rng) * 0.7);
    const CI   b = MakeIndex(u(rng), u(rng) * 0.8, u(rng) * 0.7);
    const auto v = Visit(t, a, b);
    std::set<itk::OffsetValueType> unique(v.begin(), v.end());
    EXPECT_EQ(unique.size(), v.size()) << "a voxel was visited twice";
    const auto sampled = Sampled(size, a, b);
    // Every densely sampled voxel is visited; the traversal may add voxels
    // the segment crosses over a length shorter than the sampling step.
    for (const auto o : sampled)
    {
      EXPECT_TRUE(unique.count(o)) << "missed voxel " << o << " in trial " << trial;
    }
    EXPECT_LE(unique.size(), sampled.size() + 3);
    // Consecutive voxels are face neighbours (a 6-connected path).
    for (std::size_t i = 1; i < v.size(); ++i)
    {
      const auto d = std::abs(v[i] - v[i - 1]);
      EXPECT_TRUE(d == 1 || d == 17 || d == 17 * 13) << "jump of " << d;
    }
  }
}

TEST(DigitalRayTraversal, IsSymmetric)
{
  const itk::Size<3>                     size{ { 20, 20, 20 } };
  const Traversal                        t(size);
  std::mt19937                           rng(11);
  std::uniform_real_distribution<double> u(0.0, 19.0);
  for (int trial = 0; trial < 500; ++trial)
  {
    const CI a = MakeIndex(u(rng), u(rng), u(rng));
    const CI b = MakeIndex(u(rng), u(rng), u(rng));
    auto     forward = Visit(t, a, b);
    auto     backward = Visit(t, b, a);
    std::reverse(backward.begin(), backward.end());
    EXPECT_EQ(forward, backward) << "trial " << trial;
  }
}

TEST(DigitalRayTraversal, ClipsAtTheDomainBorder)
{
  const itk::Size<3> size{ { 8, 8, 8 } };
  const Traversal    t(size);
  // Starts and ends outside: only the 8 voxels of the row are visited.
  const auto v = Visit(t, MakeIndex(-20.0, 3.0, 4.0), MakeIndex(40.0, 3.0, 4.0));
  ASSERT_EQ(v.size(), 8u);
  EXPECT_EQ(v.front(), 3 * 8 + 4 * 64);
  EXPECT_EQ(v.back(), 7 + 3 * 8 + 4 * 64);
  // Entirely outside: nothing.
  EXPECT_TRUE(Visit(t, MakeIndex(-5.0, -5.0, 2.0), MakeIndex(-1.0, 20.0, 2.0)).empty());
  EXPECT_TRUE(Visit(t, MakeIndex(2.0, 2.0, 9.0), MakeIndex(5.0, 3.0, 30.0)).empty());
  // Random long segments never leave the domain.
  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    for (const auto o : Visit(t, MakeIndex(u(rng), u(rng), u(rng)), MakeIndex(u(rng), u(rng), u(rng))))
    {
      EXPECT_GE(o, 0);
      EXPECT_LT(o, 512);
    }
  }
}

TEST(DigitalRayTraversal, DegenerateSegmentVisitsItsVoxel)
{
  const itk::Size<3> size{ { 4, 4, 4 } };
  const Traversal    t(size);
  const auto         v = Visit(t, MakeIndex(1.2, 2.1, 0.9), MakeIndex(1.2, 2.1, 0.9));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0], 1 + 4 * 2 + 16 * 1);
  double nan = std::nan("");
  EXPECT_TRUE(Visit(t, MakeIndex(nan, 1.0, 1.0), MakeIndex(2.0, 1.0, 1.0)).empty());
}

// The 3D walk (Traverse) must match the dimension-generic reference
// (TraverseGeneric) voxel for voxel, with the same entry parameters: random
// segments, segments on voxel boundaries and centres (ties), axis-aligned
// ones, and segments that leave or miss the domain.
TEST(DigitalRayTraversal, SpecialisedWalkMatchesGenericReference)
{
  const itk::Size<3> size{ { 23, 17, 19 } };
  const Traversal    t(size);
  std::mt19937       rng(7);
  std::uniform_real_distribution<double> u(-6.0, 28.0);
  std::uniform_int_distribution<int>     half(-12, 56);
  using Hit = std::pair<itk::OffsetValueType, double>;
  for (int trial = 0; trial < 20000; ++trial)
  {
    CI a;
    CI b;
    for (int k = 0; k < 3; ++k)
    {
      switch (trial % 4)
      {
        case 0: // general position
          a[k] = u(rng);
          b[k] = u(rng);
          break;
        case 1: // on voxel boundaries and centres: exact ties
          a[k] = 0.5 * half(rng);
          b[k] = 0.5 * half(rng);
          break;
        case 2: // axis-aligned along a random axis
          a[k] = u(rng);
          b[k] = (k == trial % 3) ? u(rng) : a[k];
          break;
        default: // short rays
          a[k] = u(rng);
          b[k] = a[k] + 0.25 * (u(rng) - 11.0);
      }
    }
    std::vector<Hit> fast;
    std::vector<Hit> reference;
    const auto       n1 = t.Traverse(a, b, [&fast](itk::OffsetValueType o, double s) { fast.emplace_back(o, s); });
    const auto       n2 =
      t.TraverseGeneric(a, b, [&reference](itk::OffsetValueType o, double s) { reference.emplace_back(o, s); });
    ASSERT_EQ(n1, n2) << "trial " << trial;
    ASSERT_EQ(fast, reference) << "trial " << trial;
  }
}
