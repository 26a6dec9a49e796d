/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvMeshIO.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"
#include "tvPLYStructure.h"
#include "tvVTKErrorCapture.h"

#include "itkMeshFileReader.h"
#include "itkMultiThreaderBase.h"
#include "itkOFFMeshIO.h"
#include "itkTriangleCell.h"

#include <vtkCellArray.h>
#include <vtkPLYReader.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

namespace tubevote
{
namespace
{
using FaceList = std::vector<std::vector<long long>>;

/** Faces as one array of vertex ids and the offset of each face in it
 * (CSR), for the OFF reader: no allocation per face. Read like a FaceList
 * (size(), faces[f] with size(), [] and iteration). */
struct FaceArrays
{
  struct Face
  {
    const long long * first;
    std::size_t       count;
    std::size_t
    size() const
    {
      return count;
    }
    long long
    operator[](std::size_t k) const
    {
      return first[k];
    }
    const long long *
    begin() const
    {
      return first;
    }
    const long long *
    end() const
    {
      return first + count;
    }
  };
  std::vector<long long>   ids;
  std::vector<std::size_t> offsets{ 0 };

  std::size_t
  size() const
  {
    return offsets.size() - 1;
  }
  bool
  empty() const
  {
    return size() == 0;
  }
  Face
  operator[](std::size_t f) const
  {
    return Face{ ids.data() + offsets[f], offsets[f + 1] - offsets[f] };
  }
};

/** Checks the ids and coordinates, triangulates (fan) and builds the mesh
 * (defined below). */
template <typename TFaces>
TriangleMeshType::Pointer
BuildTriangleMeshImpl(const std::vector<double> & points, const TFaces & faces, const std::string & path,
                      MeshReadReport * report, long long displayedIndexBase);

std::string
FormatCoordinate(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

// ---------------------------------------------------------------------------
// OFF (ASCII). Parsed here, line by line, with a one-line InputError on
// truncation, "nan", extra per-vertex values or bad ids (ITK's OFFMeshIO
// does not detect these and misplaces the faces after a blank line).

/** Splits \a line into whitespace-separated tokens. */
std::vector<std::string>
Tokens(const std::string & line)
{
  std::istringstream       in(line);
  std::vector<std::string> tokens;
  std::string              t;
  while (in >> t)
  {
    tokens.push_back(t);
  }
  return tokens;
}

bool
ParseDouble(const std::string & token, double & value)
{
  char * end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end != token.c_str() && *end == '\0';
}

bool
ParseInteger(const std::string & token, long long & value)
{
  char * end = nullptr;
  errno = 0;
  value = std::strtoll(token.c_str(), &end, 10);
  return end != token.c_str() && *end == '\0' && errno == 0;
}

/** Splits \a line into whitespace-separated views of it (\a tokens is
 * reused: the OFF reader splits one line per vertex and face, and a string
 * stream and a string per token cost more than the parsing). */
void
TokenViews(std::string_view line, std::vector<std::string_view> & tokens)
{
  tokens.clear();
  const char * p = line.data();
  const char * end = p + line.size();
  // std::isspace in the "C" locale, inline (the library call per byte was
  // a tenth of reading the 100k-face benchmark mesh).
  auto space = [](char c) { return c == ' ' || (c >= '\t' && c <= '\r'); };
  while (p < end)
  {
    while (p < end && space(*p))
      ++p;
    const char * start = p;
    while (p < end && !space(*p))
      ++p;
    if (p > start)
      tokens.emplace_back(start, static_cast<std::size_t>(p - start));
  }
}

/** ParseDouble of a view: std::from_chars, and strtod for what it does not
 * take (a leading '+', hexadecimal), so both accept the same tokens. */
bool
ParseDouble(std::string_view token, double & value)
{
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec == std::errc() && result.ptr == token.data() + token.size())
  {
    return true;
  }
  return ParseDouble(std::string(token), value);
}

bool
ParseInteger(std::string_view token, long long & value)
{
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  if (result.ec == std::errc() && result.ptr == token.data() + token.size())
  {
    return true;
  }
  return ParseInteger(std::string(token), value);
}

/** Lines of a text held in memory, as std::getline reads them from a file:
 * split at '\n' (a '\r' stays in the line), the last one possibly without
 * an end; false at the end of the text. */
bool
NextLine(std::string_view text, std::size_t & position, std::string_view & line)
{
  if (position >= text.size())
  {
    return false;
  }
  const std::size_t end = std::min(text.find('\n', position), text.size());
  line = text.substr(position, end - position);
  position = end + 1;
  return true;
}

/** 1-based number of the line starting at byte \a offset (error messages
 * only: it counts the line ends before it). */
std::size_t
LineNumberAt(std::string_view text, std::size_t offset)
{
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + offset, '\n'));
}

/** Records per chunk of the parallel OFF parse. */
constexpr std::size_t ParseChunkSize = 8192;

/** The first error of a chunk of OFF records (none when `message` is empty). */
struct RecordError
{
  std::string message;
};

