/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#include "tvCenterlineGraphIO.h"

#include "itkCenterlineGraphMeasurements.h"
#include "tvBranchTableJSON.h"

#include "tvFileUtilities.h"
#include "tvInputError.h"
#include "tvRunIdFieldData.h"
#include "tvVTKErrorCapture.h"

#include <nlohmann/json.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataWriter.h>

#include <cerrno>

#include <cmath>
#include <deque>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace tubevote
{
namespace
{
using Json = nlohmann::ordered_json;
using GraphType = itk::CenterlineGraph;

const char * const MarkupsSchema =
  "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
  "markups-schema-v1.0.3.json#";

Json
ParseJSONFile(const std::string & path)
{
  detail::CheckReadableFile(path);
  try
  {
    return Json::parse(detail::ReadWholeFile(path));
  }
  catch (const Json::exception & e)
  {
    throw InputError(path, std::string("invalid JSON: ") + e.what());
  }
}

double
NumberField(const Json & object, const char * key, const std::string & path, const std::string & where,
            bool required)
{
  const auto it = object.find(key);
  if (it == object.end())
  {
    if (required)
    {
      throw InputError(path, where + " has no \"" + key + "\"");
    }
    return 0.0;
  }
  if (!it->is_number())
  {
    throw InputError(path, where + ": \"" + key + "\" is not a number");
  }
  return it->get<double>();
}
} // namespace

// ---------------------------------------------------------------------------
void
WriteCenterlineGraphVTP(const GraphType & graph, const std::string & path, const std::string & runId)
{
  const std::size_t n = graph.GetNumberOfVertices();
  auto              points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(n));
  auto radius = vtkSmartPointer<vtkDoubleArray>::New();
  radius->SetName("Radius");
  auto accumulation = vtkSmartPointer<vtkDoubleArray>::New();
  accumulation->SetName("Accumulation");
  auto confidence = vtkSmartPointer<vtkDoubleArray>::New();
  confidence->SetName("Confidence");
  auto label = vtkSmartPointer<vtkIntArray>::New();
  label->SetName("Label");
  for (auto * array : std::initializer_list<vtkDataArray *>{ radius, accumulation, confidence, label })
  {
    array->SetNumberOfComponents(1);
    array->SetNumberOfTuples(static_cast<vtkIdType>(n));
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto & v = graph.GetVertex(i);
    const auto   id = static_cast<vtkIdType>(i);
    points->SetPoint(id, v.Position[0], v.Position[1], v.Position[2]);
    radius->SetValue(id, v.Radius);
    accumulation->SetValue(id, v.Accumulation);
    confidence->SetValue(id, v.Confidence);
    label->SetValue(id, v.Label);
  }

  // VTK orders cell data verts first, then lines.
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto branchId = vtkSmartPointer<vtkIntArray>::New();
  branchId->SetName("BranchId");
  for (std::size_t i = 0; i < n; ++i)
  {
    if (graph.GetDegree(i) == 0)
    {
      const vtkIdType id = static_cast<vtkIdType>(i);
      verts->InsertNextCell(1, &id);
      branchId->InsertNextValue(-1);
    }
  }
  const auto branches = graph.GetBranches();
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    lines->InsertNextCell(static_cast<vtkIdType>(branches[b].size()));
    for (const auto id : branches[b])
    {
      lines->InsertCellPoint(static_cast<vtkIdType>(id));
    }
    branchId->InsertNextValue(static_cast<int>(b));
  }

  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(points);
  polyData->SetVerts(verts);
  polyData->SetLines(lines);
  polyData->GetPointData()->AddArray(radius);
  polyData->GetPointData()->AddArray(accumulation);
  polyData->GetPointData()->AddArray(confidence);
  polyData->GetPointData()->AddArray(label);
  polyData->GetPointData()->SetActiveScalars("Radius");
  polyData->GetCellData()->AddArray(branchId);
  detail::AddRunIdFieldData(polyData, runId);

  detail::VTKErrorCapture capture;
  auto                    writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  capture.Watch(writer);
  writer->SetFileName(path.c_str());
  writer->SetInputData(polyData);
  writer->SetDataModeToBinary();
  errno = 0;
  if (writer->Write() == 0 || capture.HasError())
  {
    detail::ThrowVTKWriteError(path, writer->GetErrorCode(), errno);
  }
}

