/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Legacy VTK POLYDATA, parsed here (geometry only) rather than by
// vtkPolyDataReader: VTK 9.1's legacy reader closes the file when a cell
// section does not parse and then goes on reading from the closed stream
// (segfault in vtkDataReader::ReadString; found by fuzzing, e.g.
// "POLYGONS\xe11 4" or a cell list cut by a stray byte). Reads ASCII and
// BINARY (big-endian), version < 5 cell lists ("POLYGONS n size") and
// version >= 5 ones (OFFSETS / CONNECTIVITY); skips FIELD and METADATA
// blocks and stops at POINT_DATA / CELL_DATA (attributes are not used).
#include "tvMeshReaderCommon.h"
#include "tvMeshReaders.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace tubevote
{
namespace detail
{
namespace
{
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
} // namespace

TriangleMeshType::Pointer
ReadLegacyVTKMesh(const std::string & path, MeshReadReport * report)
{
  CheckMagic(path, "# vtk DataFile", "legacy VTK");
  const std::string   text = ReadWholeFile(path);
  std::vector<double> points;
  FaceList            faces;
  LegacyVTKParser(path, text).Parse(points, faces);
  if (report != nullptr)
  {
    report->format = "VTK legacy";
  }
  return BuildCheckedTriangleMesh(points, faces, path, report, 0);
}
} // namespace detail
} // namespace tubevote
