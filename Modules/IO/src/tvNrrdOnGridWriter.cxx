/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvNrrdOnGridWriter.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"
#include "tvPopulatedPages.h"
#include "tvWriteError.h"

#include "itkMultiThreaderBase.h"
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

namespace tubevote
{
namespace
{
/** One z slice, compressed: raw deflate blocks ending on a byte boundary
 * (sync flush, not final), so that segments concatenate into one stream. */
struct Segment
{
  std::vector<unsigned char> Bytes;
  uLong                      Crc{ 0 };
};

/** Level 1: the maps are mostly zero, and level 1 compresses them nearly
 * as well as the default level, several times faster. Strategy Z_RLE
 * (matches at distance 1 only, no hash chains): on the maps of the 100k-face
 * benchmark it is as fast as the default strategy and the files are 25 %
 * (accumulation) to 60 % (confidence, radius) smaller: their runs are of
 * one value, and the default strategy's level-1 hash misses many of them. */
constexpr int compressionLevel = 1;

/** Index of the first (last, if \a last) nonzero byte of [data, data +
 * size), or size if all are zero. Word at a time: most rows are empty. */
std::size_t
NonzeroByte(const unsigned char * data, std::size_t size, bool last)
{
  constexpr std::size_t word = sizeof(std::uint64_t);
  if (!last)
  {
    std::size_t i = 0;
    // 64 bytes at a time (the compiler vectorises the OR), then words.
    for (; i + 8 * word <= size; i += 8 * word)
    {
      std::uint64_t w[8];
      std::memcpy(w, data + i, sizeof(w));
      if ((w[0] | w[1] | w[2] | w[3] | w[4] | w[5] | w[6] | w[7]) != 0)
      {
        break;
      }
    }
    for (; i + word <= size; i += word)
    {
      std::uint64_t w;
      std::memcpy(&w, data + i, word);
      if (w != 0)
      {
        break;
      }
    }
    for (; i < size; ++i)
    {
      if (data[i] != 0)
      {
        return i;
      }
    }
    return size;
  }
  std::size_t i = size;
  for (; i >= word; i -= word)
  {
    std::uint64_t w;
    std::memcpy(&w, data + i - word, word);
    if (w != 0)
    {
      break;
    }
  }
  for (; i > 0; --i)
  {
    if (data[i - 1] != 0)
    {
      return i - 1;
    }
  }
  return size;
}

/** NonzeroByte without reading the pages known to be zero. */
std::size_t
NonzeroByteIn(const detail::PopulatedPages & pages, const unsigned char * data, std::size_t size, bool last)
{
  if (pages.All())
  {
    return NonzeroByte(data, size, last);
  }
  if (!last)
  {
    for (std::size_t i = 0; i < size;)
    {
      const std::size_t piece = std::min(size - i, pages.ToPageEnd(data + i));
      if (pages.MayHoldData(data + i))
      {
        const std::size_t k = NonzeroByte(data + i, piece, false);
        if (k != piece)
        {
          return i + k;
        }
      }
      i += piece;
    }
    return size;
  }
  for (std::size_t end = size; end > 0;)
  {
    const std::size_t piece = std::min(end, pages.FromPageStart(data + end - 1) + 1);
    if (pages.MayHoldData(data + end - 1))
    {
      const std::size_t k = NonzeroByte(data + end - piece, piece, true);
      if (k != piece)
      {
        return end - piece + k;
      }
    }
    end -= piece;
  }
  return size;
}

/** CRC-32 of [data, data + size): 4 KiB chunks that are all zero are
 * combined from the CRC of a zero chunk (crc32_combine) instead of being
 * read byte by byte. The maps are mostly zero, and the CRC was as costly as
 * the compression. */
uLong
Crc32SkippingZeros(const unsigned char * data, std::size_t size)
{
  constexpr std::size_t chunk = 4096;
  static const uLong    zeroChunkCrc = [] {
    const std::vector<unsigned char> zeros(chunk, 0);
    return crc32(0L, zeros.data(), static_cast<uInt>(chunk));
  }();
  uLong       crc = crc32(0L, Z_NULL, 0);
  std::size_t i = 0;
  for (; i + chunk <= size; i += chunk)
  {
    const bool zero = NonzeroByte(data + i, chunk, false) == chunk;
    crc = zero ? crc32_combine(crc, zeroChunkCrc, static_cast<z_off_t>(chunk))
               : crc32(crc, data + i, static_cast<uInt>(chunk));
  }
  return crc32(crc, data + i, static_cast<uInt>(size - i));
}

/** A raw deflate stream, set up once and reset for each segment:
 * deflateReset() is deflateEnd() then deflateInit() without freeing and
 * reallocating the state (about 270 KiB), so the segments of a map do not
 * churn the allocator, and a reset stream writes the same bytes as a new
 * one. */
class Deflater
{
public:
  Deflater() = default;
  Deflater(const Deflater &) = delete;
  Deflater &
  operator=(const Deflater &) = delete;
  ~Deflater()
  {
    if (m_Ready)
    {
      deflateEnd(&m_Stream);
    }
  }

