/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// OFF (ASCII). Parsed here, line by line, with a one-line InputError on
// truncation, "nan", extra per-vertex values or bad ids (ITK's OFFMeshIO
// does not detect these and misplaces the faces after a blank line).
#include "tvMeshReaderCommon.h"
#include "tvMeshReaders.h"

#include "tvInputError.h"
#include "tvVTKErrorCapture.h"

#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace tubevote
{
namespace detail
{
namespace
{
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
                     "unsupported OFF header '" + OneLine(line) +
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
                       OneLine(line) + "'");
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
} // namespace

TriangleMeshType::Pointer
ReadOFFMesh(const std::string & path, MeshReadReport * report)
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
  return BuildCheckedTriangleMesh(points, faces, path, report, 0);
}
} // namespace detail
} // namespace tubevote
