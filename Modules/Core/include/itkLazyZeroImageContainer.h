/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkLazyZeroImageContainer_h
#define itkLazyZeroImageContainer_h

#include "itkImportImageContainer.h"
#include "itkIntTypes.h"
#include "itkMacro.h"
#include "itkObjectFactory.h"
#include "itkObjectFactoryBase.h"
#include "itkVersion.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <new>
#include <type_traits>

#if defined(__linux__)
#  include <sys/mman.h>
#  include <unistd.h>
#  define ITK_TUBEVOTE_LAZY_ZERO 1
#else
#  define ITK_TUBEVOTE_LAZY_ZERO 0
#endif

namespace itk
{
namespace TubeVoteDetail
{
/** Released mappings kept for reuse by MapLazyZero of the same mapped size.
 *
 * Why: on the project's VMs a page the process has not had before costs far
 * more than rewriting a resident one (the kernel clears it and the hypervisor
 * backs it on first touch: about 0.5 GB/s, even for a read, as these kernels
 * map no shared zero page; memset of a resident page runs at several GB/s),
 * and a run allocates the same few image sizes again and again (the
 * crop-sized working images of the vote and the graph, and full-grid maps
 * pasted one after the other when they are written in formats other than
 * NRRD).
 *
 * Only mappings of at least GetMinimumBytes() (default 256 MiB: the
 * full-grid maps of large volumes) are kept. A reused buffer is cleared with
 * memset, which makes all of it resident, where a fresh lazy mapping only
 * ever holds the pages its user touches: for the many mid-sized, sparsely
 * touched working images of a mesh run, reuse cost more memory (a 100k-face
 * run peaked 15 MB higher) than it saved time.
 *
 * Never raises the peak: a request that finds no cached mapping of its size
 * first unmaps cached ones, oldest first, until at least its own size is
 * released (or none is left), so the resident total never exceeds the
 * largest it would have reached without the cache. At most MaximumBytes are
 * kept; Release() unmaps everything (ScopedLazyZeroImageContainers does when
 * its last scope ends). Thread-safe. */
class LazyZeroCache
{
public:
  static constexpr std::size_t MaximumBytes = std::size_t{ 4 } << 30;

  static LazyZeroCache &
  Instance()
  {
    // Never destroyed: images released by static destructors may still
    // come back here.
    static auto * cache = new LazyZeroCache;
    return *cache;
  }

  /** A cached mapping of exactly mappedBytes, or nullptr after releasing
   * at least mappedBytes of others. */
  void *
  Take(std::size_t mappedBytes)
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    for (auto it = m_Entries.begin(); it != m_Entries.end(); ++it)
    {
      if (it->second == mappedBytes)
      {
        void * p = it->first;
        m_Bytes -= it->second;
        m_Entries.erase(it);
        return p;
      }
    }
    std::size_t released = 0;
    while (released < mappedBytes && !m_Entries.empty())
    {
      released += m_Entries.front().second;
      Unmap(m_Entries.front());
    }
    return nullptr;
  }

  /** Returns false, keeping nothing, for mappings below GetMinimumBytes(). */
  bool
  Give(void * p, std::size_t mappedBytes)
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    if (mappedBytes < m_MinimumBytes)
    {
      return false;
    }
    m_Entries.emplace_back(p, mappedBytes);
    m_Bytes += mappedBytes;
    while (m_Bytes > MaximumBytes)
    {
      Unmap(m_Entries.front());
    }
    return true;
  }

  /** Smallest mapping kept, bytes. Default 256 MiB. */
  void
  SetMinimumBytes(std::size_t bytes)
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    m_MinimumBytes = bytes;
  }
  std::size_t
  GetMinimumBytes()
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    return m_MinimumBytes;
  }

  void
  Release()
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    while (!m_Entries.empty())
    {
      Unmap(m_Entries.front());
    }
  }

  std::size_t
  GetCachedBytes()
  {
    std::lock_guard<std::mutex> lock(m_Mutex);
    return m_Bytes;
  }

private:
  LazyZeroCache() = default;
  // Unmaps `entry`, which must be m_Entries.front(), and drops it.
  void
  Unmap(const std::pair<void *, std::size_t> & entry)
  {
#if ITK_TUBEVOTE_LAZY_ZERO
    munmap(entry.first, entry.second);
#endif
    m_Bytes -= entry.second;
    m_Entries.pop_front();
  }

  std::mutex                                   m_Mutex;
  std::deque<std::pair<void *, std::size_t>>   m_Entries;
  std::size_t                                  m_Bytes{ 0 };
  std::size_t                                  m_MinimumBytes{ std::size_t{ 256 } << 20 };
};

