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
#include "itkOFFMeshIO.h"
#include "itkTriangleCell.h"

#include <vtkCellArray.h>
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

namespace tubevote
{
namespace
{
using FaceList = std::vector<std::vector<long long>>;

std::string
FormatCoordinate(double v)
{
  std::ostringstream s;
  s << v;
  return s.str();
}

// ---------------------------------------------------------------------------
// OFF. Read with ITK's OFFMeshIO, after a structural check: OFFMeshIO does
// not detect truncation (it reads past the end and keeps garbage), reads
// "nan" as a stream failure, and would misread extra per-vertex values. The
// check below walks the file line by line exactly as OFFMeshIO does, so a
// file that passes it is read correctly by ITK, and every other file gets a
// one-line InputError.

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

void
CheckOFFStructure(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  std::string   line;
  std::getline(in, line);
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
    if (!std::getline(in, line))
    {
      throw InputError(path, "truncated OFF file: missing the 'numVertices numFaces numEdges' line");
    }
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
  for (long long v = 0; v < numberOfVertices; ++v)
  {
    if (!std::getline(in, line))
    {
      throw InputError(path,
                       "truncated OFF file: the header announces " + std::to_string(numberOfVertices) +
                         " vertices but the file ends after " + std::to_string(v));
    }
    ++lineNumber;
    const auto tokens = Tokens(line);
    if (tokens.size() != 3)
    {
      throw InputError(path,
                       "line " + std::to_string(lineNumber) + ": vertex " + std::to_string(v) + " has " +
                         std::to_string(tokens.size()) + " values, expected 'x y z' (one vertex per line)");
    }
    for (const auto & t : tokens)
    {
      double value = 0.0;
      if (!ParseDouble(t, value))
      {
        throw InputError(path,
                         "line " + std::to_string(lineNumber) + ": vertex " + std::to_string(v) +
                           " has an unparsable coordinate '" + t + "'");
      }
      if (!std::isfinite(value))
      {
        throw InputError(path, "vertex " + std::to_string(v) + " has a non-finite coordinate (" + t + ")");
      }
    }
  }
  for (long long f = 0; f < numberOfFaces; ++f)
  {
    if (!std::getline(in, line))
    {
      throw InputError(path,
                       "truncated OFF file: the header announces " + std::to_string(numberOfFaces) +
                         " faces but the file ends after " + std::to_string(f));
    }
    ++lineNumber;
    const auto tokens = Tokens(line);
    long long  size = -1;
    if (tokens.empty() || !ParseInteger(tokens[0], size) || size < 0)
    {
      throw InputError(path,
                       "line " + std::to_string(lineNumber) + ": face " + std::to_string(f) +
                         " does not start with its vertex count");
    }
    if (static_cast<long long>(tokens.size()) < size + 1)
    {
      throw InputError(path,
                       "line " + std::to_string(lineNumber) + ": face " + std::to_string(f) + " announces " +
                         std::to_string(size) + " vertices but lists " + std::to_string(tokens.size() - 1));
    }
    for (long long k = 1; k <= size; ++k)
    {
      long long id = -1;
      if (!ParseInteger(tokens[k], id))
      {
        throw InputError(path,
                         "line " + std::to_string(lineNumber) + ": face " + std::to_string(f) +
                           " has an unparsable vertex id '" + tokens[k] + "'");
      }
      if (id < 0 || id >= numberOfVertices)
      {
        throw InputError(path,
                         "face " + std::to_string(f) + " references vertex " + std::to_string(id) +
                           " but the mesh has " + std::to_string(numberOfVertices) + " vertices");
      }
    }
  }
}

TriangleMeshType::Pointer
ReadOFF(const std::string & path, MeshReadReport * report)
{
  CheckOFFStructure(path);
  using PolygonMeshType = itk::Mesh<float, 3>;
  using ReaderType = itk::MeshFileReader<PolygonMeshType>;
  auto reader = ReaderType::New();
  reader->SetFileName(path);
  reader->SetMeshIO(itk::OFFMeshIO::New());
  try
  {
    reader->Update();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw InputError(path, detail::OneLine(e.GetDescription()));
  }
  const PolygonMeshType * mesh = reader->GetOutput();
  std::vector<double>     points;
  points.reserve(3 * mesh->GetNumberOfPoints());
  for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
  {
    for (unsigned int d = 0; d < 3; ++d)
    {
      points.push_back(it.Value()[d]);
    }
  }
  FaceList faces;
  if (mesh->GetCells() != nullptr)
  {
    faces.reserve(mesh->GetNumberOfCells());
    for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
    {
      const auto * cell = it.Value();
      faces.emplace_back(cell->PointIdsBegin(), cell->PointIdsEnd());
    }
  }
  if (report != nullptr)
  {
    report->format = "OFF";
  }
  return BuildTriangleMesh(points, faces, path, report);
}

// ---------------------------------------------------------------------------
// VTK readers (PLY, OBJ, legacy VTK, VTP, ASCII STL).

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

TriangleMeshType::Pointer
BuildTriangleMeshImpl(const std::vector<double> & points, const FaceList & faces, const std::string & path,
                      MeshReadReport * report, long long displayedIndexBase);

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
  if (first != "solid")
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
  if (text.find("facet") == std::string::npos)
  {
    throw InputError(path, "not a valid STL file: starts with 'solid' but has no 'facet' and the wrong size for binary STL");
  }
  auto reader = vtkSmartPointer<vtkSTLReader>::New();
  return ReadWithVTK(path, reader, "STL (ASCII)", report);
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
TriangleMeshType::Pointer
BuildTriangleMeshImpl(const std::vector<double> & points, const FaceList & faces, const std::string & path,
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
    }
    pointContainer->SetElement(i, p);
  }
  mesh->SetPoints(pointContainer);

  using CellType = TriangleMeshType::CellType;
  using TriangleType = itk::TriangleCell<CellType>;
  MeshReadReport counts;
  counts.numberOfPoints = numberOfPoints;
  counts.numberOfInputFaces = faces.size();
  TriangleMeshType::CellIdentifier cellId = 0;
  for (const auto & face : faces)
  {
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
      TriangleMeshType::CellAutoPointer cell;
      cell.TakeOwnership(new TriangleType);
      for (unsigned int c = 0; c < 3; ++c)
      {
        cell->SetPointId(c, static_cast<TriangleMeshType::PointIdentifier>(ids[c]));
      }
      mesh->SetCell(cellId++, cell);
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
    return ReadWithVTK(path, vtkSmartPointer<vtkOBJReader>::New(), "OBJ", out, 1);
  }
  if (ext == ".vtk")
  {
    CheckMagic(path, "# vtk DataFile", "legacy VTK");
    auto reader = vtkSmartPointer<vtkPolyDataReader>::New();
    {
      detail::VTKErrorCapture capture;
      reader->SetFileName(path.c_str());
      if (!reader->IsFilePolyData())
      {
        throw InputError(path, "legacy VTK file does not hold POLYDATA (a surface mesh is required)");
      }
    }
    return ReadWithVTK(path, reader, "VTK legacy", out);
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