void
CheckOFFStructure(const std::string & path, std::vector<double> & points, FaceArrays & faces)
{
  // The whole file is read at once, its records located in one serial scan
  // of the line ends, and parsed in parallel chunks. Each chunk stops at its
  // first bad record, and the first chunk with one decides: the same record
  // and message as a serial reading, whatever the threads.
  std::string text;
  {
    std::ifstream   in(path, std::ios::binary);
    std::error_code error;
    const auto      size = std::filesystem::file_size(path, error);
    if (!in || error)
    {
      throw InputError(path, "cannot open file for reading");
    }
    text.resize(static_cast<std::size_t>(size));
    in.read(&text[0], static_cast<std::streamsize>(size));
    text.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  }
  const std::string_view view(text);
  std::size_t            position = 0;
  std::string_view       lineView;
  NextLine(view, position, lineView);
  std::string line(lineView);
  if (line.find("OFF") == std::string::npos)
  {
    throw InputError(path, "not an OFF file (the first line does not contain 'OFF')");
  }
  if (line.find("BINARY") != std::string::npos)
  {
    throw InputError(path, "binary OFF is not supported; save the mesh as ASCII OFF, PLY or STL");
  }
  const auto header = Tokens(line);
  if (header.size() != 1 || header[0] != "OFF")
  {
    throw InputError(path,
                     "unsupported OFF header '" + detail::OneLine(line) +
                       "' (expected a line with just 'OFF', then 'numVertices numFaces numEdges')");
  }
  std::size_t lineNumber = 1;
  do
  {
    if (!NextLine(view, position, lineView))
    {
      throw InputError(path, "truncated OFF file: missing the 'numVertices numFaces numEdges' line");
    }
    line.assign(lineView);
    ++lineNumber;
  } while (line.find('#') != std::string::npos);
  const auto counts = Tokens(line);
  long long  numberOfVertices = -1;
  long long  numberOfFaces = -1;
  if (counts.size() < 2 || !ParseInteger(counts[0], numberOfVertices) || !ParseInteger(counts[1], numberOfFaces) ||
      numberOfVertices < 0 || numberOfFaces < 0)
  {
    throw InputError(path,
                     "line " + std::to_string(lineNumber) + ": expected 'numVertices numFaces numEdges', found '" +
                       detail::OneLine(line) + "'");
  }
  if (numberOfFaces == 0)
  {
    throw InputError(path, "the mesh has no faces");
  }

  // The records: non-blank lines (blank lines between records are allowed:
  // CGAL's knot1.off has one after the counts), as many as announced, or as
  // the file holds. Their number is bounded by the file's size (a record
  // takes at least 2 bytes), whatever a lying header announces.
  const auto bound = static_cast<long long>(text.size() / 2 + 1);
  const auto wanted = static_cast<std::size_t>(
    std::min(bound, std::min(numberOfVertices, bound) + std::min(numberOfFaces, bound))); // no overflow
  std::vector<std::pair<std::size_t, std::size_t>> records; // [begin, end) in the text
  records.reserve(wanted);
  while (records.size() < wanted && NextLine(view, position, lineView))
  {
    if (lineView.find_first_not_of(" \t\r") != std::string_view::npos)
    {
      const auto begin = static_cast<std::size_t>(lineView.data() - text.data());
      records.emplace_back(begin, begin + lineView.size());
    }
  }
  auto recordText = [&](std::size_t r) {
    return view.substr(records[r].first, records[r].second - records[r].first);
  };
  auto recordLine = [&](std::size_t r) { return std::to_string(LineNumberAt(view, records[r].first)); };

  // Parses records [first, last) with parse(r, tokens) -> error message
  // ("" if fine), in chunks on ITK's threads; throws the first error.
  auto parseRecords = [&](std::size_t first, std::size_t last, auto && parse) {
    constexpr std::size_t    chunkSize = ParseChunkSize;
    const std::size_t        chunks = (last - first + chunkSize - 1) / chunkSize;
    if (chunks == 0)
    {
      return;
    }
    std::vector<RecordError> errors(chunks);
    auto                     threader = itk::MultiThreaderBase::New();
    threader->ParallelizeArray(
      0,
      chunks,
      [&](itk::SizeValueType c) {
        std::vector<std::string_view> tokens;
        const std::size_t             end = std::min(last, first + (c + 1) * chunkSize);
        for (std::size_t r = first + c * chunkSize; r < end; ++r)
        {
          TokenViews(recordText(r), tokens);
          errors[c].message = parse(r, tokens);
          if (!errors[c].message.empty())
          {
            return;
          }
        }
      },
      nullptr);
    for (const auto & e : errors)
    {
      if (!e.message.empty())
      {
        throw InputError(path, e.message);
      }
    }
  };

  const auto vertices = static_cast<std::size_t>(std::min<long long>(numberOfVertices, records.size()));
  points.assign(3 * vertices, 0.0);
  parseRecords(0, vertices, [&](std::size_t v, const std::vector<std::string_view> & tokens) -> std::string {
    if (tokens.size() != 3)
    {
      return "line " + recordLine(v) + ": vertex " + std::to_string(v) + " has " + std::to_string(tokens.size()) +
             " values, expected 'x y z' (one vertex per line)";
    }
    for (std::size_t k = 0; k < 3; ++k)
    {
      double value = 0.0;
      if (!ParseDouble(tokens[k], value))
      {
        return "line " + recordLine(v) + ": vertex " + std::to_string(v) + " has an unparsable coordinate '" +
               std::string(tokens[k]) + "'";
      }
      if (!std::isfinite(value))
      {
        return "vertex " + std::to_string(v) + " has a non-finite coordinate (" + std::string(tokens[k]) + ")";
      }
      points[3 * v + k] = value;
    }
    return std::string();
  });
  if (static_cast<long long>(vertices) < numberOfVertices)
  {
    throw InputError(path,
                     "truncated OFF file: the header announces " + std::to_string(numberOfVertices) +
                       " vertices but the file ends after " + std::to_string(vertices));
  }

  const std::size_t faceCount = std::min<std::size_t>(static_cast<std::size_t>(numberOfFaces), records.size() - vertices);
  // Each chunk's faces in its own CSR arrays (few, growing allocations on
  // the worker threads rather than one per face), joined in order after.
  std::vector<FaceArrays> chunkFaces((faceCount + ParseChunkSize - 1) / ParseChunkSize);
  parseRecords(vertices, vertices + faceCount, [&](std::size_t r, const std::vector<std::string_view> & tokens) -> std::string {
    const std::size_t f = r - vertices;
    long long         size = -1;
    if (tokens.empty() || !ParseInteger(tokens[0], size) || size < 0)
    {
      return "line " + recordLine(r) + ": face " + std::to_string(f) + " does not start with its vertex count";
    }
    if (size > static_cast<long long>(tokens.size()) - 1) // not size + 1: size may be huge
    {
      return "line " + recordLine(r) + ": face " + std::to_string(f) + " announces " + std::to_string(size) +
             " vertices but lists " + std::to_string(tokens.size() - 1);
    }
    FaceArrays & chunk = chunkFaces[f / ParseChunkSize];
    for (long long k = 1; k <= size; ++k)
    {
      long long id = -1;
      if (!ParseInteger(tokens[static_cast<std::size_t>(k)], id))
      {
        return "line " + recordLine(r) + ": face " + std::to_string(f) + " has an unparsable vertex id '" +
               std::string(tokens[static_cast<std::size_t>(k)]) + "'";
      }
      if (id < 0 || id >= numberOfVertices)
      {
        return "face " + std::to_string(f) + " references vertex " + std::to_string(id) + " but the mesh has " +
               std::to_string(numberOfVertices) + " vertices";
      }
      chunk.ids.push_back(id);
    }
    chunk.offsets.push_back(chunk.ids.size());
    return std::string();
  });
  {
    std::size_t ids = 0;
    for (const auto & chunk : chunkFaces)
    {
      ids += chunk.ids.size();
    }
    faces.ids.reserve(ids);
    faces.offsets.reserve(faceCount + 1);
    for (auto & chunk : chunkFaces)
    {
      const std::size_t base = faces.ids.size();
      faces.ids.insert(faces.ids.end(), chunk.ids.begin(), chunk.ids.end());
      for (std::size_t k = 1; k < chunk.offsets.size(); ++k)
      {
        faces.offsets.push_back(base + chunk.offsets[k]);
      }
      chunk = FaceArrays();
    }
  }
  if (static_cast<long long>(faceCount) < numberOfFaces)
  {
    throw InputError(path,
                     "truncated OFF file: the header announces " + std::to_string(numberOfFaces) +
                       " faces but the file ends after " + std::to_string(faceCount));
  }
}