// ---------------------------------------------------------------------------
void
WriteCenterlineGraphJSON(const GraphType & graph, const std::string & path, const GraphFileMetadata & metadata)
{
  Json root;
  root["format"] = "TubeVote centerline graph";
  root["formatVersion"] = 1;
  root["units"] = metadata.units;
  root["coordinateSystem"] = metadata.coordinateSystem;
  Json vertices = Json::array();
  for (std::size_t i = 0; i < graph.GetNumberOfVertices(); ++i)
  {
    const auto & v = graph.GetVertex(i);
    Json         item;
    item["id"] = i;
    item["position"] = { v.Position[0], v.Position[1], v.Position[2] };
    item["radius"] = v.Radius;
    item["accumulation"] = v.Accumulation;
    item["confidence"] = v.Confidence;
    item["label"] = v.Label;
    vertices.push_back(std::move(item));
  }
  root["vertices"] = std::move(vertices);
  Json edges = Json::array();
  for (const auto & e : graph.GetEdges())
  {
    edges.push_back({ e.first, e.second });
  }
  root["edges"] = std::move(edges);
  const auto branches = graph.GetBranches();
  Json       branchList = Json::array();
  for (const auto & b : branches)
  {
    branchList.push_back(b);
  }
  root["branches"] = std::move(branchList);
  {
    auto measurements = itk::CenterlineGraphMeasurements::New();
    measurements->SetGraph(&graph);
    measurements->SetReferenceAxis(itk::Vector<double, 3>(metadata.referenceAxis));
    measurements->Compute();
    root["branchMeasurements"] = detail::BranchMeasurementsToJSON(measurements->GetBranchMeasurements());
    root["components"] = detail::ComponentSummariesToJSON(measurements->GetComponentSummaries());
  }
  Json parameters = Json::object();
  for (const auto & p : metadata.numericParameters)
  {
    parameters[p.first] = p.second;
  }
  for (const auto & p : metadata.textParameters)
  {
    parameters[p.first] = p.second;
  }
  root["parameters"] = std::move(parameters);
  if (!metadata.run.id.empty())
  {
    Json run;
    run["id"] = metadata.run.id;
    run["tubevoteVersion"] = metadata.run.version;
    run["input"] = metadata.run.inputName;
    if (!metadata.run.inputPath.empty())
      run["inputPath"] = metadata.run.inputPath;
    run["inputBytes"] = metadata.run.inputBytes;
    run["inputCRC32"] = metadata.run.inputCRC32;
    root["run"] = std::move(run);
  }
  if (!metadata.extraction.empty())
  {
    Json extraction = Json::object();
    for (const auto & p : metadata.extraction)
    {
      extraction[p.first] = p.second;
    }
    root["extraction"] = std::move(extraction);
  }
  if (!metadata.timings.empty())
  {
    Json timings = Json::array();
    for (const auto & t : metadata.timings)
      timings.push_back(Json{ { "step", t.first }, { "seconds", t.second } });
    root["timings"] = std::move(timings);
  }
  Json summary;
  summary["numberOfVertices"] = graph.GetNumberOfVertices();
  summary["numberOfEdges"] = graph.GetNumberOfEdges();
  summary["numberOfBranches"] = branches.size();
  summary["numberOfComponents"] = graph.GetNumberOfComponents();
  summary["numberOfCycles"] = graph.GetNumberOfCycles();
  summary["numberOfEndpoints"] = graph.GetEndpoints().size();
  summary["numberOfJunctions"] = graph.GetJunctions().size();
  summary["totalLength"] = graph.GetTotalLength();
  root["summary"] = std::move(summary);
  detail::WriteWholeFile(path, root.dump(2) + "\n");
}

