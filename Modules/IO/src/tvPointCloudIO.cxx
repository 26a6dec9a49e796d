/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvPointCloudIO.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"
#include "tvPLYStructure.h"
#include "tvVTKErrorCapture.h"

#include <vtkDataArray.h>
#include <vtkPLYReader.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace tubevote
{
namespace
{
bool
IsTextCloudExtension(const std::string & ext)
{
  return ext == ".xyz" || ext == ".txt" || ext == ".pts" || ext == ".asc";
}

long long
PLYFaceCount(const std::string & path)
{
  return detail::ReadPLYHeader(path).Count("face");
}

struct CloudData
{
  std::vector<std::array<double, 3>> Points;
  std::vector<std::array<double, 3>> Normals;
};

// Text clouds: no library reads "x y z [nx ny nz]" lines (VTK's
// vtkSimplePointsReader takes only x y z and reports no errors), so this
// small parser is written by hand; it checks every value.
CloudData
ReadTextCloud(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  CloudData     data;
  std::string   line;
  std::size_t   lineNumber = 0;
  int           valuesPerLine = 0;
  long long     announcedCount = -1;
  while (std::getline(in, line))
  {
    ++lineNumber;
    const auto hash = line.find('#');
    if (hash != std::string::npos)
    {
      line.erase(hash);
    }
    for (char & c : line)
    {
      if (c == ',' || c == ';' || c == '\t' || c == '\r')
      {
        c = ' ';
      }
    }
    std::istringstream       words(line);
    std::vector<std::string> tokens;
    std::string              t;
    while (words >> t)
    {
      tokens.push_back(t);
    }
    if (tokens.empty())
    {
      continue;
    }
    if (tokens.size() == 1 && data.Points.empty() && announcedCount < 0 && valuesPerLine == 0)
    {
      char *          end = nullptr;
      const long long n = std::strtoll(tokens[0].c_str(), &end, 10);
      if (*end == '\0' && n >= 0)
      {
        announcedCount = n; // .pts point-count line
        continue;
      }
    }
    if (tokens.size() != 3 && tokens.size() != 6)
    {
      throw InputError(path,
                       "line " + std::to_string(lineNumber) + ": expected 3 values (x y z) or 6 (x y z nx ny nz), found " +
                         std::to_string(tokens.size()));
    }
    if (valuesPerLine == 0)
    {
      valuesPerLine = static_cast<int>(tokens.size());
    }
    else if (valuesPerLine != static_cast<int>(tokens.size()))
    {
      throw InputError(path,
                       "line " + std::to_string(lineNumber) + ": has " + std::to_string(tokens.size()) +
                         " values but earlier lines have " + std::to_string(valuesPerLine));
    }
    double values[6] = { 0, 0, 0, 0, 0, 0 };
    for (std::size_t k = 0; k < tokens.size(); ++k)
    {
      char * end = nullptr;
      values[k] = std::strtod(tokens[k].c_str(), &end);
      if (end == tokens[k].c_str() || *end != '\0')
      {
        throw InputError(path, "line " + std::to_string(lineNumber) + ": cannot parse '" + tokens[k] + "' as a number");
      }
      if (!std::isfinite(values[k]))
      {
        throw InputError(path,
                         "line " + std::to_string(lineNumber) + ": point " + std::to_string(data.Points.size()) +
                           " has a non-finite value (" + tokens[k] + ")");
      }
    }
    data.Points.push_back({ values[0], values[1], values[2] });
    if (valuesPerLine == 6)
    {
      data.Normals.push_back({ values[3], values[4], values[5] });
    }
  }
  if (announcedCount >= 0 && static_cast<std::size_t>(announcedCount) != data.Points.size())
  {
    throw InputError(path,
                     "truncated point cloud: the first line announces " + std::to_string(announcedCount) +
                       " points but the file has " + std::to_string(data.Points.size()));
  }
  return data;
}

CloudData
ReadPLYCloud(const std::string & path)
{
  const long long faces = PLYFaceCount(path);
  if (faces > 0)
  {
    throw InputError(path,
                     "PLY file has " + std::to_string(faces) + " faces: it is a mesh, not a point cloud");
  }
  detail::CheckPLYBody(path, detail::ReadPLYHeader(path));
  detail::VTKErrorCapture capture;
  auto                    reader = vtkSmartPointer<vtkPLYReader>::New();
  capture.Watch(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  if (capture.HasError())
  {
    const std::string message = capture.GetErrorMessage();
    throw InputError(path, "cannot read PLY file" + (message.empty() ? "" : ": " + message));
  }
  CloudData     data;
  vtkPolyData * output = reader->GetOutput();
  if (output == nullptr || output->GetPoints() == nullptr)
  {
    return data;
  }
  const vtkIdType n = output->GetNumberOfPoints();
  data.Points.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    output->GetPoint(i, data.Points[static_cast<std::size_t>(i)].data());
  }
  if (vtkDataArray * normals = output->GetPointData()->GetNormals())
  {
    if (normals->GetNumberOfComponents() == 3 && normals->GetNumberOfTuples() == n)
    {
      data.Normals.resize(static_cast<std::size_t>(n));
      for (vtkIdType i = 0; i < n; ++i)
      {
        normals->GetTuple(i, data.Normals[static_cast<std::size_t>(i)].data());
      }
    }
  }
  return data;
}
} // namespace

bool
IsPointCloudFile(const std::string & path)
{
  detail::CheckReadableFile(path);
  const std::string ext = detail::LowerExtension(path);
  if (IsTextCloudExtension(ext))
  {
    return true;
  }
  if (ext == ".ply")
  {
    return PLYFaceCount(path) == 0;
  }
  return false;
}

itk::OrientedPointSet3::Pointer
BuildPointCloud(const std::vector<std::array<double, 3>> & pointCoordinates,
                const std::vector<std::array<double, 3>> & pointNormals, const std::string & path)
{
  if (pointCoordinates.empty())
  {
    throw InputError(path, "the point cloud has no points");
  }
  const bool hasNormals = !pointNormals.empty();
  if (hasNormals && pointNormals.size() != pointCoordinates.size())
  {
    throw InputError(path, std::to_string(pointNormals.size()) + " normals for " +
                             std::to_string(pointCoordinates.size()) + " points");
  }

  using PointSetType = itk::OrientedPointSet3;
  auto cloud = PointSetType::New();
  auto points = PointSetType::PointsContainer::New();
  auto normals = PointSetType::PointDataContainer::New();
  points->Reserve(pointCoordinates.size());
  normals->Reserve(pointCoordinates.size());
  for (std::size_t i = 0; i < pointCoordinates.size(); ++i)
  {
    PointSetType::PointType     p;
    PointSetType::PixelType     n;
    double                      largest = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (!std::isfinite(pointCoordinates[i][d]))
      {
        throw InputError(path, "point " + std::to_string(i) + " has a non-finite coordinate");
      }
      p[d] = static_cast<float>(pointCoordinates[i][d]);
      if (!std::isfinite(p[d])) // found by fuzzing: 1e80 is a finite double but not a float
      {
        throw InputError(path, "point " + std::to_string(i) + " has a coordinate out of the float range");
      }
      const double nd = hasNormals ? pointNormals[i][d] : 0.0;
      if (!std::isfinite(nd))
      {
        throw InputError(path, "point " + std::to_string(i) + " has a non-finite normal");
      }
      largest = std::max(largest, std::abs(nd));
    }
    if (hasNormals && largest == 0.0)
    {
      throw InputError(path, "point " + std::to_string(i) + " has a zero-length normal");
    }
    // Scale by the largest component first: squaring 1e200 (or 1e-200)
    // would overflow (or underflow) the length.
    double length2 = 0.0;
    for (unsigned int d = 0; d < 3; ++d)
    {
      const double nd = hasNormals ? pointNormals[i][d] / largest : 0.0;
      length2 += nd * nd;
    }
    const double length = std::sqrt(length2); // in [1, sqrt(3)] when there are normals
    for (unsigned int d = 0; d < 3; ++d)
    {
      n[d] = static_cast<float>(hasNormals ? pointNormals[i][d] / largest / length : 0.0);
    }
    points->SetElement(i, p);
    normals->SetElement(i, n);
  }
  cloud->SetPoints(points);
  cloud->SetPointData(normals);
  return cloud;
}

itk::OrientedPointSet3::Pointer
ReadPointCloud(const std::string & path, PointCloudReadReport * report)
{
  detail::CheckReadableFile(path);
  const std::string ext = detail::LowerExtension(path);
  CloudData         data;
  std::string       format;
  if (ext == ".ply")
  {
    data = ReadPLYCloud(path);
    format = "PLY";
  }
  else if (IsTextCloudExtension(ext))
  {
    data = ReadTextCloud(path);
    format = "text";
  }
  else
  {
    throw InputError(path, "unsupported point-cloud extension '" + ext + "' (supported: .ply .xyz .txt .pts .asc)");
  }
  const bool hasNormals = !data.Normals.empty();
  auto       cloud = BuildPointCloud(data.Points, data.Normals, path);
  if (report != nullptr)
  {
    report->numberOfPoints = data.Points.size();
    report->hasNormals = hasNormals;
    report->format = format;
  }
  return cloud;
}

} // namespace tubevote
