/*=========================================================================
 *  TubeVote: the sparse fast marching against ITK's
 *  FastMarchingImageFilter, value for value, and against exact distances.
 *=========================================================================*/
#include "itkSparseFastMarching.h"

#include "itkFastMarchingImageFilter.h"
#include "itkImage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace
{
using FloatImageType = itk::Image<float, 3>;

struct Case
{
  itk::SizeValueType              size[3];
  double                          spacing[3];
  std::vector<itk::SizeValueType> voxels; // sorted
  std::vector<std::size_t>        seeds;  // positions in voxels
};

// A random set: balls of random centres and radii (the shells of the graph
// extraction are unions of balls), plus scattered single voxels; it touches
// the grid's faces on purpose.
Case
RandomCase(itk::SizeValueType nx, itk::SizeValueType ny, itk::SizeValueType nz, const double spacing[3],
           unsigned int balls, unsigned int seeds, unsigned int seed)
{
  Case c{ { nx, ny, nz }, { spacing[0], spacing[1], spacing[2] }, {}, {} };
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<uint8_t>                   in(nx * ny * nz, 0);
  for (unsigned int b = 0; b < balls; ++b)
  {
    const double centre[3] = { u(rng) * nx, u(rng) * ny, u(rng) * nz };
    const double r = 1.0 + 3.0 * u(rng);
    for (itk::SizeValueType v = 0; v < in.size(); ++v)
    {
      const double p[3] = { double(v % nx), double((v / nx) % ny), double(v / (nx * ny)) };
      double       d2 = 0.0;
      for (unsigned int k = 0; k < 3; ++k)
      {
        d2 += (p[k] - centre[k]) * (p[k] - centre[k]);
      }
      in[v] = in[v] || d2 < r * r;
    }
  }
  for (itk::SizeValueType v = 0; v < in.size(); ++v)
  {
    if (in[v] || u(rng) < 0.03)
    {
      c.voxels.push_back(v);
    }
  }
  for (unsigned int s = 0; s < seeds; ++s)
  {
    c.seeds.push_back(static_cast<std::size_t>(u(rng) * c.voxels.size()) % c.voxels.size());
  }
  return c;
}

std::vector<float>
ITKArrival(const Case & c)
{
  auto                     speed = FloatImageType::New();
  FloatImageType::SizeType size;
  FloatImageType::SpacingType spacing;
  for (unsigned int k = 0; k < 3; ++k)
  {
    size[k] = c.size[k];
    spacing[k] = c.spacing[k];
  }
  speed->SetRegions(size);
  speed->SetSpacing(spacing);
  speed->Allocate(true);
  for (const auto v : c.voxels)
  {
    speed->GetBufferPointer()[v] = 1.0f;
  }
  using MarchingType = itk::FastMarchingImageFilter<FloatImageType, FloatImageType>;
  auto marching = MarchingType::New();
  auto trial = MarchingType::NodeContainer::New();
  for (std::size_t s = 0; s < c.seeds.size(); ++s)
  {
    const auto                v = c.voxels[c.seeds[s]];
    MarchingType::NodeType    node;
    FloatImageType::IndexType index;
    index[0] = static_cast<itk::IndexValueType>(v % c.size[0]);
    index[1] = static_cast<itk::IndexValueType>((v / c.size[0]) % c.size[1]);
    index[2] = static_cast<itk::IndexValueType>(v / (c.size[0] * c.size[1]));
    node.SetValue(0.0f);
    node.SetIndex(index);
    trial->InsertElement(static_cast<unsigned int>(s), node);
  }
  marching->SetInput(speed);
  marching->SetTrialPoints(trial);
  marching->SetNormalizationFactor(1.0);
  marching->SetOutputSize(size);
  marching->SetOutputSpacing(spacing);
  marching->Update();
  std::vector<float> out;
  for (const auto v : c.voxels)
  {
    out.push_back(marching->GetOutput()->GetBufferPointer()[v]);
  }
  return out;
}

void
ExpectSameAsITK(const Case & c)
{
  std::vector<float> arrival;
  itk::TubeVoteDetail::SparseFastMarching(c.voxels, c.size, c.spacing, c.seeds, arrival);
  const std::vector<float> expected = ITKArrival(c);
  ASSERT_EQ(arrival.size(), expected.size());
  std::size_t reached = 0;
  for (std::size_t i = 0; i < arrival.size(); ++i)
  {
    ASSERT_EQ(arrival[i], expected[i]) << "voxel " << c.voxels[i];
    reached += arrival[i] < itk::TubeVoteDetail::SparseFastMarchingUnreached();
  }
  // The cases are not trivial: the front reaches a good part of the set,
  // and not all of it (the scattered voxels are islands).
  EXPECT_GT(reached, c.voxels.size() / 4);
  EXPECT_LT(reached, c.voxels.size());
}

TEST(SparseFastMarching, SameTimesAsFastMarchingImageFilter)
{
  const double iso[3] = { 1.0, 1.0, 1.0 };
  const double aniso[3] = { 0.7, 1.3, 2.1 };
  ExpectSameAsITK(RandomCase(24, 19, 13, iso, 12, 1, 1));
  ExpectSameAsITK(RandomCase(24, 19, 13, aniso, 12, 3, 2));
  ExpectSameAsITK(RandomCase(31, 7, 22, aniso, 20, 2, 3));
  // Thin along an axis: most voxels lie on the grid's faces.
  ExpectSameAsITK(RandomCase(30, 2, 25, iso, 15, 2, 4));
}

TEST(SparseFastMarching, ExactDistanceAlongALineAndAcrossAPlane)
{
  // A line of voxels along y: the times are multiples of the y spacing.
  const itk::SizeValueType size[3] = { 5, 40, 3 };
  const double             spacing[3] = { 0.5, 0.25, 2.0 };
  std::vector<itk::SizeValueType> line;
  for (itk::SizeValueType y = 0; y < size[1]; ++y)
  {
    line.push_back(2 + size[0] * (y + size[1] * 1));
  }
  std::vector<float> arrival;
  itk::TubeVoteDetail::SparseFastMarching(line, size, spacing, { 10 }, arrival);
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    EXPECT_NEAR(arrival[i], 0.25 * std::abs(double(i) - 10.0), 1e-5);
  }
  // A full slab from a seed plane: the time is the distance to the plane.
  std::vector<itk::SizeValueType> slab;
  std::vector<std::size_t>        plane;
  for (itk::SizeValueType v = 0; v < size[0] * size[1] * size[2]; ++v)
  {
    if (v / (size[0] * size[1]) == 0)
    {
      plane.push_back(slab.size());
    }
    slab.push_back(v);
  }
  itk::TubeVoteDetail::SparseFastMarching(slab, size, spacing, plane, arrival);
  for (std::size_t i = 0; i < slab.size(); ++i)
  {
    EXPECT_NEAR(arrival[i], 2.0 * double(slab[i] / (size[0] * size[1])), 1e-5);
  }
}

TEST(SparseFastMarching, RowEndsDoNotWrapAroundAndIslandsStayUnreached)
{
  // (3,0,0) and (0,1,0) are consecutive offsets, not neighbours.
  const itk::SizeValueType        size[3] = { 4, 3, 2 };
  const double                    spacing[3] = { 1.0, 1.0, 1.0 };
  const std::vector<itk::SizeValueType> voxels = { 2, 3, 4, 5 };
  std::vector<float>              arrival;
  itk::TubeVoteDetail::SparseFastMarching(voxels, size, spacing, { 0 }, arrival);
  EXPECT_EQ(arrival[0], 0.0f);
  EXPECT_EQ(arrival[1], 1.0f);
  EXPECT_EQ(arrival[2], itk::TubeVoteDetail::SparseFastMarchingUnreached());
  EXPECT_EQ(arrival[3], itk::TubeVoteDetail::SparseFastMarchingUnreached());
}
} // namespace