TriangleMeshType::Pointer
ReadOFF(const std::string & path, MeshReadReport * report)
{
  // The structural check parses every record, so its arrays are the mesh.
  // ITK's OFFMeshIO is not used: it locates the faces by skipping one line
  // per vertex, which goes wrong on a blank line between records (CGAL's
  // knot1.off has one after the counts).
  std::vector<double> points;
  FaceArrays          faces;
  CheckOFFStructure(path, points, faces);
  if (report != nullptr)
  {
    report->format = "OFF";
  }
  return BuildTriangleMeshImpl(points, faces, path, report, 0);
}

// ---------------------------------------------------------------------------
// VTK readers (PLY, VTP).

/** Points and polygons (and triangle strips, split into triangles) of a
 * vtkPolyData; vertex and line cells are ignored. Indices are not touched
 * here, so out-of-range ids reach BuildTriangleMesh() and its message. */
void
PolyDataToArrays(vtkPolyData * polyData, std::vector<double> & points, FaceList & faces)
{
  points.clear();
  faces.clear();
  if (polyData == nullptr)
  {
    return;
  }
  if (polyData->GetPoints() != nullptr)
  {
    const vtkIdType n = polyData->GetPoints()->GetNumberOfPoints();
    points.resize(3 * static_cast<std::size_t>(n));
    for (vtkIdType i = 0; i < n; ++i)
    {
      polyData->GetPoints()->GetPoint(i, &points[3 * static_cast<std::size_t>(i)]);
    }
  }
  vtkIdType         npts = 0;
  const vtkIdType * ids = nullptr;
  if (vtkCellArray * polys = polyData->GetPolys())
  {
    for (polys->InitTraversal(); polys->GetNextCell(npts, ids);)
    {
      faces.emplace_back(ids, ids + npts);
    }
  }
  if (vtkCellArray * strips = polyData->GetStrips())
  {
    for (strips->InitTraversal(); strips->GetNextCell(npts, ids);)
    {
      for (vtkIdType k = 0; k + 2 < npts; ++k)
      {
        if (k % 2 == 0)
        {
          faces.push_back({ ids[k], ids[k + 1], ids[k + 2] });
        }
        else
        {
          faces.push_back({ ids[k + 1], ids[k], ids[k + 2] });
        }
      }
    }
  }
}


/** \a displayedIndexBase: added to vertex ids in messages (1 for OBJ, whose
 * files count vertices from 1). */
