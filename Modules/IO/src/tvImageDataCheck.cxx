/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvImageDataCheck.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"

#include <vnl/algo/vnl_determinant.h>
#include <vnl/vnl_matrix.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace tubevote
{
namespace detail
{
namespace
{
namespace fs = std::filesystem;

/** Where the image data of a file lies. */
struct DataLocation
{
  std::string    File;                  ///< the file holding the data
  std::uintmax_t Offset{ 0 };           ///< its bytes before the data (or before the stream)
  std::uint64_t  SkipInStream{ 0 };     ///< inflated bytes before the data (.nii.gz header, NRRD byte skip)
  bool           Compressed{ false };   ///< a gzip or zlib stream
  bool           FromEnd{ false };      ///< raw data at the end of the file (NRRD byte skip -1, MetaIO HeaderSize -1)
  bool           Checked{ true };       ///< false: multi-file or text data, left to ITK
};

/** The header's byte count of the image data, overflow-checked. */
std::uint64_t
ExpectedBytes(const std::string & path, const itk::ImageIOBase & io)
{
  std::uint64_t bytes = io.GetComponentSize();
  bool          overflow = __builtin_mul_overflow(bytes, static_cast<std::uint64_t>(io.GetNumberOfComponents()), &bytes);
  for (unsigned int i = 0; i < io.GetNumberOfDimensions(); ++i)
  {
    if (io.GetDimensions(i) == 0)
    {
      throw InputError(path, "the header gives axis " + std::to_string(i) + " a size of 0: a corrupt header");
    }
    overflow = overflow || __builtin_mul_overflow(bytes, static_cast<std::uint64_t>(io.GetDimensions(i)), &bytes);
  }
  if (overflow || bytes > (std::uint64_t{ 1 } << 60))
  {
    throw InputError(path, "the header's image size overflows (more than 2^60 bytes): a corrupt header");
  }
  return bytes;
}

/** The first bytes of `file` (its text header), at most 1 MiB. */
std::string
ReadHead(const std::string & file)
{
  std::ifstream in(file, std::ios::binary);
  std::string   head(1 << 20, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return head;
}

/** `text` without leading and trailing blanks. */
std::string
Trim(const std::string & text)
{
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos)
  {
    return {};
  }
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

/** `value` in the shortest usual form: 0, 1.5, nan, inf, 1e+12. */
std::string
Number(double value)
{
  std::ostringstream out;
  out << value;
  return out.str();
}

/** True when `text` ends with `suffix`. */
bool
EndsWith(const std::string & text, const std::string & suffix)
{
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/** Lower-case copy of `text`. */
std::string
Lower(std::string text)
{
  for (char & c : text)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return text;
}

/** The line of `text` that starts at `position` (without its '\n'); moves
 * `position` to the next line. */
std::string
NextLine(const std::string & text, std::size_t & position)
{
  const std::size_t end = text.find('\n', position);
  const std::string line = text.substr(position, end == std::string::npos ? std::string::npos : end - position);
  position = end == std::string::npos ? text.size() : end + 1;
  return line;
}

/** A detached data file named in the header of `path`, relative to it. */
std::string
Beside(const std::string & path, const std::string & name)
{
  const fs::path p(name);
  return p.is_absolute() ? name : (fs::path(path).parent_path() / p).string();
}

// ITK's MetaImageIO and NrrdImageIO do not expose where the data starts (the
// end of the text header), nor the name of a detached data file, nor the
// encoding, so the two text headers are scanned here for those fields only;
// everything else comes from ITK's ImageIO.

/** One "Key = Value" field of a MetaImage header, as MetaIO reads it. */
struct MetaField
{
  std::string Key;            ///< up to its first NUL, trailing blanks trimmed
  std::string Value;          ///< the rest of the line after the separator
  bool        HasValue{ true }; ///< false: the file ended before a separator
  std::size_t End{ 0 };       ///< offset after the value's line
};

/** The header fields of a MetaImage up to ElementDataFile (included), read
 * as MetaIO's MET_Read reads them, character by character: blanks and line
 * ends before a key are skipped; a key ends at '=', ':' or a line end (at
 * most 500 characters, else MetaIO stops); then the value is found by
 * skipping to the next '=' or ':' -- on a later line if the key's line has
 * none, which swallows that line's key -- and the blanks and line ends after
 * it, and is the rest of that line. Keys compare exactly (strcmp). Our
 * checks must see the header as MetaIO does: a pre-check that read lines
 * took the first "ElementDataFile =" line for the end of a header that
 * MetaIO read further (the sixth tvFuzzVolumeReader finding). */
std::vector<MetaField>
ReadMetaFields(const std::string & head)
{
  std::vector<MetaField> fields;
  const std::size_t      size = head.size();
  std::size_t            p = 0;
  const auto             separator = [](char c) { return c == '=' || c == ':'; };
  const auto             space = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
  while (p < size)
  {
    while (p < size && !separator(head[p]) && space(head[p]))
      ++p;
    std::string key;
    while (p < size && !separator(head[p]) && head[p] != '\n' && key.size() < 500)
      key.push_back(head[p++]);
    if (p >= size || key.size() >= 500)
      break;
    key = key.substr(0, key.find('\0'));
    while (!key.empty() && (key.back() == ' ' || key.back() == '\t'))
      key.pop_back();
    MetaField field;
    field.Key = key;
    // MET_SkipToVal: to the separator, then past separators and blanks.
    while (p < size && !separator(head[p]))
      ++p;
    while (p < size && (separator(head[p]) || space(head[p])))
      ++p;
    if (p >= size)
    {
      field.HasValue = false;
      field.End = size;
      fields.push_back(field);
      break;
    }
    const std::size_t eol = head.find('\n', p);
    field.Value = head.substr(p, eol == std::string::npos ? std::string::npos : eol - p);
    field.End = eol == std::string::npos ? size : eol + 1;
    p = field.End;
    fields.push_back(field);
    if (key == "ElementDataFile")
      break;
  }
  return fields;
}

/** MetaIO's reading of a boolean field: true if it starts with T, t or 1. */
bool
MetaTrue(const std::string & value)
{
  const std::string v = Trim(value);
  return !v.empty() && (v[0] == 'T' || v[0] == 't' || v[0] == '1');
}

/** MetaImage: the fields up to ElementDataFile, which MetaIO always writes
 * last; LOCAL data starts right after that line. */
DataLocation
LocateMetaImageData(const std::string & path)
{
  DataLocation where;
  where.File = path;
  long long headerSize = 0;
  for (const MetaField & field : ReadMetaFields(ReadHead(path)))
  {
    const std::string value = Trim(field.Value);
    if (field.Key == "CompressedData")
    {
      where.Compressed = MetaTrue(value);
    }
    else if (field.Key == "HeaderSize")
    {
      headerSize = std::atoll(value.c_str());
    }
    else if (field.Key == "ElementDataFile")
    {
      if (Lower(value) == "local")
      {
        where.Offset = field.End;
      }
      else if (Lower(value).rfind("list", 0) == 0 || value.find('%') != std::string::npos)
      {
        where.Checked = false;
      }
      else
      {
        where.File = Beside(path, value);
        where.FromEnd = headerSize < 0 && !where.Compressed;
        where.Offset = headerSize > 0 ? static_cast<std::uintmax_t>(headerSize) : 0;
      }
      return where;
    }
  }
  where.Checked = false; // no ElementDataFile: MetaIO refused the header already
  return where;
}

} // namespace

void
CheckMetaImageHeaderText(const std::string & path)
{
  const std::string extension = Lower(fs::path(path).extension().string());
  if (extension != ".mha" && extension != ".mhd")
  {
    return;
  }
  const std::string head = ReadHead(path);
  for (const MetaField & field : ReadMetaFields(head))
  {
    if (field.Key.size() >= 255)
    {
      throw InputError(path, "a MetaImage header line has a " + std::to_string(field.Key.size()) +
                               "-character key (at most 254): the header is damaged");
    }
    if (field.Key == "NDims")
    {
      // MetaIO loops without end on a negative NDims (fuzzing finding 5),
      // and ITK images have at most 10 dimensions here anyway.
      const std::string value = Trim(field.Value);
      char *            stop = nullptr;
      const double      dims = std::strtod(value.c_str(), &stop);
      if (!field.HasValue || stop == value.c_str() || !(dims >= 1.0 && dims < 11.0))
      {
        throw InputError(path, "the MetaImage header gives NDims = " + value.substr(0, 40) +
                                 " (1 to 10 is needed): the header is damaged");
      }
    }
    if (field.Key == "ElementDataFile")
    {
      if (!field.HasValue || Trim(field.Value).empty())
      {
        throw InputError(path, "the MetaImage header's ElementDataFile has no value: the header is damaged");
      }
      return;
    }
  }
  throw InputError(path, "no ElementDataFile line ends the MetaImage header" +
                           std::string(head.size() >= (1u << 20) ? " within its first MiB" : "") +
                           ": the header is damaged or not a MetaImage");
}

namespace
{
/** NRRD: "field: value" lines up to the first empty line (attached data
 * starts after it) or the end of a .nhdr. */
DataLocation
LocateNrrdData(const std::string & path)
{
  const std::string head = ReadHead(path);
  DataLocation      where;
  where.File = path;
  long long   byteSkip = 0;
  long long   lineSkip = 0;
  std::size_t position = 0;
  bool        detached = false;
  while (position < head.size())
  {
    // NrrdIO reads a line as a C string: a NUL ends it, so a line that
    // starts with one is the empty line that ends the header (the seventh
    // tvFuzzVolumeReader finding: NrrdIO then leaked its gzip stream on the
    // data after it, which this check had not located).
    std::string line = NextLine(head, position);
    line = line.substr(0, line.find('\0'));
    if (Trim(line).empty())
    {
      break;
    }
    const std::size_t colon = line.find(": ");
    if (line[0] == '#' || colon == std::string::npos)
    {
      continue;
    }
    const std::string key = Lower(Trim(line.substr(0, colon)));
    const std::string value = Trim(line.substr(colon + 2));
    if (key == "encoding")
    {
      const std::string encoding = Lower(value);
      where.Compressed = encoding == "gzip" || encoding == "gz";
      where.Checked = where.Compressed || encoding == "raw";
    }
    else if (key == "data file" || key == "datafile")
    {
      detached = true;
      if (value.rfind("LIST", 0) == 0 || value.find('%') != std::string::npos)
      {
        return DataLocation{ path, 0, 0, false, false, false };
      }
      where.File = Beside(path, value);
    }
    else if (key == "byte skip" || key == "byteskip")
    {
      byteSkip = std::atoll(value.c_str());
    }
    else if (key == "line skip" || key == "lineskip")
    {
      lineSkip = std::atoll(value.c_str());
    }
  }
  where.Offset = detached ? 0 : position;
  if (lineSkip > 0)
  {
    const std::string data = detached ? ReadHead(where.File) : head;
    for (long long k = 0; k < lineSkip && where.Offset < data.size(); ++k)
    {
      const std::size_t end = data.find('\n', where.Offset);
      where.Offset = end == std::string::npos ? data.size() : end + 1;
    }
  }
  if (byteSkip < 0)
  {
    where.FromEnd = !where.Compressed;
  }
  else if (where.Compressed)
  {
    where.SkipInStream = static_cast<std::uint64_t>(byteSkip);
  }
  else
  {
    where.Offset += static_cast<std::uintmax_t>(byteSkip);
  }
  return where;
}

/** The first `size` bytes of `file`, read through zlib's gzread (which
 * also reads an uncompressed file as is); fewer if the file is shorter. */
std::string
ReadGzHead(const std::string & file, std::size_t size)
{
  std::string head(size, '\0');
  gzFile      in = gzopen(file.c_str(), "rb");
  if (in == nullptr)
  {
    return {};
  }
  const int got = gzread(in, &head[0], static_cast<unsigned>(size));
  gzclose(in);
  head.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  return head;
}

/** NIfTI-1 and -2 (and Analyze .hdr/.img): the data starts at the
 * header's vox_offset, which ITK's NiftiImageIO does not expose. */
DataLocation
LocateNiftiData(const std::string & path)
{
  DataLocation      where;
  const std::string lower = Lower(path);
  const bool        pair = EndsWith(lower, ".hdr") || EndsWith(lower, ".hdr.gz");
  where.File = path;
  if (pair)
  {
    const std::string stem = path.substr(0, path.size() - (EndsWith(lower, ".gz") ? 7 : 4));
    where.File = fs::exists(stem + ".img.gz") && !fs::exists(stem + ".img") ? stem + ".img.gz" : stem + ".img";
  }
  where.Compressed = EndsWith(Lower(where.File), ".gz");
  const std::string header = ReadGzHead(path, 540);
  if (header.size() < 348)
  {
    where.Checked = false; // ITK refused it already
    return where;
  }
  std::int32_t sizeofHeader;
  std::memcpy(&sizeofHeader, header.data(), 4);
  const bool swapped = sizeofHeader != 348 && sizeofHeader != 540;
  auto       value = [&](std::size_t at, std::size_t bytes) {
    unsigned char b[8];
    std::memcpy(b, header.data() + at, bytes);
    if (swapped)
    {
      std::reverse(b, b + bytes);
    }
    std::uint64_t v = 0;
    std::memcpy(&v, b, bytes);
    return v;
  };
  double voxOffset;
  if (header.size() >= 540 && (value(0, 4) == 540))
  {
    const std::uint64_t bits = value(168, 8);
    std::int64_t        offset;
    std::memcpy(&offset, &bits, 8);
    voxOffset = static_cast<double>(offset);
  }
  else
  {
    const auto bits = static_cast<std::uint32_t>(value(108, 4));
    float      offset;
    std::memcpy(&offset, &bits, 4);
    voxOffset = offset;
  }
  if (!std::isfinite(voxOffset) || voxOffset < 0.0 || voxOffset > 1e18)
  {
    throw InputError(path, "the header's vox_offset (" + Number(voxOffset) + ") is not a valid data offset");
  }
  const auto offset = static_cast<std::uint64_t>(voxOffset);
  if (where.Compressed)
  {
    where.SkipInStream = offset;
  }
  else
  {
    where.Offset = offset;
  }
  return where;
}

/** `file` named for messages: "the data file X" when it is not `path`. */
std::string
DataName(const std::string & path, const std::string & file)
{
  return file == path ? std::string("the file") : "the data file " + fs::path(file).filename().string();
}

/** Inflates the gzip or zlib stream of `file` from `offset`, through a
 * small buffer, and returns its length, or `limit` + 1 once it exceeds
 * `limit`. Throws InputError for a corrupt or cut stream. */
std::uint64_t
InflatedLength(const std::string & path, const std::string & file, std::uintmax_t offset, std::uint64_t limit)
{
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(offset));
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK) // 32: gzip or zlib header
  {
    throw InputError(path, "zlib could not start");
  }
  std::vector<unsigned char> input(1 << 16);
  std::vector<unsigned char> output(1 << 18);
  std::uint64_t              total = 0;
  int                        status = Z_OK;
  bool                       ended = false;
  while (total <= limit)
  {
    if (z.avail_in == 0)
    {
      in.read(reinterpret_cast<char *>(input.data()), static_cast<std::streamsize>(input.size()));
      z.avail_in = static_cast<uInt>(in.gcount());
      z.next_in = input.data();
      if (z.avail_in == 0)
      {
        break;
      }
    }
    if (ended)
    {
      // Bytes after a gzip member: another member (gzread reads them all),
      // or trailing bytes that every reader ignores.
      if (z.next_in[0] != 0x1f)
      {
        break;
      }
      inflateReset(&z);
      ended = false;
    }
    z.next_out = output.data();
    z.avail_out = static_cast<uInt>(output.size());
    status = inflate(&z, Z_NO_FLUSH);
    total += output.size() - z.avail_out;
    if (status == Z_STREAM_END)
    {
      ended = true;
    }
    else if (status != Z_OK && status != Z_BUF_ERROR)
    {
      const std::string message = z.msg != nullptr ? z.msg : "error " + std::to_string(status);
      inflateEnd(&z);
      throw InputError(path, "corrupt compressed data in " + DataName(path, file) + " (zlib: " + message +
                               "): get the file again");
    }
  }
  inflateEnd(&z);
  if (!ended && total <= limit)
  {
    throw InputError(path, "truncated compressed data: the stream of " + DataName(path, file) + " stops after " +
                             std::to_string(total) + " bytes, before its end (an interrupted download or copy?): " +
                             "get the file again");
  }
  return total;
}

/** The messages for data of `have` bytes where the header asks `need`. */
void
CompareLengths(const std::string & path, const std::string & file, std::uint64_t have, std::uint64_t need,
               bool compressed)
{
  if (have < need)
  {
    throw InputError(path, "truncated: the header describes " + std::to_string(need) + " bytes of image data, " +
                             DataName(path, file) + " holds " + std::to_string(have) +
                             " (an interrupted download or copy?): get the file again");
  }
  if (have > need)
  {
    const std::string holds = compressed ? " holds more than " + std::to_string(need) + " bytes once inflated"
                                         : " holds " + std::to_string(have) + " bytes";
    throw InputError(path, "over-long: " + DataName(path, file) + holds +
                             " of image data where the header describes " + std::to_string(need) +
                             ": the header does not match the data");
  }
}
} // namespace

void
DescribeUnreadableImage(const std::string & path)
{
  const std::string head = ReadHead(path);
  const std::string lower = Lower(path);
  if (head.size() >= 2 && static_cast<unsigned char>(head[0]) == 0x1f && static_cast<unsigned char>(head[1]) == 0x8b)
  {
    // A .nii.gz whose stream is cut or damaged: ITK cannot even read its
    // header. The stream says which.
    InflatedLength(path, path, 0, std::numeric_limits<std::uint64_t>::max() - 1);
    return;
  }
  if (EndsWith(lower, ".mha") || EndsWith(lower, ".mhd"))
  {
    // MetaIO reads "nan" or "inf" as no number, then reports a later field
    // as missing ("ElementType required"): name the field it stopped at.
    static const char * const numeric[] = { "ndims",   "dimsize",         "elementspacing", "elementsize",
                                            "offset",  "origin",          "position",       "transformmatrix",
                                            "rotation", "orientation",    "centerofrotation", "headersize" };
    std::istringstream lines(head.substr(0, head.find("ElementDataFile")));
    for (std::string line; std::getline(lines, line);)
    {
      const std::size_t equal = line.find('=');
      if (equal == std::string::npos)
      {
        continue;
      }
      const std::string key = Lower(Trim(line.substr(0, equal)));
      if (std::find(std::begin(numeric), std::end(numeric), key) == std::end(numeric))
      {
        continue;
      }
      std::istringstream values(line.substr(equal + 1));
      for (std::string token; values >> token;)
      {
        char *       end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0' || !std::isfinite(v))
        {
          throw InputError(path, "the header's " + Trim(line.substr(0, equal)) + " has '" + token +
                                   "', not a finite number: fix the header");
        }
      }
    }
  }
  if (EndsWith(lower, ".nhdr") || EndsWith(lower, ".nrrd"))
  {
    const DataLocation where = LocateNrrdData(path);
    std::error_code    ec;
    if (where.Checked && where.File != path && !fs::exists(where.File, ec))
    {
      throw InputError(path, "the data file " + where.File + " named in the header does not exist: put it beside "
                                                              "the header");
    }
  }
}

void
CheckImageGeometry(const std::string & path, const itk::ImageIOBase & io)
{
  const unsigned int dimension = io.GetNumberOfDimensions();
  vnl_matrix<double> direction(dimension, dimension);
  for (unsigned int i = 0; i < dimension; ++i)
  {
    const double spacing = io.GetSpacing(i);
    if (!std::isfinite(spacing) || spacing == 0.0)
    {
      throw InputError(path, "the spacing of axis " + std::to_string(i) + " is " + Number(spacing) +
                               ": a voxel size must be finite and non-zero (fix the header)");
    }
    const double origin = io.GetOrigin(i);
    if (!std::isfinite(origin) || std::abs(origin) > 1e9)
    {
      throw InputError(path, "the origin (coordinate " + std::to_string(i) + ": " + Number(origin) +
                               " mm) is not finite or beyond 1e9 mm: fix the header");
    }
    const std::vector<double> column = io.GetDirection(i);
    for (unsigned int j = 0; j < dimension; ++j)
    {
      const double d = j < column.size() ? column[j] : 0.0;
      if (!std::isfinite(d))
      {
        throw InputError(path, "the direction matrix is not finite: fix the header");
      }
      direction(j, i) = d;
    }
  }
  if (dimension > 0 && !(std::abs(vnl_determinant(direction)) > 1e-6))
  {
    throw InputError(path, "the direction matrix is singular (its axes are not independent): fix the header");
  }
}

void
CheckImageData(const std::string & path, const itk::ImageIOBase & io)
{
  const std::string name = io.GetNameOfClass();
  DataLocation      where;
  if (name == "MetaImageIO")
  {
    where = LocateMetaImageData(path);
  }
  else if (name == "NrrdImageIO")
  {
    where = LocateNrrdData(path);
  }
  else if (name == "NiftiImageIO")
  {
    where = LocateNiftiData(path);
  }
  else
  {
    return;
  }
  if (!where.Checked)
  {
    return;
  }
  const std::uint64_t need = ExpectedBytes(path, io);
  std::error_code     ec;
  const auto          size = fs::file_size(where.File, ec);
  if (ec)
  {
    throw InputError(path, "the data file " + where.File + " named in the header cannot be read (" + ec.message() +
                             ")");
  }
  if (where.Offset > size)
  {
    throw InputError(path, "truncated: the image data should start at byte " + std::to_string(where.Offset) + " but " +
                             DataName(path, where.File) + " has " + std::to_string(size) +
                             " bytes (an interrupted download or copy?): get the file again");
  }
  if (where.Compressed)
  {
    const std::uint64_t inflated = InflatedLength(path, where.File, where.Offset, where.SkipInStream + need);
    if (inflated < where.SkipInStream)
    {
      throw InputError(path, "truncated: the compressed stream ends inside the header (an interrupted download or "
                             "copy?): get the file again");
    }
    CompareLengths(path, where.File, inflated - where.SkipInStream, need, true);
  }
  else if (where.FromEnd)
  {
    // The data are the file's last bytes: only a short file is detectable.
    CompareLengths(path, where.File, std::min<std::uint64_t>(size - where.Offset, need), need, false);
  }
  else
  {
    CompareLengths(path, where.File, size - where.Offset, need, false);
  }
}
} // namespace detail
} // namespace tubevote
