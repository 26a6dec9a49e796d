/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// The checks every mesh reader ends with (tvMeshReaderCommon.h): arrays ->
// validated triangle mesh, and the token helpers of the text parsers.
#include "tvMeshReaderCommon.h"

#include "tvInputError.h"

#include "itkTriangleCell.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace tubevote
{
namespace detail
{
namespace
{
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
} // namespace

std::string
FormatCoordinate(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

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

template <typename TFaces>
TriangleMeshType::Pointer
BuildCheckedTriangleMesh(const std::vector<double> & points, const TFaces & faces, const std::string & path,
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

template TriangleMeshType::Pointer
BuildCheckedTriangleMesh<FaceList>(const std::vector<double> &, const FaceList &, const std::string &,
                                   MeshReadReport *, long long);
template TriangleMeshType::Pointer
BuildCheckedTriangleMesh<FaceArrays>(const std::vector<double> &, const FaceArrays &, const std::string &,
                                     MeshReadReport *, long long);
} // namespace detail
} // namespace tubevote