itk::CenterlineGraph::Pointer
ReadCenterlineGraphJSON(const std::string & path, GraphFileMetadata * metadata)
{
  const Json root = ParseJSONFile(path);
  if (!root.is_object())
  {
    throw InputError(path, "the top-level JSON value is not an object");
  }
  const auto vertices = root.find("vertices");
  const auto edges = root.find("edges");
  if (vertices == root.end() || !vertices->is_array())
  {
    throw InputError(path, "no \"vertices\" array");
  }
  if (edges == root.end() || !edges->is_array())
  {
    throw InputError(path, "no \"edges\" array");
  }
  auto graph = GraphType::New();
  for (std::size_t i = 0; i < vertices->size(); ++i)
  {
    const Json &      item = (*vertices)[i];
    const std::string where = "vertex " + std::to_string(i);
    if (!item.is_object())
    {
      throw InputError(path, where + " is not an object");
    }
    const auto id = item.find("id");
    if (id != item.end() && (!id->is_number_integer() || id->get<long long>() != static_cast<long long>(i)))
    {
      throw InputError(path, where + " has \"id\" " + id->dump() + " (ids must be 0, 1, 2, ... in order)");
    }
    const auto position = item.find("position");
    if (position == item.end() || !position->is_array() || position->size() != 3)
    {
      throw InputError(path, where + ": \"position\" must be an array of 3 numbers");
    }
    GraphType::Vertex v;
    for (unsigned int d = 0; d < 3; ++d)
    {
      if (!(*position)[d].is_number())
      {
        throw InputError(path, where + ": \"position\" must be an array of 3 numbers");
      }
      v.Position[d] = (*position)[d].get<double>();
    }
    v.Radius = NumberField(item, "radius", path, where, true);
    v.Accumulation = NumberField(item, "accumulation", path, where, false);
    v.Confidence = NumberField(item, "confidence", path, where, false);
    v.Label = static_cast<int>(NumberField(item, "label", path, where, false));
    graph->AddVertex(v);
  }
  const std::size_t n = graph->GetNumberOfVertices();
  for (std::size_t k = 0; k < edges->size(); ++k)
  {
    const Json & e = (*edges)[k];
    if (!e.is_array() || e.size() != 2 || !e[0].is_number_unsigned() || !e[1].is_number_unsigned())
    {
      throw InputError(path, "edge " + std::to_string(k) + " is not a pair of vertex ids [i, j]");
    }
    const auto a = e[0].get<std::size_t>();
    const auto b = e[1].get<std::size_t>();
    if (a >= n || b >= n)
    {
      throw InputError(path,
                       "edge " + std::to_string(k) + " references vertex " + std::to_string(std::max(a, b)) +
                         " but the graph has " + std::to_string(n) + " vertices");
    }
    graph->AddEdge(a, b);
  }
  if (metadata != nullptr)
  {
    *metadata = GraphFileMetadata();
    if (root.contains("units") && root["units"].is_string())
    {
      metadata->units = root["units"].get<std::string>();
    }
    if (root.contains("coordinateSystem") && root["coordinateSystem"].is_string())
    {
      metadata->coordinateSystem = root["coordinateSystem"].get<std::string>();
    }
    if (root.contains("parameters") && root["parameters"].is_object())
    {
      for (const auto & item : root["parameters"].items())
      {
        if (item.value().is_number())
        {
          metadata->numericParameters.emplace_back(item.key(), item.value().get<double>());
        }
        else if (item.value().is_string())
        {
          metadata->textParameters.emplace_back(item.key(), item.value().get<std::string>());
        }
      }
    }
    if (root.contains("extraction") && root["extraction"].is_object())
    {
      for (const auto & item : root["extraction"].items())
      {
        if (item.value().is_number())
        {
          metadata->extraction.emplace_back(item.key(), item.value().get<double>());
        }
      }
    }
    if (root.contains("timings") && root["timings"].is_array())
    {
      for (const auto & t : root["timings"])
      {
        if (t.is_object() && t.contains("step") && t["step"].is_string() && t.contains("seconds") &&
            t["seconds"].is_number())
          metadata->timings.emplace_back(t["step"].get<std::string>(), t["seconds"].get<double>());
      }
    }
    if (root.contains("run") && root["run"].is_object())
    {
      const Json & run = root["run"];
      auto         text = [&run](const char * key) {
        return run.contains(key) && run[key].is_string() ? run[key].get<std::string>() : std::string();
      };
      metadata->run.id = text("id");
      metadata->run.version = text("tubevoteVersion");
      metadata->run.inputName = text("input");
      metadata->run.inputPath = text("inputPath");
      metadata->run.inputCRC32 = text("inputCRC32");
      if (run.contains("inputBytes") && run["inputBytes"].is_number_unsigned())
        metadata->run.inputBytes = run["inputBytes"].get<std::uint64_t>();
    }
  }
  return graph;
}

