/*=========================================================================
 *  TubeVote: the sparse face-connected components against ITK's
 *  ConnectedComponentImageFilter, label for label.
 *=========================================================================*/
#include "itkSparseFaceComponents.h"

#include "itkConnectedComponentImageFilter.h"
#include "itkImage.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace
{
using MaskType = itk::Image<uint8_t, 3>;
using LabelType = itk::Image<uint32_t, 3>;

struct Case
{
  itk::SizeValueType              size[3];
  std::vector<uint8_t>            mask;   // per grid voxel: in the set
  std::vector<itk::SizeValueType> voxels; // sorted: the set plus some others
  std::vector<uint8_t>            inSet;  // per entry of voxels
};

Case
RandomCase(itk::SizeValueType nx, itk::SizeValueType ny, itk::SizeValueType nz, double density, unsigned int seed)
{
  Case c{ { nx, ny, nz }, {}, {}, {} };
  std::mt19937                           rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  c.mask.assign(nx * ny * nz, 0);
  for (itk::SizeValueType v = 0; v < c.mask.size(); ++v)
  {
    const double r = u(rng);
    c.mask[v] = r < density ? 1 : 0;
    // Listed but outside the set: the predicate must keep them out.
    if (r < density || r > 0.9)
    {
      c.voxels.push_back(v);
      c.inSet.push_back(c.mask[v]);
    }
  }
  return c;
}

void
ExpectSameAsITK(const Case & c)
{
  auto mask = MaskType::New();
  MaskType::SizeType size;
  for (unsigned int k = 0; k < 3; ++k)
  {
    size[k] = c.size[k];
  }
  mask->SetRegions(size);
  mask->Allocate();
  std::copy(c.mask.begin(), c.mask.end(), mask->GetBufferPointer());
  auto cc = itk::ConnectedComponentImageFilter<MaskType, LabelType>::New();
  cc->SetInput(mask);
  cc->SetFullyConnected(false);
  cc->Update();
  const uint32_t * itkLabels = cc->GetOutput()->GetBufferPointer();

  std::vector<uint32_t> labels;
  const uint32_t        count = itk::TubeVoteDetail::SparseFaceComponents(
    c.voxels, c.size, [&c](std::size_t i) { return c.inSet[i] != 0; }, labels);
  EXPECT_EQ(count, cc->GetObjectCount());
  ASSERT_EQ(labels.size(), c.voxels.size());
  for (std::size_t i = 0; i < c.voxels.size(); ++i)
  {
    ASSERT_EQ(labels[i], itkLabels[c.voxels[i]]) << "voxel " << c.voxels[i];
  }
}

TEST(SparseFaceComponents, SameLabelsAsConnectedComponentImageFilter)
{
  // Sparse (many small components) and dense (few large ones, with holes).
  ExpectSameAsITK(RandomCase(23, 17, 11, 0.2, 1));
  ExpectSameAsITK(RandomCase(23, 17, 11, 0.55, 2));
  ExpectSameAsITK(RandomCase(40, 3, 29, 0.4, 3));
  ExpectSameAsITK(RandomCase(1, 1, 50, 0.5, 4));
}

TEST(SparseFaceComponents, RowAndSliceEndsDoNotWrapAround)
{
  // The last voxel of a row and the first of the next are consecutive
  // offsets but not neighbours; likewise across slices.
  const itk::SizeValueType        size[3] = { 4, 3, 2 };
  const std::vector<itk::SizeValueType> voxels = { 3, 4, 11, 12 }; // (3,0,0) (0,1,0) (3,2,0) (0,0,1)
  std::vector<uint32_t>           labels;
  EXPECT_EQ(itk::TubeVoteDetail::SparseFaceComponents(voxels, size, [](std::size_t) { return true; }, labels), 4u);
  EXPECT_EQ(labels, (std::vector<uint32_t>{ 1, 2, 3, 4 }));
  // A straight line along z through two slices is one component.
  const std::vector<itk::SizeValueType> column = { 5, 17 }; // (1,1,0) and (1,1,1)
  EXPECT_EQ(itk::TubeVoteDetail::SparseFaceComponents(column, size, [](std::size_t) { return true; }, labels), 1u);
  EXPECT_EQ(labels, (std::vector<uint32_t>{ 1, 1 }));
}

TEST(SparseFaceComponents, EmptySet)
{
  const itk::SizeValueType        size[3] = { 4, 3, 2 };
  const std::vector<itk::SizeValueType> voxels = { 1, 2, 3 };
  std::vector<uint32_t>           labels;
  EXPECT_EQ(itk::TubeVoteDetail::SparseFaceComponents(voxels, size, [](std::size_t) { return false; }, labels), 0u);
  EXPECT_EQ(labels, (std::vector<uint32_t>{ 0, 0, 0 }));
}
} // namespace
