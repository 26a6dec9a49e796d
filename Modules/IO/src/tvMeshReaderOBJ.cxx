/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// OBJ, parsed here rather than by vtkOBJReader: VTK 9.1's OBJ reader
// segfaults on some damaged files (found by fuzzing: short "v" lines mixed
// with face lines holding stray bytes and empty "4/" references). Only "v"
// (the first 3 values) and "f" lines (the vertex part of "i", "i/j", "i//k",
// "i/j/k"; negative = relative) are used; other lines are ignored.
#include "tvMeshReaderCommon.h"
#include "tvMeshReaders.h"

#include "tvInputError.h"

#include <fstream>

namespace tubevote
{
namespace detail
{
TriangleMeshType::Pointer
ReadOBJMesh(const std::string & path, MeshReadReport * report)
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
        points.push_back(value); // non-finite values are refused by BuildCheckedTriangleMesh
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
  return BuildCheckedTriangleMesh(points, faces, path, report, 1);
}
} // namespace detail
} // namespace tubevote
