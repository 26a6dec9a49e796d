/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// STL, binary and ASCII, both parsed here. Binary STL is read by the small
// record reader below rather than by vtkSTLReader, because vtkSTLReader
// decides ASCII/binary from the first bytes, so a binary file whose 80-byte
// header starts with "solid" (common: SolidWorks and others write that) is
// misread as ASCII. The size rule 84 + 50 n bytes is decisive, and a
// truncated binary file is caught here.
#include "tvMeshReaderCommon.h"
#include "tvMeshReaders.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"

#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

namespace tubevote
{
namespace detail
{
namespace
{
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
  return BuildCheckedTriangleMesh(points, faces, path, report, 0);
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
} // namespace

TriangleMeshType::Pointer
ReadSTLMesh(const std::string & path, std::uintmax_t fileSize, MeshReadReport * report)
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
  const std::string text = ReadWholeFile(path);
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
  return BuildCheckedTriangleMesh(points, faces, path, report, 0);
}
} // namespace detail
} // namespace tubevote
