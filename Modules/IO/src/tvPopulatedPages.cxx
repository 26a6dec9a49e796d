/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvPopulatedPages.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#if defined(__linux__)
#  include <fcntl.h>
#  include <unistd.h>
#endif

namespace tubevote
{
namespace detail
{
namespace
{
#if defined(__linux__)
/** True if [first, last) lies in private anonymous mappings only. */
bool
PrivateAnonymous(std::uintptr_t first, std::uintptr_t last)
{
  std::ifstream  maps("/proc/self/maps");
  std::string    line;
  std::uintptr_t covered = first;
  while (covered < last && std::getline(maps, line))
  {
    std::istringstream fields(line);
    std::string        range, perms, offset, device;
    unsigned long long inode = 1;
    if (!(fields >> range >> perms >> offset >> device >> inode))
      return false;
    const std::size_t    dash = range.find('-');
    const std::uintptr_t lo = std::stoull(range.substr(0, dash), nullptr, 16);
    const std::uintptr_t hi = std::stoull(range.substr(dash + 1), nullptr, 16);
    if (hi <= covered || lo > covered)
      continue; // the maps are sorted: a gap before `covered` fails below
    if (perms.size() < 4 || perms[3] != 'p' || inode != 0)
      return false;
    covered = hi;
  }
  return covered >= last;
}
#endif
} // namespace

PopulatedPages::PopulatedPages(const void * begin, std::size_t bytes)
{
#if defined(__linux__)
  if (bytes == 0)
    return;
  const long pageSize = sysconf(_SC_PAGESIZE);
  if (pageSize <= 0)
    return;
  m_PageSize = static_cast<std::size_t>(pageSize);
  const auto        start = reinterpret_cast<std::uintptr_t>(begin);
  m_First = start / m_PageSize * m_PageSize;
  const std::size_t pages = (start + bytes - m_First + m_PageSize - 1) / m_PageSize;
  if (!PrivateAnonymous(m_First, m_First + pages * m_PageSize))
    return;
  const int fd = open("/proc/self/pagemap", O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return;
  m_Bits.assign((pages + 63) / 64, 0);
  constexpr std::size_t      Batch = 8192;
  std::vector<std::uint64_t> entries(Batch);
  bool                       ok = true;
  for (std::size_t done = 0; done < pages && ok;)
  {
    const std::size_t count = std::min(Batch, pages - done);
    const off_t       at = static_cast<off_t>((m_First / m_PageSize + done) * sizeof(std::uint64_t));
    const ssize_t     got = pread(fd, entries.data(), count * sizeof(std::uint64_t), at);
    ok = got == static_cast<ssize_t>(count * sizeof(std::uint64_t));
    for (std::size_t k = 0; ok && k < count; ++k)
    {
      // Bit 63: present; bit 62: swapped.
      if (entries[k] >> 62)
        m_Bits[(done + k) / 64] |= std::uint64_t{ 1 } << ((done + k) % 64);
    }
    done += count;
  }
  close(fd);
  m_All = !ok;
#else
  (void)begin;
  (void)bytes;
#endif
}

void
PopulatedPages::Copy(unsigned char * dst, const unsigned char * src, std::size_t bytes) const
{
  if (m_All)
  {
    std::memcpy(dst, src, bytes);
    return;
  }
  while (bytes > 0)
  {
    const std::size_t piece = std::min(bytes, ToPageEnd(src));
    if (MayHoldData(src))
      std::memcpy(dst, src, piece);
    else
      std::memset(dst, 0, piece);
    dst += piece;
    src += piece;
    bytes -= piece;
  }
}

bool
PopulatedPages::SkipsAny(const unsigned char * p, std::size_t bytes) const
{
  if (m_All)
    return false;
  while (bytes > 0)
  {
    if (!MayHoldData(p))
      return true;
    const std::size_t piece = std::min(bytes, ToPageEnd(p));
    p += piece;
    bytes -= piece;
  }
  return false;
}
} // namespace detail
} // namespace tubevote
