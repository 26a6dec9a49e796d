/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvBranchTableIO.h"

#include "tvBranchTableJSON.h"
#include "tvFileUtilities.h"
#include "tvInputError.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace tubevote
{
namespace
{
const char * const BranchColumns =
  "id,component,label,start_vertex,end_vertex,start_type,end_type,length_mm,chord_mm,tortuosity,"
  "mean_radius_mm,min_radius_mm,max_radius_mm,start_radius_mm,end_radius_mm,mean_curvature_per_mm,"
  "max_curvature_per_mm,direction_x,direction_y,direction_z,angle_deg,vertices,closed";
const char * const ComponentColumns =
  "id,label,vertices,edges,branches,junctions,endpoints,cycles,length_mm,bbox_min_x,bbox_min_y,bbox_min_z,"
  "bbox_max_x,bbox_max_y,bbox_max_z,volume_mm3";

/** Shortest round-trip text of a double; "nan", "inf", "-inf" otherwise. */
std::string
Number(double value)
{
  if (std::isnan(value))
    return "nan";
  if (std::isinf(value))
    return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

const char *
EndTypeName(itk::BranchEndType type)
{
  switch (type)
  {
    case itk::BranchEndType::Endpoint:
      return "endpoint";
    case itk::BranchEndType::Junction:
      return "junction";
    case itk::BranchEndType::Cycle:
      return "cycle";
  }
  return "endpoint";
}

std::vector<std::string>
SplitCSV(const std::string & line)
{
  std::vector<std::string> fields;
  std::string              field;
  std::istringstream       in(line);
  while (std::getline(in, field, ','))
    fields.push_back(field);
  if (!line.empty() && line.back() == ',')
    fields.emplace_back();
  return fields;
}

/** Reads the data rows of a CSV file with the given header. */
std::vector<std::vector<std::string>>
ReadRows(const std::string & path, const std::string & header)
{
  detail::CheckReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  std::string   line;
  if (!std::getline(in, line))
    throw InputError(path, "empty file");
  if (!line.empty() && line.back() == '\r')
    line.pop_back();
  if (line != header)
    throw InputError(path, "unexpected header (expected \"" + header + "\")");
  const std::size_t                     columns = SplitCSV(header).size();
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line))
  {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty())
      continue;
    auto fields = SplitCSV(line);
    if (fields.size() != columns)
      throw InputError(path, "row " + std::to_string(rows.size() + 1) + " has " + std::to_string(fields.size()) +
                               " fields, expected " + std::to_string(columns));
    rows.push_back(std::move(fields));
  }
  return rows;
}

double
ToDouble(const std::string & text, const std::string & path, std::size_t row)
{
  if (text == "nan")
    return std::numeric_limits<double>::quiet_NaN();
  if (text == "inf")
    return std::numeric_limits<double>::infinity();
  if (text == "-inf")
    return -std::numeric_limits<double>::infinity();
  double     value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size())
    throw InputError(path, "row " + std::to_string(row) + ": cannot read the number '" + text + "'");
  return value;
}

long long
ToInteger(const std::string & text, const std::string & path, std::size_t row)
{
  long long  value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size())
    throw InputError(path, "row " + std::to_string(row) + ": cannot read the integer '" + text + "'");
  return value;
}

itk::BranchEndType
ToEndType(const std::string & text, const std::string & path, std::size_t row)
{
  if (text == "endpoint")
    return itk::BranchEndType::Endpoint;
  if (text == "junction")
    return itk::BranchEndType::Junction;
  if (text == "cycle")
    return itk::BranchEndType::Cycle;
  throw InputError(path, "row " + std::to_string(row) + ": unknown end type '" + text + "'");
}
} // namespace

std::string
BranchTableHeader()
{
  return BranchColumns;
}

std::string
ComponentTableHeader()
{
  return ComponentColumns;
}