template <typename TReader>
TriangleMeshType::Pointer
ReadWithVTK(const std::string & path, vtkSmartPointer<TReader> reader, const std::string & format,
            MeshReadReport * report, long long displayedIndexBase = 0)
{
  detail::VTKErrorCapture capture;
  capture.Watch(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (capture.HasError())
  {
    const std::string message = capture.GetErrorMessage();
    throw InputError(path, "cannot read " + format + " file" + (message.empty() ? "" : ": " + message));
  }
  std::vector<double> points;
  FaceList            faces;
  PolyDataToArrays(reader->GetOutput(), points, faces);
  if (report != nullptr)
  {
    report->format = format;
  }
  return BuildTriangleMeshImpl(points, faces, path, report, displayedIndexBase);
}

void
CheckMagic(const std::string & path, const std::string & magic, const std::string & format)
{
  std::ifstream in(path, std::ios::binary);
  std::string   head(magic.size(), '\0');
  in.read(&head[0], static_cast<std::streamsize>(magic.size()));
  if (!in || head != magic)
  {
    throw InputError(path, "not a " + format + " file (it does not start with '" + magic + "')");
  }
}

// ---------------------------------------------------------------------------
// STL. Binary STL is read by the small record reader below rather than by
// vtkSTLReader, because vtkSTLReader decides ASCII/binary from the first
// bytes, so a binary file whose 80-byte header starts with "solid" (common:
// SolidWorks and others write that) is misread as ASCII. The size rule
// 84 + 50 n bytes is decisive, and a truncated binary file is caught here.

bool
IsBinarySTL(const std::string & path, std::uintmax_t fileSize, std::uint32_t & numberOfTriangles)
{
  if (fileSize < 84)
  {
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  in.seekg(80);
  unsigned char count[4];
  in.read(reinterpret_cast<char *>(count), 4);
  numberOfTriangles = static_cast<std::uint32_t>(count[0]) | (static_cast<std::uint32_t>(count[1]) << 8) |
                      (static_cast<std::uint32_t>(count[2]) << 16) | (static_cast<std::uint32_t>(count[3]) << 24);
  return 84 + 50 * static_cast<std::uintmax_t>(numberOfTriangles) == fileSize;
}

float
LittleEndianFloat(const unsigned char * bytes)
{
  const std::uint32_t u = static_cast<std::uint32_t>(bytes[0]) | (static_cast<std::uint32_t>(bytes[1]) << 8) |
                          (static_cast<std::uint32_t>(bytes[2]) << 16) | (static_cast<std::uint32_t>(bytes[3]) << 24);
  float f;
  std::memcpy(&f, &u, sizeof(f));
  return f;
}

TriangleMeshType::Pointer
ReadBinarySTL(const std::string & path, std::uint32_t numberOfTriangles, MeshReadReport * report)
{
  if (numberOfTriangles == 0)
  {
    throw InputError(path, "the mesh has no faces (binary STL with 0 triangles)");
  }
  std::ifstream in(path, std::ios::binary);
  in.seekg(84);
  std::vector<double>                          points;
  FaceList                                     faces;
  std::map<std::array<float, 3>, long long>    index; // merges the repeated corners of adjacent facets
  std::array<unsigned char, 50>                record;
  faces.reserve(numberOfTriangles);
  for (std::uint32_t t = 0; t < numberOfTriangles; ++t)
  {
    if (!in.read(reinterpret_cast<char *>(record.data()), 50))
    {
      throw InputError(path, "truncated binary STL at triangle " + std::to_string(t));
    }
    std::vector<long long> face;
    for (int corner = 0; corner < 3; ++corner)
    {
      std::array<float, 3> p;
      for (int d = 0; d < 3; ++d)
      {
        p[d] = LittleEndianFloat(&record[12 + 12 * corner + 4 * d]);
        if (!std::isfinite(p[d]))
        {
          throw InputError(path,
                           "triangle " + std::to_string(t) + " has a non-finite coordinate (" +
                             FormatCoordinate(p[d]) + ")");
        }
      }
      const auto inserted = index.emplace(p, static_cast<long long>(points.size() / 3));
      if (inserted.second)
      {
        points.insert(points.end(), p.begin(), p.end());
      }
      face.push_back(inserted.first->second);
    }
    faces.push_back(std::move(face));
  }
  if (report != nullptr)
  {
    report->format = "STL (binary)";
  }
  return BuildTriangleMesh(points, faces, path, report);
}

/** \a token for an error message: at most 40 bytes, control bytes as '?'. */
std::string
Shown(const std::string & token)
{
  std::string shown = token.substr(0, 40);
  for (char & c : shown)
  {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
    {
      c = '?';
    }
  }
  return token.size() > 40 ? shown + "..." : shown;
}

std::string
Lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

// ASCII STL is parsed here, not by vtkSTLReader: VTK 9.1's ASCII STL reader
// loops for ever on some malformed files (found by fuzzing: a "facet" glued
// to other letters, then a broken "vertex" line, kept tvFuzzMeshReader
// busy for more than 27 s). The format is a short token stream:
//   solid [name]
//     facet normal ni nj nk
//       outer loop
//         vertex x y z      (3 or more)
//       endloop
//     endfacet
//     ...
//   endsolid [name]
// Keywords are matched case-insensitively, several solids may follow each
// other, and anything else gives a one-line InputError with its line. The
// work is linear in the file size. Corners with equal float coordinates are
// merged, like the binary reader and vtkSTLReader do.
class STLTokenizer
{
public:
  STLTokenizer(const std::string & path, const std::string & text)
    : m_Path(path)
    , m_Text(text)
  {}

  /** Next whitespace-separated token, "" at the end of the text. */
  std::string
  Next()
  {
    SkipSpace();
    const std::size_t start = m_Pos;
    while (m_Pos < m_Text.size() && !IsSpace(m_Text[m_Pos]))
    {
      ++m_Pos;
    }
    m_TokenLine = m_Line;
    return m_Text.substr(start, m_Pos - start);
  }

  /** Skips the rest of the current line (a solid's name). */
  void
  SkipLine()
  {
    while (m_Pos < m_Text.size() && m_Text[m_Pos] != '\n')
    {
      ++m_Pos;
    }
  }

  /** True when only whitespace (or NUL padding) is left. */
  bool
  AtEnd()
  {
    SkipSpace();
    return m_Pos >= m_Text.size();
  }

  void
  Expect(const char * keyword)
  {
    const std::string token = Next();
    if (Lower(token) != keyword)
    {
      Fail(std::string("expected '") + keyword + "'", token);
    }
  }

  double
  Number(bool requireFinite)
  {
    const std::string token = Next();
    double            value = 0.0;
    if (token.empty() || !ParseDouble(token, value))
    {
      Fail("expected a number", token);
    }
    if (requireFinite && !std::isfinite(value))
    {
      throw InputError(m_Path, "ASCII STL line " + std::to_string(m_TokenLine) + ": non-finite coordinate (" +
                                 Shown(token) + ")");
    }
    return value;
  }

  [[noreturn]] void
  Fail(const std::string & what, const std::string & token) const
  {
    throw InputError(m_Path, "ASCII STL line " + std::to_string(m_TokenLine) + ": " + what + ", found " +
                               (token.empty() ? std::string("the end of the file") : "'" + Shown(token) + "'"));
  }

  std::size_t
  TokenLine() const
  {
    return m_TokenLine;
  }

private:
  static bool
  IsSpace(char c)
  {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f' || c == '\0';
  }

  void
  SkipSpace()
  {
    while (m_Pos < m_Text.size() && IsSpace(m_Text[m_Pos]))
    {
      if (m_Text[m_Pos] == '\n')
      {
        ++m_Line;
      }
      ++m_Pos;
    }
  }

  const std::string & m_Path;
  const std::string & m_Text;
  std::size_t         m_Pos{ 0 };
  std::size_t         m_Line{ 1 };
  std::size_t         m_TokenLine{ 1 };
};

void
ParseASCIISTL(const std::string & path, const std::string & text, std::vector<double> & points, FaceList & faces)
{
  STLTokenizer                              tokens(path, text);
  std::map<std::array<float, 3>, long long> index; // merges the repeated corners of adjacent facets
  do
  {
    tokens.Expect("solid");
    tokens.SkipLine(); // the solid's name, if any
    for (;;)
    {
      const std::string token = tokens.Next();
      const std::string keyword = Lower(token);
      if (keyword == "endsolid")
      {
        tokens.SkipLine();
        break;
      }
      if (keyword != "facet")
      {
        tokens.Fail("expected 'facet' or 'endsolid'", token);
      }
      tokens.Expect("normal");
      for (int d = 0; d < 3; ++d)
      {
        tokens.Number(false); // the normal is not used (some writers put nan on degenerate facets)
      }
      tokens.Expect("outer");
      tokens.Expect("loop");
      std::vector<long long> face;
      for (;;)
      {
        const std::string token = tokens.Next();
        const std::string word = Lower(token);
        if (word == "endloop")
        {
          break;
        }
        if (word != "vertex")
        {
          tokens.Fail("expected 'vertex' or 'endloop'", token);
        }
        std::array<float, 3> p;
        for (int d = 0; d < 3; ++d)
        {
          p[d] = static_cast<float>(tokens.Number(true));
          if (!std::isfinite(p[d]))
          {
            throw InputError(path, "ASCII STL line " + std::to_string(tokens.TokenLine()) +
                                     ": coordinate out of the float range");
          }
        }
        const auto inserted = index.emplace(p, static_cast<long long>(points.size() / 3));
        if (inserted.second)
        {
          points.insert(points.end(), p.begin(), p.end());
        }
        face.push_back(inserted.first->second);
      }
      if (face.size() < 3)
      {
        throw InputError(path, "ASCII STL line " + std::to_string(tokens.TokenLine()) + ": facet " +
                                 std::to_string(faces.size()) + " has " + std::to_string(face.size()) +
                                 " vertices, expected 3");
      }
      tokens.Expect("endfacet");
      faces.push_back(std::move(face));
    }
  } while (!tokens.AtEnd());
}

// ---------------------------------------------------------------------------
// Legacy VTK POLYDATA, parsed here (geometry only) rather than by
// vtkPolyDataReader: VTK 9.1's legacy reader closes the file when a cell
// section does not parse and then goes on reading from the closed stream
// (segfault in vtkDataReader::ReadString; found by fuzzing, e.g.
// "POLYGONS\xe11 4" or a cell list cut by a stray byte). Reads ASCII and
// BINARY (big-endian), version < 5 cell lists ("POLYGONS n size") and
// version >= 5 ones (OFFSETS / CONNECTIVITY); skips FIELD and METADATA
// blocks and stops at POINT_DATA / CELL_DATA (attributes are not used).
class LegacyVTKParser
{
public:
  LegacyVTKParser(const std::string & path, const std::string & text)
    : m_Path(path)
    , m_Text(text)
  {}

  void
  Parse(std::vector<double> & points, FaceList & faces)
  {
    const std::string first = Line();
    if (first.compare(0, 14, "# vtk DataFile") != 0)
    {
      throw InputError(m_Path, "not a legacy VTK file (it does not start with '# vtk DataFile')");
    }
    const auto version = first.find("Version");
    m_Major = version == std::string::npos ? 0 : std::atoi(first.c_str() + version + 7);
    Line(); // title
    const std::string mode = Lower(Trim(Line()));
    if (mode != "ascii" && mode != "binary")
    {
      throw InputError(m_Path, "legacy VTK line 3 must be ASCII or BINARY, found '" + Shown(mode) + "'");
    }
    m_Binary = mode == "binary";
    if (Lower(Token()) != "dataset")
    {
      Fail("expected 'DATASET'");
    }
    if (Lower(Token()) != "polydata")
    {
      throw InputError(m_Path, "legacy VTK file does not hold POLYDATA (a surface mesh is required)");
    }
    bool havePoints = false;
    for (;;)
    {
      const std::string keyword = Lower(Token());
      if (keyword.empty() || keyword == "point_data" || keyword == "cell_data")
      {
        break;
      }
      if (keyword == "points")
      {
        const long long n = Count();
        const int       size = TypeSize(Token());
        StartData();
        points.clear();
        for (long long i = 0; i < 3 * n; ++i)
        {
          points.push_back(Value(size, true));
        }
        EndData();
        havePoints = true;
      }
      else if (keyword == "polygons" || keyword == "triangle_strips" || keyword == "vertices" || keyword == "lines")
      {
        ReadCells(keyword, faces);
      }
      else if (keyword == "field")
      {
        SkipField();
      }
      else if (keyword == "metadata")
      {
        SkipMetadata();
      }
      else
      {
        Fail("unknown keyword '" + Shown(keyword) + "'");
      }
    }
    if (!havePoints)
    {
      throw InputError(m_Path, "legacy VTK file has no POINTS");
    }
  }

private:
  static std::string
  Trim(const std::string & t)
  {
    const auto b = t.find_first_not_of(" \t\r");
    const auto e = t.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : t.substr(b, e - b + 1);
  }

  [[noreturn]] void
  Fail(const std::string & what) const
  {
    throw InputError(m_Path, "legacy VTK line " + std::to_string(m_Line) + ": " + what);
  }

  std::string
  Line()
  {
    if (m_Pos >= m_Text.size())
    {
      throw InputError(m_Path, "truncated legacy VTK header");
    }
    auto end = m_Text.find('\n', m_Pos);
    end = end == std::string::npos ? m_Text.size() : end;
    std::string line = m_Text.substr(m_Pos, end - m_Pos);
    m_Pos = std::min(end + 1, m_Text.size());
    ++m_Line;
    return line;
  }

  static bool
  IsSpace(char c)
  {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }

  /** Next whitespace-separated token, "" at the end. */
  std::string
  Token()
  {
    while (m_Pos < m_Text.size() && IsSpace(m_Text[m_Pos]))
    {
      m_Line += m_Text[m_Pos] == '\n';
      ++m_Pos;
    }
    const std::size_t start = m_Pos;
    while (m_Pos < m_Text.size() && !IsSpace(m_Text[m_Pos]))
    {
      ++m_Pos;
    }
    return m_Text.substr(start, m_Pos - start);
  }

  long long
  Count()
  {
    const std::string t = Token();
    long long         n = -1;
    if (!ParseInteger(t, n) || n < 0 || static_cast<std::size_t>(n) > m_Text.size())
    {
      Fail("bad count '" + Shown(t) + "'");
    }
    return n;
  }

  int
  TypeSize(const std::string & type)
  {
    const std::string t = Lower(type);
    m_Float = t == "float" || t == "double";
    m_Signed = t.compare(0, 8, "unsigned") != 0 && t != "vtktypeuint64";
    if (t == "char" || t == "unsigned_char")
      return 1;
    if (t == "short" || t == "unsigned_short")
      return 2;
    if (t == "int" || t == "unsigned_int" || t == "float")
      return 4;
    if (t == "long" || t == "unsigned_long" || t == "double" || t == "vtktypeint64" || t == "vtktypeuint64" ||
        t == "vtkidtype")
      return 8;
    Fail("unsupported data type '" + Shown(type) + "'");
  }

  /** Binary data starts after the end of the keyword line. */
  void
  StartData()
  {
    if (!m_Binary)
    {
      return;
    }
    const auto end = m_Text.find('\n', m_Pos);
    if (end == std::string::npos)
    {
      Fail("the file ends before the binary data");
    }
    m_Pos = end + 1;
    ++m_Line;
  }

  void
  EndData()
  {}

  double
  Value(int size, bool requireNumber)
  {
    if (!m_Binary)
    {
      const std::string t = Token();
      double            v = 0.0;
      if (t.empty())
      {
        Fail("the file ends in a data block (truncated)");
      }
      if (!ParseDouble(t, v) && requireNumber)
      {
        Fail("cannot parse '" + Shown(t) + "' as a number");
      }
      if (!m_Float && v != std::floor(v))
      {
        Fail("'" + Shown(t) + "' is not an integer");
      }
      return v;
    }
    if (m_Pos + static_cast<std::size_t>(size) > m_Text.size())
    {
      Fail("the file ends in a binary data block (truncated)");
    }
    unsigned long long u = 0;
    for (int b = 0; b < size; ++b)
    {
      u = (u << 8) | static_cast<unsigned char>(m_Text[m_Pos + b]);
    }
    m_Pos += static_cast<std::size_t>(size);
    if (m_Float)
    {
      if (size == 4)
      {
        const auto u32 = static_cast<std::uint32_t>(u);
        float      f;
        std::memcpy(&f, &u32, 4);
        return f;
      }
      double d;
      std::memcpy(&d, &u, 8);
      return d;
    }
    if (m_Signed && size < 8 && (u >> (8 * size - 1)) != 0)
    {
      return static_cast<double>(static_cast<long long>(u) - (1LL << (8 * size)));
    }
    return m_Signed ? static_cast<double>(static_cast<long long>(u)) : static_cast<double>(u);
  }

  long long
  Id(int size)
  {
    const double v = Value(size, true);
    if (!(v >= -9.0e15 && v <= 9.0e15))
    {
      Fail("cell id out of range");
    }
    return static_cast<long long>(v);
  }

  void
  AddCell(const std::string & keyword, std::vector<long long> && ids, FaceList & faces)
  {
    if (keyword == "polygons")
    {
      faces.push_back(std::move(ids));
    }
    else if (keyword == "triangle_strips")
    {
      for (std::size_t k = 0; k + 2 < ids.size(); ++k)
      {
        if (k % 2 == 0)
          faces.push_back({ ids[k], ids[k + 1], ids[k + 2] });
        else
          faces.push_back({ ids[k + 1], ids[k], ids[k + 2] });
      }
    }
  }

  void
  ReadCells(const std::string & keyword, FaceList & faces)
  {
    const long long a = Count();
    const long long b = Count();
    if (m_Major < 5)
    {
      // "POLYGONS n size", then size ints: count, ids, count, ids, ...
      m_Float = false;
      m_Signed = true;
      StartData();
      long long used = 0;
      for (long long c = 0; c < a; ++c)
      {
        const long long n = Id(4);
        if (n < 0 || used + 1 + n > b)
        {
          Fail(keyword + " cell " + std::to_string(c) + " does not fit the announced size " + std::to_string(b));
        }
        std::vector<long long> ids;
        for (long long k = 0; k < n; ++k)
        {
          ids.push_back(Id(4));
        }
        used += 1 + n;
        AddCell(keyword, std::move(ids), faces);
      }
      if (used != b)
      {
        Fail(keyword + ": the cells hold " + std::to_string(used) + " values but the header announces " +
             std::to_string(b));
      }
      return;
    }
    // "POLYGONS nOffsets nConnectivity", then OFFSETS and CONNECTIVITY arrays.
    if (a == 0 && b == 0)
    {
      return;
    }
    if (Lower(Token()) != "offsets")
    {
      Fail("expected 'OFFSETS' after " + keyword);
    }
    int size = TypeSize(Token());
    if (m_Float)
    {
      Fail("OFFSETS must be integers");
    }
    StartData();
    std::vector<long long> offsets;
    for (long long i = 0; i < a; ++i)
    {
      offsets.push_back(Id(size));
      if (offsets.back() < (i == 0 ? 0 : offsets[i - 1]) || (i == 0 && offsets.back() != 0) || offsets.back() > b)
      {
        Fail(keyword + " OFFSETS are not increasing from 0 up to " + std::to_string(b));
      }
    }
    if (!offsets.empty() && offsets.back() != b)
    {
      Fail(keyword + " OFFSETS end at " + std::to_string(offsets.back()) + " but CONNECTIVITY has " +
           std::to_string(b) + " values");
    }
    if (Lower(Token()) != "connectivity")
    {
      Fail("expected 'CONNECTIVITY' after " + keyword + " OFFSETS");
    }
    size = TypeSize(Token());
    if (m_Float)
    {
      Fail("CONNECTIVITY must be integers");
    }
    StartData();
    std::vector<long long> connectivity;
    for (long long i = 0; i < b; ++i)
    {
      connectivity.push_back(Id(size));
    }
    for (std::size_t c = 0; c + 1 < offsets.size(); ++c)
    {
      AddCell(keyword,
              std::vector<long long>(connectivity.begin() + offsets[c], connectivity.begin() + offsets[c + 1]), faces);
    }
  }

  void
  SkipField()
  {
    Token(); // the field's name
    const long long arrays = Count();
    for (long long k = 0; k < arrays; ++k)
    {
      std::string name = Token();
      if (Lower(name) == "metadata")
      {
        SkipMetadata();
        name = Token();
      }
      const long long components = Count();
      const long long tuples = Count();
      const std::string type = Token();
      if (Lower(type) == "string" || Lower(type) == "utf8_string")
      {
        Fail("FIELD arrays of strings are not supported (array '" + Shown(name) + "')");
      }
      const int size = TypeSize(type);
      if (components > 0 && tuples > static_cast<long long>(m_Text.size()) / components)
      {
        Fail("FIELD array '" + Shown(name) + "' is larger than the file");
      }
      StartData();
      for (long long i = 0; i < components * tuples; ++i)
      {
        Value(size, true);
      }
    }
  }

  /** METADATA blocks end at an empty line. */
  void
  SkipMetadata()
  {
    auto end = m_Text.find('\n', m_Pos);
    while (end != std::string::npos)
    {
      m_Pos = end + 1;
      ++m_Line;
      end = m_Text.find('\n', m_Pos);
      const std::string line = Trim(m_Text.substr(m_Pos, (end == std::string::npos ? m_Text.size() : end) - m_Pos));
      if (line.empty())
      {
        break;
      }
    }
    m_Pos = end == std::string::npos ? m_Text.size() : end + 1;
  }

  const std::string & m_Path;
  const std::string & m_Text;
  std::size_t         m_Pos{ 0 };
  std::size_t         m_Line{ 0 };
  int                 m_Major{ 0 };
  bool                m_Binary{ false };
  bool                m_Float{ false };
  bool                m_Signed{ true };
};

TriangleMeshType::Pointer
ReadLegacyVTK(const std::string & path, MeshReadReport * report)
{
  const std::string   text = detail::ReadWholeFile(path);
  std::vector<double> points;
  FaceList            faces;
  LegacyVTKParser(path, text).Parse(points, faces);
  if (report != nullptr)
  {
    report->format = "VTK legacy";
  }
  return BuildTriangleMesh(points, faces, path, report);
}

// ---------------------------------------------------------------------------
// OBJ, parsed here rather than by vtkOBJReader: VTK 9.1's OBJ reader
// segfaults on some damaged files (found by fuzzing: short "v" lines mixed
// with face lines holding stray bytes and empty "4/" references). Only "v"
// (the first 3 values) and "f" lines (the vertex part of "i", "i/j", "i//k",
// "i/j/k"; negative = relative) are used; other lines are ignored.
TriangleMeshType::Pointer
ReadOBJ(const std::string & path, MeshReadReport * report)
{
  std::ifstream       in(path, std::ios::binary);
  std::string         line;
  std::size_t         lineNumber = 0;
  std::vector<double> points;
  FaceList            faces;
  while (std::getline(in, line))
  {
    ++lineNumber;
    const auto hash = line.find('#');
    if (hash != std::string::npos)
    {
      line.erase(hash);
    }
    const auto tokens = Tokens(line);
    if (tokens.empty())
    {
      continue;
    }
    const std::string where = "OBJ line " + std::to_string(lineNumber) + ": ";
    if (tokens[0] == "v")
    {
      if (tokens.size() < 4)
      {
        throw InputError(path, where + "a vertex needs 3 coordinates, found " + std::to_string(tokens.size() - 1));
      }
      for (int d = 1; d <= 3; ++d)
      {
        double value = 0.0;
        if (!ParseDouble(tokens[d], value))
        {
          throw InputError(path, where + "cannot parse '" + Shown(tokens[d]) + "' as a coordinate");
        }
        points.push_back(value); // non-finite values are refused by BuildTriangleMesh
      }
    }
    else if (tokens[0] == "f")
    {
      const auto             numberOfVertices = static_cast<long long>(points.size() / 3);
      std::vector<long long> face;
      for (std::size_t k = 1; k < tokens.size(); ++k)
      {
        long long id = 0;
        if (!ParseInteger(tokens[k].substr(0, tokens[k].find('/')), id) || id == 0 || id < -numberOfVertices)
        {
          throw InputError(path, where + "bad vertex reference '" + Shown(tokens[k]) + "'");
        }
        face.push_back(id > 0 ? id - 1 : numberOfVertices + id); // 0-based; the range is checked later
      }
      faces.push_back(std::move(face));
    }
  }
  if (report != nullptr)
  {
    report->format = "OBJ";
  }
  return BuildTriangleMeshImpl(points, faces, path, report, 1);
}

TriangleMeshType::Pointer
ReadSTL(const std::string & path, std::uintmax_t fileSize, MeshReadReport * report)
{
  std::uint32_t numberOfTriangles = 0;
  if (IsBinarySTL(path, fileSize, numberOfTriangles))
  {
    return ReadBinarySTL(path, numberOfTriangles, report);
  }
  std::ifstream in(path, std::ios::binary);
  std::string   first;
  in >> first;
  if (Lower(first) != "solid")
  {
    if (fileSize < 84)
    {
      throw InputError(path, "not an STL file (too short for binary STL and no 'solid' keyword)");
    }
    throw InputError(path,
                     "truncated or corrupt binary STL: the header announces " + std::to_string(numberOfTriangles) +
                       " triangles (" + std::to_string(84 + 50 * static_cast<std::uintmax_t>(numberOfTriangles)) +
                       " bytes) but the file has " + std::to_string(fileSize) + " bytes");
  }
  // An ASCII STL must have facets; a "solid" file without "facet" that
  // failed the binary size rule is a truncated binary file.
  const std::string text = detail::ReadWholeFile(path);
  if (Lower(text).find("facet") == std::string::npos)
  {
    throw InputError(path, "not a valid STL file: starts with 'solid' but has no 'facet' and the wrong size for binary STL");
  }
  std::vector<double> points;
  FaceList            faces;
  ParseASCIISTL(path, text, points, faces);
  if (report != nullptr)
  {
    report->format = "STL (ASCII)";
  }
  return BuildTriangleMesh(points, faces, path, report);
}

// Sanity of a face fan triangle: twice its area, relative to its longest edge.
bool
IsDegenerate(const double * a, const double * b, const double * c)
{
  double u[3], v[3], w[3];
  for (int d = 0; d < 3; ++d)
  {
    u[d] = b[d] - a[d];
    v[d] = c[d] - a[d];
    w[d] = c[d] - b[d];
  }
  const double cx = u[1] * v[2] - u[2] * v[1];
  const double cy = u[2] * v[0] - u[0] * v[2];
  const double cz = u[0] * v[1] - u[1] * v[0];
  const double crossNorm = std::sqrt(cx * cx + cy * cy + cz * cz);
  const double longest2 = std::max({ u[0] * u[0] + u[1] * u[1] + u[2] * u[2], v[0] * v[0] + v[1] * v[1] + v[2] * v[2],
                                     w[0] * w[0] + w[1] * w[1] + w[2] * w[2] });
  // Relative tolerance: coordinates are float, so collinear corners give a
  // cross product of a few float epsilons, not exactly zero.
  return longest2 == 0.0 || crossNorm <= 1e-10 * longest2;
}
template <typename TFaces>
TriangleMeshType::Pointer
BuildTriangleMeshImpl(const std::vector<double> & points, const TFaces & faces, const std::string & path,
                      MeshReadReport * report, long long displayedIndexBase)
{
  if (points.size() % 3 != 0)
  {
    throw InputError(path, "internal: point array size is not a multiple of 3");
  }
  const std::size_t numberOfPoints = points.size() / 3;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    if (!std::isfinite(points[i]))
    {
      throw InputError(path,
                       "vertex " + std::to_string(i / 3) + " has a non-finite coordinate (" +
                         FormatCoordinate(points[i]) + ")");
    }
  }
  if (faces.empty())
  {
    throw InputError(path, "the mesh has no faces");
  }
  for (std::size_t f = 0; f < faces.size(); ++f)
  {
    for (const long long id : faces[f])
    {
      if (id < 0 || static_cast<std::size_t>(id) >= numberOfPoints)
      {
        throw InputError(path,
                         "face " + std::to_string(f) + " references vertex " + std::to_string(id + displayedIndexBase) +
                           (displayedIndexBase == 1 ? " (counting from 1)" : "") + " but the mesh has " +
                           std::to_string(numberOfPoints) + " vertices");
      }
    }
  }

  auto mesh = TriangleMeshType::New();
  auto pointContainer = TriangleMeshType::PointsContainer::New();
  pointContainer->Reserve(numberOfPoints);
  for (std::size_t i = 0; i < numberOfPoints; ++i)
  {
    TriangleMeshType::PointType p;
    for (unsigned int d = 0; d < 3; ++d)
    {
      p[d] = static_cast<float>(points[3 * i + d]);
      if (!std::isfinite(p[d])) // e.g. 1e300: a finite double but not a float
      {
        throw InputError(path, "vertex " + std::to_string(i) + " has a coordinate out of the float range (" +
                                 FormatCoordinate(points[3 * i + d]) + ")");
      }
    }
    pointContainer->CastToSTLContainer()[i] = p; // SetElement would call Modified() per point
  }
  mesh->SetPoints(pointContainer);

  using CellType = TriangleMeshType::CellType;
  using TriangleType = itk::TriangleCell<CellType>;
  MeshReadReport counts;
  counts.numberOfPoints = numberOfPoints;
  counts.numberOfInputFaces = faces.size();
  // The cells are appended to the container directly (SetCell calls
  // Modified() per cell); the mesh owns them as it owns SetCell's, one by
  // one (its default CellsAllocatedDynamicallyCellByCell).
  auto cells = TriangleMeshType::CellsContainer::New();
  cells->CastToSTLContainer().reserve(faces.size());
  mesh->SetCells(cells);
  TriangleMeshType::CellIdentifier cellId = 0;
  for (std::size_t f = 0; f < faces.size(); ++f)
  {
    const auto & face = faces[f];
    if (face.size() > 3)
    {
      ++counts.numberOfNonTriangleFacesTriangulated;
    }
    bool anyTriangle = false;
    for (std::size_t k = 1; k + 1 < face.size(); ++k)
    {
      const long long ids[3] = { face[0], face[k], face[k + 1] };
      if (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2] ||
          IsDegenerate(&points[3 * ids[0]], &points[3 * ids[1]], &points[3 * ids[2]]))
      {
        continue;
      }
      auto * cell = new TriangleType;
      for (unsigned int c = 0; c < 3; ++c)
      {
        cell->SetPointId(c, static_cast<TriangleMeshType::PointIdentifier>(ids[c]));
      }
      cells->CastToSTLContainer().push_back(cell);
      ++cellId;
      anyTriangle = true;
    }
    if (!anyTriangle)
    {
      ++counts.numberOfDegenerateFaces;
    }
  }
  counts.numberOfTriangles = cellId;
  if (counts.numberOfTriangles == 0)
  {
    throw InputError(path,
                     "all " + std::to_string(faces.size()) +
                       " faces are degenerate (zero area or repeated vertices)");
  }
  if (report != nullptr)
  {
    counts.format = report->format;
    *report = counts;
  }
  return mesh;
}
} // namespace