// ---------------------------------------------------------------------------
void
WriteCenterlineGraphMarkups(const GraphType & graph, const std::string & path, const std::string & coordinateSystem,
                            const std::string & runId)
{
  double sign = 1.0;
  if (coordinateSystem == "RAS")
  {
    sign = -1.0; // the graph is in LPS: RAS = (-x, -y, z)
  }
  else if (coordinateSystem != "LPS")
  {
    throw InputError(path, "unknown markups coordinate system '" + coordinateSystem + "' (use LPS or RAS)");
  }
  Json root;
  root["@schema"] = MarkupsSchema;
  Json       markups = Json::array();
  const auto branches = graph.GetBranches();
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    Json markup;
    markup["type"] = "Curve";
    markup["name"] = "Branch " + std::to_string(b);
    markup["coordinateSystem"] = coordinateSystem;
    markup["coordinateUnits"] = "mm";
    markup["locked"] = false;
    markup["fixedNumberOfControlPoints"] = false;
    markup["labelFormat"] = "%N-%d";
    markup["lastUsedControlPointNumber"] = branches[b].size();
    Json controlPoints = Json::array();
    Json radii = Json::array();
    for (std::size_t k = 0; k < branches[b].size(); ++k)
    {
      const auto & v = graph.GetVertex(branches[b][k]);
      Json         point;
      point["id"] = std::to_string(k + 1);
      point["label"] = "B" + std::to_string(b) + "-" + std::to_string(k + 1);
      point["description"] = "vertex " + std::to_string(branches[b][k]);
      point["position"] = { sign * v.Position[0], sign * v.Position[1], v.Position[2] };
      point["orientation"] = { 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0 };
      point["selected"] = true;
      point["locked"] = false;
      point["visibility"] = true;
      point["positionStatus"] = "defined";
      controlPoints.push_back(std::move(point));
      radii.push_back(v.Radius);
    }
    markup["controlPoints"] = std::move(controlPoints);
    Json measurement;
    measurement["name"] = "Radius";
    measurement["enabled"] = true;
    measurement["units"] = "mm";
    measurement["printFormat"] = "%-#4.4g%s";
    measurement["controlPointValues"] = std::move(radii);
    markup["measurements"] = Json::array({ std::move(measurement) });
    markups.push_back(std::move(markup));
  }
  root["markups"] = std::move(markups);
  if (!runId.empty())
    root["tubevote"] = { { "runId", runId } };
  detail::WriteWholeFile(path, root.dump(4) + "\n");
}