/** Maps `bytes` (rounded up to 2 MiB) of zero pages, 2 MiB aligned;
 * nullptr on failure or where unsupported. With `hugePages` the mapping is
 * advised MADV_HUGEPAGE, and a mapping of the same size released earlier is
 * reused (LazyZeroCache) with its first `bytes` cleared. Without, it is
 * advised MADV_NOHUGEPAGE and always fresh, so that only the 4 KiB pages
 * written are ever resident (a reused one would be cleared whole). */
inline void *
MapLazyZero(std::size_t bytes, std::size_t & mappedBytes, bool hugePages = true)
{
#if ITK_TUBEVOTE_LAZY_ZERO
  constexpr std::size_t huge = std::size_t{ 2 } << 20;
  mappedBytes = (bytes + huge - 1) / huge * huge;
  if (hugePages)
  {
    if (void * cached = LazyZeroCache::Instance().Take(mappedBytes))
    {
#  ifdef MADV_HUGEPAGE
      madvise(cached, mappedBytes, MADV_HUGEPAGE); // it may have been a small-page one
#  endif
      std::memset(cached, 0, bytes);
      return cached;
    }
  }
  // No swap reservation (MAP_NORESERVE): the kernel's heuristic overcommit
  // refuses a single mapping larger than RAM + swap, though only the pages
  // the rays touch are ever resident (a fine grid over a sparse object maps
  // tens of GB to use a few). What is used is bounded by the run's own
  // memory budget (tubevote --max-memory), not by this reservation.
  void * raw =
    mmap(nullptr, mappedBytes + huge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
  if (raw == MAP_FAILED)
  {
    return nullptr;
  }
  const auto        base = reinterpret_cast<std::uintptr_t>(raw);
  const auto        aligned = (base + huge - 1) / huge * huge;
  const std::size_t head = aligned - base;
  if (head > 0)
  {
    munmap(raw, head);
  }
  if (huge - head > 0)
  {
    munmap(reinterpret_cast<void *>(aligned + mappedBytes), huge - head);
  }
  void * p = reinterpret_cast<void *>(aligned);
#  if defined(MADV_HUGEPAGE) && defined(MADV_NOHUGEPAGE)
  madvise(p, mappedBytes, hugePages ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
#  endif
  return p;
#else
  (void)bytes;
  (void)hugePages;
  mappedBytes = 0;
  return nullptr;
#endif
}

/** Releases a mapping of MapLazyZero, into LazyZeroCache for reuse. */
inline void
UnmapLazyZero(void * p, std::size_t mappedBytes)
{
#if ITK_TUBEVOTE_LAZY_ZERO
  if (!LazyZeroCache::Instance().Give(p, mappedBytes))
  {
    munmap(p, mappedBytes);
  }
#else
  (void)p;
  (void)mappedBytes;
#endif
}
} // namespace TubeVoteDetail

/** \class LazyZeroImageContainer
 * \brief Pixel container whose large buffers are zero pages mapped on demand.
 *
 * itk::Image value-initialises its buffer with `new T[n]()`: the calling
 * thread writes every byte, so every 4 KiB page faults in that one thread
 * before any work starts (about 15 us per fault on the project's VMs, 180 ms
 * for a 47 MiB image). Anonymous memory from mmap is already zero, so this
 * container maps large buffers directly instead:
 *
 * - allocating and "zeroing" costs one system call, whatever the size;
 * - pages are faulted lazily, by whichever thread touches them first, so the
 *   faults of the parallel passes are spread over the worker threads, and
 *   pages that are never touched are never resident (sparse maps, such as the
 *   votes and the radius, cost only the pages that hold a value);
 * - the mapping is 2 MiB aligned and advised MADV_HUGEPAGE, so that with
 *   transparent huge pages in "madvise" mode one fault maps 2 MiB;
 * - unless SetHugePages(false): for images written at scattered voxels only
 *   (the votes, radius and confidence of AccumulationConfidenceImageFilter),
 *   where a huge page would make every 2 MiB that holds one value resident
 *   and cleared. With 4 KiB pages the 100k-face benchmark peaked 100 MB
 *   lower and ran no slower (Documentation/Performance.md, sixth round).
 *
 * Buffers below LazyZeroThreshold bytes, non-trivial pixel types and
 * non-Linux systems use ImportImageContainer's own allocation. The contents
 * are identical in every case: zero, when initialisation is asked for, and
 * the mapped buffers are zero even when it is not.
 *
 * Use AllocateLazyZero(image) rather than Image::Allocate(true).
 *
 * \ingroup TubeVoteCore
 */
template <typename TElementIdentifier, typename TElement>
class LazyZeroImageContainer : public ImportImageContainer<TElementIdentifier, TElement>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(LazyZeroImageContainer);

  using Self = LazyZeroImageContainer;
  using Superclass = ImportImageContainer<TElementIdentifier, TElement>;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  using ElementIdentifier = TElementIdentifier;
  using Element = TElement;

  itkNewMacro(Self);
  itkTypeMacro(LazyZeroImageContainer, ImportImageContainer);

  /** Buffers of at least this many bytes are mapped (4 MiB). */
  static constexpr std::size_t LazyZeroThreshold = std::size_t{ 4 } << 20;

  /** Whether the next allocation is advised huge pages (default true; see
   * the class comment). */
  void
  SetHugePages(bool hugePages)
  {
    m_HugePages = hugePages;
  }
  bool
  GetHugePages() const
  {
    return m_HugePages;
  }

protected:
  LazyZeroImageContainer() = default;
  ~LazyZeroImageContainer() override
  {
    // The base destructor would call the base DeallocateManagedMemory(),
    // which cannot unmap: release here, while this override is still live.
    this->DeallocateManagedMemory();
  }

  TElement *
  AllocateElements(ElementIdentifier size, bool useDefaultConstructor = false) const override
  {
#if ITK_TUBEVOTE_LAZY_ZERO
    if (std::is_trivially_default_constructible<TElement>::value && std::is_trivially_destructible<TElement>::value &&
        static_cast<std::size_t>(size) >= LazyZeroThreshold / sizeof(TElement))
    {
      std::size_t bytes = 0;
      if (void * p = TubeVoteDetail::MapLazyZero(static_cast<std::size_t>(size) * sizeof(TElement), bytes, m_HugePages))
      {
        // Two slots: Reserve() allocates the new buffer before it releases
        // the old one.
        const int slot = m_Mapped[0] == nullptr || m_Mapped[0] != static_cast<void *>(const_cast<LazyZeroImageContainer *>(this)->GetBufferPointer()) ? 0 : 1;
        m_Mapped[slot] = p;
        m_MappedBytes[slot] = bytes;
        return static_cast<TElement *>(p); // fresh anonymous pages are zero
      }
    }
#endif
    return Superclass::AllocateElements(size, useDefaultConstructor);
  }

  void
  DeallocateManagedMemory() override
  {
#if ITK_TUBEVOTE_LAZY_ZERO
    void * pointer = static_cast<void *>(this->GetBufferPointer());
    for (int slot = 0; slot < 2; ++slot)
    {
      if (pointer != nullptr && pointer == m_Mapped[slot])
      {
        if (this->GetContainerManageMemory())
        {
          TubeVoteDetail::UnmapLazyZero(m_Mapped[slot], m_MappedBytes[slot]);
        }
        m_Mapped[slot] = nullptr;
        m_MappedBytes[slot] = 0;
        this->SetImportPointer(nullptr);
        this->SetCapacity(0);
        this->SetSize(0);
        return;
      }
    }
#endif
    Superclass::DeallocateManagedMemory();
  }

private:
  // Set by the (logically const) allocation, which ITK declares const.
  mutable void *      m_Mapped[2]{ nullptr, nullptr };
  mutable std::size_t m_MappedBytes[2]{ 0, 0 };
  bool                m_HugePages{ true };
};