  /** Compresses \a size bytes as an independent segment into \a out. */
  void
  Compress(const unsigned char * data, std::size_t size, Segment & out, const std::string & path)
  {
    const int started = m_Ready ? deflateReset(&m_Stream)
                                : deflateInit2(&m_Stream, compressionLevel, Z_DEFLATED, -MAX_WBITS, 8, Z_RLE);
    if (started != Z_OK)
    {
      throw InputError(path, "cannot write image: zlib could not start");
    }
    m_Ready = true;
    // Deflated into this deflater's own buffer, kept from segment to
    // segment and not cleared, then copied out at its compressed size: a
    // segment's vector sized to the bound would be zero-filled, about the
    // input's size, for output often a hundredth of it.
    const std::size_t bound = deflateBound(&m_Stream, size) + 16;
    if (m_Capacity < bound)
    {
      m_Buffer.reset(new unsigned char[bound]);
      m_Capacity = bound;
    }
    m_Stream.next_in = const_cast<Bytef *>(data);
    m_Stream.avail_in = static_cast<uInt>(size); // at most a slice: under 2 GB (Check)
    m_Stream.next_out = m_Buffer.get();
    m_Stream.avail_out = static_cast<uInt>(bound);
    const int  status = deflate(&m_Stream, Z_SYNC_FLUSH);
    const bool complete = status == Z_OK && m_Stream.avail_in == 0 && m_Stream.avail_out > 0;
    if (!complete)
    {
      throw InputError(path, "cannot write image: zlib failed on a slice");
    }
    out.Bytes.assign(m_Buffer.get(), m_Buffer.get() + (bound - m_Stream.avail_out));
    out.Crc = Crc32SkippingZeros(data, size);
  }

private:
  z_stream                         m_Stream{};
  bool                             m_Ready{ false };
  std::unique_ptr<unsigned char[]> m_Buffer;
  std::size_t                      m_Capacity{ 0 };
};

/** Compressed zero runs of 1 KiB x 2^k bytes, k = 0..8, each an
 * independent segment: a run of whole zero chunks inside a span is written
 * as copies of these rather than compressed again. */
class ZeroPieces
{
public:
  static constexpr std::size_t Chunk = 1024;
  static constexpr unsigned    Count = 9;

  ZeroPieces(Deflater & deflater, const std::string & path)
  {
    const std::vector<unsigned char> zeros(Chunk << (Count - 1), 0);
    for (unsigned k = 0; k < Count; ++k)
    {
      deflater.Compress(zeros.data(), Chunk << k, m_Pieces[k], path);
    }
  }