void
WriteBranchTableCSV(const std::vector<itk::BranchMeasurement> & rows, const std::string & path)
{
  std::string text = std::string(BranchColumns) + "\n";
  for (const auto & m : rows)
  {
    text += std::to_string(m.Id) + ',' + std::to_string(m.ComponentId) + ',' + std::to_string(m.Label) + ',' +
            std::to_string(m.StartVertex) + ',' + std::to_string(m.EndVertex) + ',' + EndTypeName(m.StartType) +
            ',' + EndTypeName(m.EndType);
    for (double v : { m.Length, m.ChordLength, m.Tortuosity, m.MeanRadius, m.MinimumRadius, m.MaximumRadius,
                      m.StartRadius, m.EndRadius, m.MeanCurvature, m.MaximumCurvature, m.ChordDirection[0],
                      m.ChordDirection[1], m.ChordDirection[2], m.AngleToReferenceAxis })
    {
      text += ',' + Number(v);
    }
    text += ',' + std::to_string(m.NumberOfVertices) + ',' + (m.Closed ? "1" : "0") + '\n';
  }
  detail::WriteWholeFile(path, text);
}

void
WriteComponentTableCSV(const std::vector<itk::ComponentSummary> & rows, const std::string & path)
{
  std::string text = std::string(ComponentColumns) + "\n";
  for (const auto & s : rows)
  {
    text += std::to_string(s.Id) + ',' + std::to_string(s.Label) + ',' + std::to_string(s.NumberOfVertices) + ',' +
            std::to_string(s.NumberOfEdges) + ',' + std::to_string(s.NumberOfBranches) + ',' +
            std::to_string(s.NumberOfJunctions) + ',' + std::to_string(s.NumberOfEndpoints) + ',' +
            std::to_string(s.NumberOfCycles);
    for (double v : { s.TotalLength, s.BoundingBoxMinimum[0], s.BoundingBoxMinimum[1], s.BoundingBoxMinimum[2],
                      s.BoundingBoxMaximum[0], s.BoundingBoxMaximum[1], s.BoundingBoxMaximum[2], s.Volume })
    {
      text += ',' + Number(v);
    }
    text += '\n';
  }
  detail::WriteWholeFile(path, text);
}

std::vector<itk::BranchMeasurement>
ReadBranchTableCSV(const std::string & path)
{
  const auto                          rows = ReadRows(path, BranchColumns);
  std::vector<itk::BranchMeasurement> result;
  result.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    const auto &           f = rows[r];
    const std::size_t      row = r + 1;
    itk::BranchMeasurement m;
    auto                   u = [&](std::size_t k) {
      const long long v = ToInteger(f[k], path, row);
      if (v < 0)
        throw InputError(path, "row " + std::to_string(row) + ": negative id '" + f[k] + "'");
      return static_cast<std::size_t>(v);
    };
    auto d = [&](std::size_t k) { return ToDouble(f[k], path, row); };
    m.Id = u(0);
    m.ComponentId = u(1);
    m.Label = static_cast<int>(ToInteger(f[2], path, row));
    m.StartVertex = u(3);
    m.EndVertex = u(4);
    m.StartType = ToEndType(f[5], path, row);
    m.EndType = ToEndType(f[6], path, row);
    m.Length = d(7);
    m.ChordLength = d(8);
    m.Tortuosity = d(9);
    m.MeanRadius = d(10);
    m.MinimumRadius = d(11);
    m.MaximumRadius = d(12);
    m.StartRadius = d(13);
    m.EndRadius = d(14);
    m.MeanCurvature = d(15);
    m.MaximumCurvature = d(16);
    for (unsigned int k = 0; k < 3; ++k)
      m.ChordDirection[k] = d(17 + k);
    m.AngleToReferenceAxis = d(20);
    m.NumberOfVertices = u(21);
    m.Closed = u(22) != 0;
    result.push_back(m);
  }
  return result;
}

