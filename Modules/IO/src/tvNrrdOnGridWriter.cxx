/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvNrrdOnGridWriter.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"

#include "itkMultiThreaderBase.h"
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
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
 * as well as the default level, several times faster. */
constexpr int compressionLevel = 1;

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
                                : deflateInit2(&m_Stream, compressionLevel, Z_DEFLATED, -MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
    if (started != Z_OK)
    {
      throw InputError(path, "cannot write image: zlib could not start");
    }
    m_Ready = true;
    out.Bytes.resize(deflateBound(&m_Stream, size) + 16);
    m_Stream.next_in = const_cast<Bytef *>(data);
    m_Stream.avail_in = static_cast<uInt>(size); // at most a slice: under 2 GB (Check)
    m_Stream.next_out = out.Bytes.data();
    m_Stream.avail_out = static_cast<uInt>(out.Bytes.size());
    const int  status = deflate(&m_Stream, Z_SYNC_FLUSH);
    const bool complete = status == Z_OK && m_Stream.avail_in == 0 && m_Stream.avail_out > 0;
    out.Bytes.resize(out.Bytes.size() - m_Stream.avail_out);
    if (!complete)
    {
      throw InputError(path, "cannot write image: zlib failed on a slice");
    }
    out.Crc = crc32(0L, data, static_cast<uInt>(size));
  }

private:
  z_stream m_Stream{};
  bool     m_Ready{ false };
};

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
    << ")\n\n";
  return h.str();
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
}
} // namespace

bool
IsNrrdPath(const std::string & path)
{
  return detail::LowerExtension(path) == ".nrrd";
}

void
WriteNrrdOnGrid(const NrrdOnGrid & nrrd, const std::string & path)
{
  Check(nrrd, path);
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
  const std::size_t boxSliceBytes = boxRowBytes * nrrd.BoxSize[1];
  const std::size_t spanBytes = (nrrd.BoxSize[1] - 1) * rowBytes + boxRowBytes;
  const std::size_t before = nrrd.BoxStart[1] * rowBytes + nrrd.BoxStart[0] * bpp; // in a slice, before the span
  const std::size_t boxEnd = nrrd.BoxStart[2] + nrrd.BoxSize[2];

  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file)
  {
    throw InputError(path, "cannot write image: cannot open the file for writing");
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
            buffer.assign(spanBytes, 0);
            const unsigned char * src = box + (z + k - nrrd.BoxStart[2]) * boxSliceBytes;
            for (std::size_t y = 0; y < nrrd.BoxSize[1]; ++y)
            {
              std::memcpy(buffer.data() + y * rowBytes, src + y * boxRowBytes, boxRowBytes);
            }
            deflaters[unit].Compress(buffer.data(), spanBytes, spans[k], path);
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
    throw InputError(path, "cannot write image: write failed (disk full?)");
  }
}
} // namespace tubevote