  /** Appends `bytes` zeros (a multiple of Chunk) to `out`, largest pieces
   * first. */
  void
  Append(std::size_t bytes, Segment & out) const
  {
    for (unsigned k = Count; k-- > 0;)
    {
      const std::size_t size = Chunk << k;
      for (; bytes >= size; bytes -= size)
      {
        out.Bytes.insert(out.Bytes.end(), m_Pieces[k].Bytes.begin(), m_Pieces[k].Bytes.end());
        out.Crc = crc32_combine(out.Crc, m_Pieces[k].Crc, static_cast<z_off_t>(size));
      }
    }
  }

private:
  std::array<Segment, Count> m_Pieces;
};

/** Compresses [data, data + size) into `out` as one segment made of
 * several: the stretches that hold nonzero bytes are deflated, and the runs
 * of at least 4 whole zero chunks (4 KiB) between them are copied from
 * `zeros`. A map's span is mostly zero between the few rows the rays
 * reached; deflating those zeros was most of the map writing. `piece` is
 * scratch. The bytes decompress to the input whatever the split. */
void
CompressSkippingZeros(Deflater &                     deflater,
                      const ZeroPieces &             zeros,
                      const detail::PopulatedPages & pages,
                      const unsigned char *          data,
                      std::size_t                    size,
                      Segment &                      out,
                      Segment &                      piece,
                      std::vector<unsigned char> &   scratch,
                      const std::string &            path)
{
  constexpr std::size_t chunk = ZeroPieces::Chunk;
  constexpr std::size_t minimumRun = 4 * chunk;
  out.Bytes.clear();
  out.Crc = crc32(0L, Z_NULL, 0);
  auto deflateStretch = [&](std::size_t begin, std::size_t end) {
    if (end > begin)
    {
      const unsigned char * bytes = data + begin;
      if (pages.SkipsAny(bytes, end - begin))
      {
        // Zeros for the pages never written, without reading them.
        scratch.resize(end - begin);
        pages.Copy(scratch.data(), bytes, end - begin);
        bytes = scratch.data();
      }
      deflater.Compress(bytes, end - begin, piece, path);
      out.Bytes.insert(out.Bytes.end(), piece.Bytes.begin(), piece.Bytes.end());
      out.Crc = crc32_combine(out.Crc, piece.Crc, static_cast<z_off_t>(end - begin));
    }
  };
  std::size_t start = 0; // of the stretch not yet written
  std::size_t i = 0;
  while (i + chunk <= size)
  {
    if (NonzeroByteIn(pages, data + i, chunk, false) != chunk)
    {
      i += chunk;
      continue;
    }
    std::size_t j = i + chunk;
    while (j + chunk <= size && NonzeroByteIn(pages, data + j, chunk, false) == chunk)
    {
      j += chunk;
    }
    if (j - i >= minimumRun)
    {
      deflateStretch(start, i);
      zeros.Append(j - i, out);
      start = j;
    }
    i = j;
  }
  deflateStretch(start, size);
}

/** A double as NrrdImageIO writes it: 17 significant digits, which read
 * back as the same double. */
std::string
Number(double v)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

std::string
Header(const NrrdOnGrid & nrrd)
{
  const std::uint16_t one = 1;
  unsigned char       first = 0;
  std::memcpy(&first, &one, 1);
  std::ostringstream h;
  h << "NRRD0004\n"
    << "# Complete NRRD file format specification at:\n"
    << "# http://teem.sourceforge.net/nrrd/format.html\n"
    << "type: " << nrrd.TypeName << "\n"
    << "dimension: 3\n"
    << "space: left-posterior-superior\n"
    << "sizes: " << nrrd.GridSize[0] << " " << nrrd.GridSize[1] << " " << nrrd.GridSize[2] << "\n"
    << "space directions:";
  // Axis i of the grid in physical space: column i of the direction matrix
  // times the spacing along i.
  for (unsigned int i = 0; i < 3; ++i)
  {
    h << " (" << Number(nrrd.Direction[0][i] * nrrd.Spacing[i]) << "," << Number(nrrd.Direction[1][i] * nrrd.Spacing[i])
      << "," << Number(nrrd.Direction[2][i] * nrrd.Spacing[i]) << ")";
  }
  h << "\n"
    << "kinds: domain domain domain\n"
    << "endian: " << (first == 1 ? "little" : "big") << "\n"
    << "encoding: gzip\n"
    << "space origin: (" << Number(nrrd.Origin[0]) << "," << Number(nrrd.Origin[1]) << "," << Number(nrrd.Origin[2])
    << ")\n";
  if (!nrrd.RunId.empty())
    h << "tubevote_run_id:=" << nrrd.RunId << "\n"; // a NRRD key/value pair (tvRunRecord.h)
  h << "\n";
  return h.str();
}

/** Bytes between the box's rows and between its slices (BoxPitch, or packed
 * where 0). */
std::array<std::size_t, 2>
Pitches(const NrrdOnGrid & nrrd)
{
  const std::size_t rowPitch = nrrd.BoxPitch[0] > 0 ? nrrd.BoxPitch[0] : nrrd.BoxSize[0] * nrrd.BytesPerPixel;
  return { { rowPitch, nrrd.BoxPitch[1] > 0 ? nrrd.BoxPitch[1] : rowPitch * nrrd.BoxSize[1] } };
}

void
Check(const NrrdOnGrid & nrrd, const std::string & path)
{
  if (nrrd.BytesPerPixel == 0 || nrrd.TypeName.empty() || nrrd.BoxPixels == nullptr)
  {
    throw InputError(path, "cannot write image: no pixel type or no pixels");
  }
  for (unsigned int i = 0; i < 3; ++i)
  {
    if (nrrd.GridSize[i] == 0 || nrrd.BoxSize[i] == 0 || nrrd.BoxStart[i] > nrrd.GridSize[i] ||
        nrrd.BoxSize[i] > nrrd.GridSize[i] - nrrd.BoxStart[i])
    {
      throw InputError(path, "cannot write image: the map's box does not lie inside the grid");
    }
    if (!(nrrd.Spacing[i] > 0.0) || std::abs(nrrd.BoxSpacing[i] - nrrd.Spacing[i]) > 1e-6 * nrrd.Spacing[i])
    {
      throw InputError(path, "cannot write image: the map's spacing differs from the grid's");
    }
  }
  if (nrrd.GridSize[0] * nrrd.GridSize[1] * nrrd.BytesPerPixel > (std::size_t{ 1 } << 31))
  {
    throw InputError(path, "cannot write image: a slice of the grid is over 2 GB");
  }
  const auto pitch = Pitches(nrrd);
  if (pitch[0] < nrrd.BoxSize[0] * nrrd.BytesPerPixel || pitch[1] < pitch[0] * nrrd.BoxSize[1])
  {
    throw InputError(path, "cannot write image: the box's rows or slices overlap (pitch too small)");
  }
}

/** The same file, with the box shrunk to the bounding box of its nonzero
 * pixels (a one-voxel box at its start if all are zero). Parallel over z
 * slices; the result does not depend on the threads. */
NrrdOnGrid
ShrinkToNonzero(const NrrdOnGrid & nrrd, const detail::PopulatedPages & pages)
{
  const std::size_t bpp = nrrd.BytesPerPixel;
  const auto        pitch = Pitches(nrrd);
  const std::size_t rowPitch = pitch[0];
  const std::size_t slicePitch = pitch[1];
  const auto *      box = static_cast<const unsigned char *>(nrrd.BoxPixels);
  struct Extent
  {
    std::size_t lo[2]{ std::numeric_limits<std::size_t>::max(), std::numeric_limits<std::size_t>::max() };
    std::size_t hi[2]{ 0, 0 };
    bool        any{ false };
  };
  std::vector<Extent> slices(nrrd.BoxSize[2]);
  auto                threader = itk::MultiThreaderBase::New();
  threader->ParallelizeArray(
    0,
    nrrd.BoxSize[2],
    [&](itk::SizeValueType z) {
      Extent & e = slices[z];
      for (std::size_t y = 0; y < nrrd.BoxSize[1]; ++y)
      {
        const unsigned char * row = box + z * slicePitch + y * rowPitch;
        const std::size_t     rowBytes = nrrd.BoxSize[0] * bpp;
        const std::size_t     first = NonzeroByteIn(pages, row, rowBytes, false);
        if (first == rowBytes)
        {
          continue;
        }
        const std::size_t lastByte = NonzeroByteIn(pages, row, rowBytes, true);
        e.any = true;
        e.lo[0] = std::min(e.lo[0], first / bpp);
        e.hi[0] = std::max(e.hi[0], lastByte / bpp);
        e.lo[1] = std::min(e.lo[1], y);
        e.hi[1] = std::max(e.hi[1], y);
      }
    },
    nullptr);
  std::size_t lo[3] = { std::numeric_limits<std::size_t>::max(), std::numeric_limits<std::size_t>::max(),
                        std::numeric_limits<std::size_t>::max() };
  std::size_t hi[3] = { 0, 0, 0 };
  for (std::size_t z = 0; z < slices.size(); ++z)
  {
    if (!slices[z].any)
    {
      continue;
    }
    for (unsigned int k = 0; k < 2; ++k)
    {
      lo[k] = std::min(lo[k], slices[z].lo[k]);
      hi[k] = std::max(hi[k], slices[z].hi[k]);
    }
    lo[2] = std::min(lo[2], z);
    hi[2] = z;
  }
  NrrdOnGrid shrunk = nrrd;
  if (lo[2] == std::numeric_limits<std::size_t>::max()) // all zero
  {
    lo[0] = lo[1] = lo[2] = 0;
    hi[0] = hi[1] = hi[2] = 0;
  }
  for (unsigned int k = 0; k < 3; ++k)
  {
    shrunk.BoxStart[k] = nrrd.BoxStart[k] + lo[k];
    shrunk.BoxSize[k] = hi[k] - lo[k] + 1;
  }
  shrunk.BoxPixels = box + lo[2] * slicePitch + lo[1] * rowPitch + lo[0] * bpp;
  shrunk.BoxPitch = { { rowPitch, slicePitch } };
  return shrunk;
}
} // namespace

bool
IsNrrdPath(const std::string & path)
{
  return detail::LowerExtension(path) == ".nrrd";
}

void
WriteNrrdOnGrid(const NrrdOnGrid & input, const std::string & path)
{
  Check(input, path);
  // The pages of the box that were never written are zero and not read.
  const auto                     inputPitch = Pitches(input);
  const detail::PopulatedPages   pages(input.BoxPixels, (input.BoxSize[2] - 1) * inputPitch[1] +
                                                        (input.BoxSize[1] - 1) * inputPitch[0] +
                                                        input.BoxSize[0] * input.BytesPerPixel);
  const detail::PopulatedPages   heap(nullptr, 0); // a buffer of this writer's: all read
  const NrrdOnGrid nrrd = ShrinkToNonzero(input, pages);
  // The uncompressed stream: the grid, x fastest. It is a zero run, then
  // for each z slice of the box its span (from its first box row to its
  // last, zero between the rows), with a zero run between two spans and
  // after the last. Spans are assembled and compressed, in parallel; a zero
  // run is written as copies of one compressed zero block plus one short
  // segment for the remainder, so zeros are never in memory nor compressed
  // more than once.
  const std::size_t bpp = nrrd.BytesPerPixel;
  const std::size_t rowBytes = nrrd.GridSize[0] * bpp;
  const std::size_t sliceBytes = rowBytes * nrrd.GridSize[1];
  const std::size_t boxRowBytes = nrrd.BoxSize[0] * bpp;
  const auto *      box = static_cast<const unsigned char *>(nrrd.BoxPixels);
  const std::size_t boxRowPitch = nrrd.BoxPitch[0];   // set by ShrinkToNonzero
  const std::size_t boxSlicePitch = nrrd.BoxPitch[1];
  const std::size_t spanBytes = (nrrd.BoxSize[1] - 1) * rowBytes + boxRowBytes;
  const std::size_t before = nrrd.BoxStart[1] * rowBytes + nrrd.BoxStart[0] * bpp; // in a slice, before the span
  const std::size_t boxEnd = nrrd.BoxStart[2] + nrrd.BoxSize[2];

  errno = 0;
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file)
  {
    ThrowWriteError(path, errno, "cannot open the file for writing");
  }
  const std::string header = Header(nrrd);
  file.write(header.data(), static_cast<std::streamsize>(header.size()));
  // gzip member header (RFC 1952): deflate, no name, no time, Unix.
  const unsigned char gzipHeader[10] = { 0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3 };
  file.write(reinterpret_cast<const char *>(gzipHeader), sizeof(gzipHeader));
  uLong crc = crc32(0L, Z_NULL, 0);
  auto  writeSegment = [&](const Segment & segment, std::size_t uncompressedBytes) {
    file.write(reinterpret_cast<const char *>(segment.Bytes.data()), static_cast<std::streamsize>(segment.Bytes.size()));
    crc = crc32_combine(crc, segment.Crc, static_cast<z_off_t>(uncompressedBytes));
  };