std::vector<itk::ComponentSummary>
ReadComponentTableCSV(const std::string & path)
{
  const auto                         rows = ReadRows(path, ComponentColumns);
  std::vector<itk::ComponentSummary> result;
  result.reserve(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    const auto &          f = rows[r];
    const std::size_t     row = r + 1;
    itk::ComponentSummary s;
    auto                  u = [&](std::size_t k) { return static_cast<std::size_t>(ToInteger(f[k], path, row)); };
    auto                  d = [&](std::size_t k) { return ToDouble(f[k], path, row); };
    s.Id = u(0);
    s.Label = static_cast<int>(ToInteger(f[1], path, row));
    s.NumberOfVertices = u(2);
    s.NumberOfEdges = u(3);
    s.NumberOfBranches = u(4);
    s.NumberOfJunctions = u(5);
    s.NumberOfEndpoints = u(6);
    s.NumberOfCycles = u(7);
    s.TotalLength = d(8);
    for (unsigned int k = 0; k < 3; ++k)
    {
      s.BoundingBoxMinimum[k] = d(9 + k);
      s.BoundingBoxMaximum[k] = d(12 + k);
    }
    s.Volume = d(15);
    result.push_back(s);
  }
  return result;
}

namespace detail
{
OrderedJson
BranchMeasurementsToJSON(const std::vector<itk::BranchMeasurement> & rows)
{
  OrderedJson list = OrderedJson::array();
  for (const auto & m : rows)
  {
    OrderedJson item;
    item["id"] = m.Id;
    item["component"] = m.ComponentId;
    item["label"] = m.Label;
    item["startVertex"] = m.StartVertex;
    item["endVertex"] = m.EndVertex;
    item["startType"] = EndTypeName(m.StartType);
    item["endType"] = EndTypeName(m.EndType);
    item["closed"] = m.Closed;
    item["numberOfVertices"] = m.NumberOfVertices;
    item["length"] = m.Length;
    item["chordLength"] = m.ChordLength;
    item["tortuosity"] = m.Tortuosity; // NaN is written as null
    item["meanRadius"] = m.MeanRadius;
    item["minimumRadius"] = m.MinimumRadius;
    item["maximumRadius"] = m.MaximumRadius;
    item["startRadius"] = m.StartRadius;
    item["endRadius"] = m.EndRadius;
    item["meanCurvature"] = m.MeanCurvature;
    item["maximumCurvature"] = m.MaximumCurvature;
    item["chordDirection"] = { m.ChordDirection[0], m.ChordDirection[1], m.ChordDirection[2] };
    item["angleToReferenceAxis"] = m.AngleToReferenceAxis;
    list.push_back(std::move(item));
  }
  return list;
}

OrderedJson
ComponentSummariesToJSON(const std::vector<itk::ComponentSummary> & rows)
{
  OrderedJson list = OrderedJson::array();
  for (const auto & s : rows)
  {
    OrderedJson item;
    item["id"] = s.Id;
    item["label"] = s.Label;
    item["numberOfVertices"] = s.NumberOfVertices;
    item["numberOfEdges"] = s.NumberOfEdges;
    item["numberOfBranches"] = s.NumberOfBranches;
    item["numberOfJunctions"] = s.NumberOfJunctions;
    item["numberOfEndpoints"] = s.NumberOfEndpoints;
    item["numberOfCycles"] = s.NumberOfCycles;
    item["totalLength"] = s.TotalLength;
    item["boundingBoxMinimum"] = { s.BoundingBoxMinimum[0], s.BoundingBoxMinimum[1], s.BoundingBoxMinimum[2] };
    item["boundingBoxMaximum"] = { s.BoundingBoxMaximum[0], s.BoundingBoxMaximum[1], s.BoundingBoxMaximum[2] };
    item["volume"] = s.Volume;
    list.push_back(std::move(item));
  }
  return list;
}
} // namespace detail
} // namespace tubevote