TriangleMeshType::Pointer
BuildTriangleMesh(const std::vector<double> & points, const FaceList & faces, const std::string & path,
                  MeshReadReport * report)
{
  return BuildTriangleMeshImpl(points, faces, path, report, 0);
}

TriangleMeshType::Pointer
ReadTriangleMesh(const std::string & path, MeshReadReport * report)
{
  const std::uintmax_t fileSize = detail::CheckReadableFile(path);
  const std::string    ext = detail::LowerExtension(path);
  MeshReadReport       local;
  MeshReadReport *     out = report != nullptr ? report : &local;
  *out = MeshReadReport{};
  if (ext == ".off")
  {
    return ReadOFF(path, out);
  }
  if (ext == ".ply")
  {
    const auto header = detail::ReadPLYHeader(path);
    if (header.Count("face") == 0)
    {
      throw InputError(path, "the mesh has no faces (a PLY without faces is a point cloud)");
    }
    detail::CheckPLYBody(path, header);
    return ReadWithVTK(path, vtkSmartPointer<vtkPLYReader>::New(), "PLY", out);
  }
  if (ext == ".stl")
  {
    return ReadSTL(path, fileSize, out);
  }
  if (ext == ".obj")
  {
    return ReadOBJ(path, out);
  }
  if (ext == ".vtk")
  {
    CheckMagic(path, "# vtk DataFile", "legacy VTK");
    return ReadLegacyVTK(path, out);
  }
  if (ext == ".vtp")
  {
    auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
    {
      detail::VTKErrorCapture capture;
      if (!reader->CanReadFile(path.c_str()))
      {
        throw InputError(path, "not a VTK XML PolyData (.vtp) file");
      }
    }
    return ReadWithVTK(path, reader, "VTP", out);
  }
  throw InputError(path,
                   "unsupported mesh extension '" + ext + "' (supported: .off .ply .stl .obj .vtk .vtp)");
}

} // namespace tubevote