/** \class LazyZeroAllocator
 * \brief std::allocator replacement: blocks of at least 4 MiB are lazily
 * mapped zero pages (2 MiB aligned, MADV_HUGEPAGE), as in
 * LazyZeroImageContainer; smaller blocks come from operator new. Used for the
 * per-point arrays of the vote, so that their first touch costs one fault per
 * 2 MiB instead of one per 4 KiB.
 * \ingroup TubeVoteCore */
template <typename T>
struct LazyZeroAllocator
{
  using value_type = T;
  LazyZeroAllocator() noexcept = default;
  template <typename U>
  LazyZeroAllocator(const LazyZeroAllocator<U> &) noexcept
  {}

  static constexpr std::size_t Threshold = std::size_t{ 4 } << 20;
  static constexpr std::size_t Huge = std::size_t{ 2 } << 20;

  T *
  allocate(std::size_t n)
  {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= Threshold)
    {
      std::size_t mapped = 0;
      if (void * p = TubeVoteDetail::MapLazyZero(bytes, mapped))
      {
        return static_cast<T *>(p);
      }
    }
    return static_cast<T *>(::operator new(bytes));
  }
  void
  deallocate(T * p, std::size_t n) noexcept
  {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= Threshold && ITK_TUBEVOTE_LAZY_ZERO)
    {
      // allocate() maps every block of this size; the mapping length follows
      // from the size. (A failed mapping fell back to operator new: then
      // reinterpret nothing, see MappedFlag below.)
      if (IsMapped(p))
      {
        TubeVoteDetail::UnmapLazyZero(p, (bytes + Huge - 1) / Huge * Huge);
        return;
      }
    }
    ::operator delete(p);
  }
  template <typename U>
  bool
  operator==(const LazyZeroAllocator<U> &) const noexcept
  {
    return true;
  }
  template <typename U>
  bool
  operator!=(const LazyZeroAllocator<U> &) const noexcept
  {
    return false;
  }

