/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "itkLazyZeroImageContainer.h"

#include "itkImage.h"
#include "itkImageRegionConstIterator.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#if defined(__linux__)
#  include <sys/mman.h>
#  include <unistd.h>
#endif

namespace
{
using ImageType = itk::Image<float, 3>;

// 160^3 floats: 15.6 MiB, above the 4 MiB threshold of the mapped buffers.
ImageType::Pointer
MakeImage(itk::SizeValueType edge = 160)
{
  auto image = ImageType::New();
  image->SetRegions(ImageType::SizeType{ { edge, edge, edge } });
  itk::AllocateLazyZero(image.GetPointer());
  return image;
}

bool
AllZero(const ImageType * image)
{
  for (itk::ImageRegionConstIterator<ImageType> it(image, image->GetBufferedRegion()); !it.IsAtEnd(); ++it)
  {
    if (it.Get() != 0.0f)
    {
      return false;
    }
  }
  return true;
}
} // namespace

#if ITK_TUBEVOTE_LAZY_ZERO
/** Caches buffers of every size while it lives (the default keeps only
 * those of 256 MiB and more). */
class CacheEverything
{
public:
  CacheEverything()
    : m_Saved(itk::TubeVoteDetail::LazyZeroCache::Instance().GetMinimumBytes())
  {
    itk::TubeVoteDetail::LazyZeroCache::Instance().Release();
    itk::TubeVoteDetail::LazyZeroCache::Instance().SetMinimumBytes(0);
  }
  ~CacheEverything()
  {
    itk::TubeVoteDetail::LazyZeroCache::Instance().Release();
    itk::TubeVoteDetail::LazyZeroCache::Instance().SetMinimumBytes(m_Saved);
  }

private:
  std::size_t m_Saved;
};

TEST(LazyZeroImageContainer, SmallBuffersAreNotKept)
{
  auto & cache = itk::TubeVoteDetail::LazyZeroCache::Instance();
  cache.Release();
  EXPECT_EQ(cache.GetMinimumBytes(), std::size_t{ 256 } << 20);
  {
    auto image = MakeImage();
  }
  EXPECT_EQ(cache.GetCachedBytes(), 0u);
}

TEST(LazyZeroImageContainer, ReusedBuffersComeBackZero)
{
  CacheEverything everything;
  auto &          cache = itk::TubeVoteDetail::LazyZeroCache::Instance();
  const void * first = nullptr;
  {
    auto image = MakeImage();
    ASSERT_TRUE(AllZero(image));
    first = image->GetBufferPointer();
    image->FillBuffer(7.0f);
  }
  // Released into the cache, not unmapped.
  EXPECT_GE(cache.GetCachedBytes(), std::size_t{ 160 * 160 * 160 * 4 });
  auto again = MakeImage();
  EXPECT_EQ(static_cast<const void *>(again->GetBufferPointer()), first) << "the same mapping is reused";
  EXPECT_TRUE(AllZero(again)) << "a reused buffer is cleared";
  EXPECT_EQ(cache.GetCachedBytes(), 0u);
}

TEST(LazyZeroImageContainer, AMissReleasesAtLeastItsOwnSizeFirst)
{
  // The cache must never raise the peak: a request it cannot serve unmaps
  // cached buffers of at least its own size before mapping a new one.
  CacheEverything everything;
  auto &          cache = itk::TubeVoteDetail::LazyZeroCache::Instance();
  {
    auto a = MakeImage(160); // 15.6 MiB -> 16 MiB mapped
    auto b = MakeImage(160);
  }
  EXPECT_EQ(cache.GetCachedBytes(), std::size_t{ 32 } << 20);
  auto c = MakeImage(200); // 30.5 MiB -> 32 MiB: no match
  EXPECT_EQ(cache.GetCachedBytes(), 0u) << "both cached buffers were released for the 32 MiB request";
  EXPECT_TRUE(AllZero(c));
  c = nullptr;
  EXPECT_EQ(cache.GetCachedBytes(), std::size_t{ 32 } << 20);
  {
    // While a scope is open nothing changes; its end releases the cache.
    itk::ScopedLazyZeroImageContainers scope;
    EXPECT_EQ(cache.GetCachedBytes(), std::size_t{ 32 } << 20);
  }
  EXPECT_EQ(cache.GetCachedBytes(), 0u);
}

TEST(LazyZeroImageContainer, VectorAllocatorReusesAndClears)
{
  // Through the allocator itself: a std::vector would value-initialise the
  // block anyway, and hide a reused block that was not cleared.
  CacheEverything                       everything;
  itk::LazyZeroAllocator<std::uint32_t> allocator;
  const std::size_t                     n = std::size_t{ 3 } << 20; // 12 MiB of uint32
  std::uint32_t *                       first = allocator.allocate(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    first[i] = 5u;
  }
  allocator.deallocate(first, n);
  std::uint32_t * again = allocator.allocate(n);
  EXPECT_EQ(again, first) << "the same mapping is reused";
  std::size_t nonZero = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    nonZero += again[i] != 0u ? 1 : 0;
  }
  EXPECT_EQ(nonZero, 0u) << "a reused block is cleared";
  allocator.deallocate(again, n);
}
#endif

TEST(LazyZeroImageContainer, ImagesAreZeroWithAndWithoutTheScope)
{
  {
    itk::ScopedLazyZeroImageContainers scope;
    for (int round = 0; round < 3; ++round)
    {
      auto image = ImageType::New();
      image->SetRegions(ImageType::SizeType{ { 170, 150, 130 } });
      image->Allocate(true);
      ASSERT_TRUE(AllZero(image)) << "round " << round;
      image->FillBuffer(-1.0f);
    }
  }
  auto image = MakeImage(100);
  EXPECT_TRUE(AllZero(image));
}

#if ITK_TUBEVOTE_LAZY_ZERO
TEST(LazyZeroImageContainer, SmallPagesKeepScatteredWritesSparse)
{
  // 10 values scattered through a 15.6 MiB image: with small pages only
  // their 10 pages become resident (huge pages would hold 2 MiB each).
  auto image = ImageType::New();
  image->SetRegions(ImageType::SizeType{ { 160, 160, 160 } });
  itk::AllocateLazyZero(image.GetPointer(), false);
  float *           p = image->GetBufferPointer();
  const std::size_t n = image->GetBufferedRegion().GetNumberOfPixels();
  for (std::size_t k = 0; k < 10; ++k)
  {
    p[k * (n / 10)] = 1.0f;
  }
  const auto        page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto        begin = reinterpret_cast<std::uintptr_t>(p) & ~(page - 1);
  const auto        end = reinterpret_cast<std::uintptr_t>(p + n);
  const std::size_t length = (end - begin + page - 1) / page * page;
  std::vector<unsigned char> resident(length / page);
  ASSERT_EQ(mincore(reinterpret_cast<void *>(begin), length, resident.data()), 0);
  std::size_t count = 0;
  for (const unsigned char r : resident)
  {
    count += r & 1u;
  }
  EXPECT_GE(count, 10u);
  EXPECT_LE(count, 12u) << "scattered writes made " << count << " of " << resident.size() << " pages resident";
  for (std::size_t k = 0; k < 10; ++k)
  {
    EXPECT_EQ(p[k * (n / 10)], 1.0f);
    p[k * (n / 10)] = 0.0f;
  }
  EXPECT_TRUE(AllZero(image));
}
#endif