  constexpr std::size_t            zeroBlockBytes = std::size_t{ 1 } << 18;
  const std::vector<unsigned char> zeros(zeroBlockBytes, 0);
  Segment                          zeroBlock, zeroTail;
  std::size_t                      zeroTailBytes = 0;
  Deflater                         deflater; // this thread's
  deflater.Compress(zeros.data(), zeroBlockBytes, zeroBlock, path);
  auto writeZeros = [&](std::size_t bytes) {
    for (; bytes >= zeroBlockBytes; bytes -= zeroBlockBytes)
    {
      writeSegment(zeroBlock, zeroBlockBytes);
    }
    if (bytes > 0)
    {
      if (bytes != zeroTailBytes) // the runs between spans all have one length
      {
        deflater.Compress(zeros.data(), bytes, zeroTail, path);
        zeroTailBytes = bytes;
      }
      writeSegment(zeroTail, bytes);
    }
  };

  // The spans, in batches of a few per work unit so that only a batch of
  // compressed spans is held at once. Work unit u handles spans u, u +
  // units, ... in a buffer of its own; a span's bytes depend on the span
  // alone, not on which unit compressed it.
  auto               threader = itk::MultiThreaderBase::New();
  const unsigned int units = std::max(1u, threader->GetNumberOfWorkUnits());
  const std::size_t  batch = 4 * static_cast<std::size_t>(units);
  std::vector<Segment>                    spans(batch);
  std::vector<std::vector<unsigned char>> buffers(units);
  std::vector<Deflater>                   deflaters(units);
  std::vector<Segment>                    pieces(units);
  std::vector<std::vector<unsigned char>> scratch(units);
  const ZeroPieces                        zeroPieces(deflater, path);