private:
  // Mapped blocks are 2 MiB aligned; operator new never returns 2 MiB aligned
  // blocks of this size from glibc (its large blocks start 16 bytes into a
  // page), so the alignment tells the two apart.
  static bool
  IsMapped(const T * p) noexcept
  {
    return reinterpret_cast<std::uintptr_t>(p) % Huge == 0;
  }
};

/** \class LazyZeroImageContainerFactory
 * \brief Object factory override: ImportImageContainer<SizeValueType, T>
 * becomes LazyZeroImageContainer for the common pixel types, so that the
 * images made inside ITK filters (distance maps, labels, fast marching) get
 * lazily mapped huge-page buffers too. Install it for a scope with
 * ScopedLazyZeroImageContainers.
 * \ingroup TubeVoteCore */
class LazyZeroImageContainerFactory : public ObjectFactoryBase
{
public:
  using Self = LazyZeroImageContainerFactory;
  using Superclass = ObjectFactoryBase;
  using Pointer = SmartPointer<Self>;
  itkFactorylessNewMacro(Self);
  itkTypeMacro(LazyZeroImageContainerFactory, ObjectFactoryBase);

  const char *
  GetITKSourceVersion() const override
  {
    return ITK_SOURCE_VERSION;
  }
  const char *
  GetDescription() const override
  {
    return "TubeVote: lazily mapped zero pages (huge pages) for large image buffers";
  }

protected:
  LazyZeroImageContainerFactory()
  {
    Add<uint8_t>();
    Add<int8_t>();
    Add<uint16_t>();
    Add<int16_t>();
    Add<uint32_t>();
    Add<int32_t>();
    Add<uint64_t>();
    Add<int64_t>();
    Add<float>();
    Add<double>();
  }

private:
  template <typename T>
  void
  Add()
  {
    using Base = ImportImageContainer<SizeValueType, T>;
    using Lazy = LazyZeroImageContainer<SizeValueType, T>;
    this->RegisterOverride(
      typeid(Base).name(), typeid(Lazy).name(), "lazy zero pages", true, CreateObjectFunction<Lazy>::New());
  }
};

/** While an instance lives, ITK's image buffers of the common pixel types are
 * LazyZeroImageContainer (process-wide: the factory list is global).
 * Reference counted, so nested or concurrent scopes are fine. */
class ScopedLazyZeroImageContainers
{
public:
  ScopedLazyZeroImageContainers()
  {
    std::lock_guard<std::mutex> lock(Mutex());
    if (Count()++ == 0)
    {
      Factory() = LazyZeroImageContainerFactory::New();
      ObjectFactoryBase::RegisterFactory(Factory(), ObjectFactoryBase::INSERT_AT_FRONT);
    }
  }
  ~ScopedLazyZeroImageContainers()
  {
    std::lock_guard<std::mutex> lock(Mutex());
    if (--Count() == 0)
    {
      ObjectFactoryBase::UnRegisterFactory(Factory());
      Factory() = nullptr;
      TubeVoteDetail::LazyZeroCache::Instance().Release();
    }
  }
  ScopedLazyZeroImageContainers(const ScopedLazyZeroImageContainers &) = delete;
  ScopedLazyZeroImageContainers &
  operator=(const ScopedLazyZeroImageContainers &) = delete;

private:
  static std::mutex &
  Mutex()
  {
    static std::mutex m;
    return m;
  }
  static int &
  Count()
  {
    static int c = 0;
    return c;
  }
  static LazyZeroImageContainerFactory::Pointer &
  Factory()
  {
    static LazyZeroImageContainerFactory::Pointer f;
    return f;
  }
};

/** Allocates `image` over its buffered region with all pixels zero, through a
 * LazyZeroImageContainer (see there: no serial zero-fill, lazy pages; huge
 * ones unless `hugePages` is false, for images written at scattered voxels). */
template <typename TImage>
void
AllocateLazyZero(TImage * image, bool hugePages = true)
{
  using ContainerType =
    LazyZeroImageContainer<typename TImage::PixelContainer::ElementIdentifier, typename TImage::PixelContainer::Element>;
  auto container = ContainerType::New();
  container->SetHugePages(hugePages);
  image->SetPixelContainer(container);
  image->Allocate(true);
}
} // namespace itk

#endif