// ---------------------------------------------------------------------------
void
WriteCenterlineGraphSWC(const GraphType & graph, const std::string & path, const std::string & units,
                        const std::string & runId)
{
  const std::size_t n = graph.GetNumberOfVertices();
  const auto        adjacency = graph.GetAdjacency();
  const auto        component = graph.GetConnectedComponents();
  std::size_t       numberOfComponents = 0;
  for (const auto c : component)
  {
    numberOfComponents = std::max(numberOfComponents, c + 1);
  }
  // Root of each component: largest radius, smallest id on ties.
  std::vector<long long> root(numberOfComponents, -1);
  for (std::size_t i = 0; i < n; ++i)
  {
    long long & r = root[component[i]];
    if (r < 0 || graph.GetVertex(i).Radius > graph.GetVertex(static_cast<std::size_t>(r)).Radius)
    {
      r = static_cast<long long>(i);
    }
  }
  std::vector<long long>   swcId(n, -1);
  std::vector<long long>   parent(n, -1);
  std::vector<std::size_t> order;
  order.reserve(n);
  std::vector<std::pair<std::size_t, std::size_t>> treeEdges;
  for (std::size_t c = 0; c < numberOfComponents; ++c)
  {
    std::deque<std::size_t> queue{ static_cast<std::size_t>(root[c]) };
    swcId[root[c]] = static_cast<long long>(order.size()) + 1;
    order.push_back(static_cast<std::size_t>(root[c]));
    while (!queue.empty())
    {
      const std::size_t v = queue.front();
      queue.pop_front();
      for (const auto w : adjacency[v])
      {
        if (swcId[w] < 0)
        {
          swcId[w] = static_cast<long long>(order.size()) + 1;
          parent[w] = static_cast<long long>(v);
          order.push_back(w);
          queue.push_back(w);
        }
      }
    }
  }
  std::vector<GraphType::EdgeType> dropped;
  for (const auto & e : graph.GetEdges())
  {
    if (parent[e.first] != static_cast<long long>(e.second) && parent[e.second] != static_cast<long long>(e.first))
    {
      dropped.push_back(e);
    }
  }

  std::ostringstream out;
  out << std::setprecision(17);
  out << "# TubeVote centerline graph (SWC)\n";
  out << "# units: " << units << " (positions and radii)\n";
  out << "# vertices: " << n << ", edges: " << graph.GetNumberOfEdges() << ", trees: " << numberOfComponents
      << " (one per connected component, rooted at its vertex of largest radius)\n";
  out << "# type: 0 (undefined)\n";
  if (!runId.empty())
    out << "# run: " << runId << "\n";
  if (!dropped.empty())
  {
    out << "# cycles broken: " << dropped.size() << " (edges dropped:";
    for (std::size_t k = 0; k < dropped.size(); ++k)
    {
      out << (k == 0 ? " " : ", ") << dropped[k].first << "-" << dropped[k].second;
    }
    out << ")\n";
  }
  out << "# id type x y z radius parent\n";
  for (const auto v : order)
  {
    const auto & vertex = graph.GetVertex(v);
    out << swcId[v] << " 0 " << vertex.Position[0] << " " << vertex.Position[1] << " " << vertex.Position[2] << " "
        << vertex.Radius << " " << (parent[v] < 0 ? -1 : swcId[parent[v]]) << "\n";
  }
  detail::WriteWholeFile(path, out.str());
}

std::vector<SWCRow>
ReadSWC(const std::string & path, std::vector<std::string> * comments)
{
  detail::CheckReadableFile(path);
  std::ifstream       in(path, std::ios::binary);
  std::vector<SWCRow> rows;
  std::map<long long, std::size_t> known;
  std::string         line;
  std::size_t         lineNumber = 0;
  while (std::getline(in, line))
  {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos)
    {
      continue;
    }
    if (line[first] == '#')
    {
      if (comments != nullptr)
      {
        comments->push_back(line);
      }
      continue;
    }
    std::istringstream words(line);
    SWCRow             row;
    std::string        extra;
    if (!(words >> row.id >> row.type >> row.position[0] >> row.position[1] >> row.position[2] >> row.radius >>
          row.parent) ||
        (words >> extra))
    {
      throw InputError(path, "line " + std::to_string(lineNumber) + ": expected 'id type x y z radius parent'");
    }
    if (!std::isfinite(row.position[0]) || !std::isfinite(row.position[1]) || !std::isfinite(row.position[2]) ||
        !std::isfinite(row.radius))
    {
      throw InputError(path, "line " + std::to_string(lineNumber) + ": non-finite value");
    }
    if (row.parent != -1 && known.find(row.parent) == known.end())
    {
      throw InputError(path,
                       "line " + std::to_string(lineNumber) + ": parent " + std::to_string(row.parent) +
                         " is not defined before sample " + std::to_string(row.id));
    }
    if (!known.emplace(row.id, rows.size()).second)
    {
      throw InputError(path, "line " + std::to_string(lineNumber) + ": duplicate sample id " + std::to_string(row.id));
    }
    rows.push_back(row);
  }
  if (rows.empty())
  {
    throw InputError(path, "no SWC samples");
  }
  return rows;
}

} // namespace tubevote
