/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef tvPopulatedPages_h
#define tvPopulatedPages_h

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tubevote
{
namespace detail
{
/** \brief Which pages of a memory range may hold data: the pages a reader
 * must read.
 *
 * The maps are lazily mapped zero pages (itk::LazyZeroImageContainer), of
 * which the rays write a few percent. A page never written reads as zero,
 * but reading it is not free: where the kernel maps no shared zero page
 * (a VM booted with pvm_no_zero_page, as our 2-core machines are) each read
 * fault allocates a page, and a writer that scans a 446 MB map makes all of
 * it resident. Linux's /proc/self/pagemap says, per page, whether it is
 * present or swapped; a page that is neither, in a private anonymous
 * mapping (/proc/self/maps: "p", no inode), was never written and is zero.
 * Every other page, and every page where /proc is not readable or the range
 * is not private anonymous memory, counts as populated, so the answer is
 * always safe: at worst everything is read. Taken once the range's writes
 * are done (a page written later may be missed). */
class PopulatedPages
{
public:
  PopulatedPages(const void * begin, std::size_t bytes);

  /** False only if the page holding `p` (in the range) is known to be zero. */
  bool
  MayHoldData(const unsigned char * p) const
  {
    if (m_All)
      return true;
    const std::size_t page = (reinterpret_cast<std::uintptr_t>(p) - m_First) / m_PageSize;
    return (m_Bits[page / 64] >> (page % 64)) & 1u;
  }

  /** Bytes from `p` to the end of its page. */
  std::size_t
  ToPageEnd(const unsigned char * p) const
  {
    return m_PageSize - reinterpret_cast<std::uintptr_t>(p) % m_PageSize;
  }

  /** Bytes from the start of its page to `p`. */
  std::size_t
  FromPageStart(const unsigned char * p) const
  {
    return reinterpret_cast<std::uintptr_t>(p) % m_PageSize;
  }

  /** True if every page of the range may hold data (nothing to skip). */
  bool
  All() const
  {
    return m_All;
  }

  /** Copies `bytes` from `src` to `dst`, with zeros for the pages known to
   * be zero (never read). */
  void
  Copy(unsigned char * dst, const unsigned char * src, std::size_t bytes) const;

  /** True if [p, p + bytes) has a page that is known to be zero. */
  bool
  SkipsAny(const unsigned char * p, std::size_t bytes) const;

private:
  std::uintptr_t             m_First{ 0 }; // the first page's address
  std::size_t                m_PageSize{ 4096 };
  std::vector<std::uint64_t> m_Bits; // 1: present or swapped
  bool                       m_All{ true };
};
} // namespace detail
} // namespace tubevote

#endif