  writeZeros(nrrd.BoxStart[2] * sliceBytes + before);
  for (std::size_t z = nrrd.BoxStart[2]; z < boxEnd; z += batch)
  {
    const std::size_t               count = std::min(batch, boxEnd - z);
    std::vector<std::exception_ptr> errors(units);
    threader->SetNumberOfWorkUnits(units);
    threader->ParallelizeArray(
      0,
      units,
      [&](itk::SizeValueType unit) {
        try
        {
          auto & buffer = buffers[unit];
          for (std::size_t k = unit; k < count; k += units)
          {
            const unsigned char * src = box + (z + k - nrrd.BoxStart[2]) * boxSlicePitch;
            if (boxRowPitch == rowBytes && boxRowBytes == rowBytes)
            {
              // Whole grid rows, contiguous: the span is in the box already.
              CompressSkippingZeros(deflaters[unit], zeroPieces, pages, src, spanBytes, spans[k], pieces[unit],
                                    scratch[unit], path);
              continue;
            }
            buffer.assign(spanBytes, 0);
            for (std::size_t y = 0; y < nrrd.BoxSize[1]; ++y)
            {
              pages.Copy(buffer.data() + y * rowBytes, src + y * boxRowPitch, boxRowBytes);
            }
            CompressSkippingZeros(deflaters[unit], zeroPieces, heap, buffer.data(), spanBytes, spans[k], pieces[unit],
                                  scratch[unit], path);
          }
        }
        catch (...)
        {
          errors[unit] = std::current_exception(); // rethrown below, in this thread
        }
      },
      nullptr);
    for (const auto & error : errors)
    {
      if (error)
      {
        std::rethrow_exception(error);
      }
    }
    for (std::size_t k = 0; k < count; ++k)
    {
      writeSegment(spans[k], spanBytes);
      const bool last = z + k + 1 == boxEnd;
      writeZeros(last ? sliceBytes - before - spanBytes + (nrrd.GridSize[2] - boxEnd) * sliceBytes
                      : sliceBytes - spanBytes);
    }
  }

  // The final block (empty, BFINAL set, fixed Huffman: 0x03 0x00), then the
  // gzip trailer: CRC-32 and the length modulo 2^32, little-endian.
  const std::uint64_t total = static_cast<std::uint64_t>(sliceBytes) * nrrd.GridSize[2];
  unsigned char       trailer[10] = { 0x03, 0x00 };
  for (int b = 0; b < 4; ++b)
  {
    trailer[2 + b] = static_cast<unsigned char>((crc >> (8 * b)) & 0xff);
    trailer[6 + b] = static_cast<unsigned char>((total >> (8 * b)) & 0xff);
  }
  file.write(reinterpret_cast<const char *>(trailer), sizeof(trailer));
  file.close();
  if (!file)
  {
    ThrowWriteError(path, errno, "the image write failed");
  }
}
} // namespace tubevote
