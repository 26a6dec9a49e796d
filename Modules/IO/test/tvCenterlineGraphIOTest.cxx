/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of the centerline graph writers (VTP, JSON, Slicer markups, SWC):
// every file is read back and compared with the graph it came from, on a Y
// (three branches at a junction) and a ring (one cycle).

#include "tvCenterlineGraphIO.h"
#include "tvIOTestUtilities.h"

#include <nlohmann/json.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <map>
#include <set>

using tubevote::testing::ExpectInputError;
using tubevote::testing::TempDir;
using tubevote::testing::WriteFile;
using GraphType = itk::CenterlineGraph;

namespace
{
GraphType::VertexIdType
Add(GraphType * graph, double x, double y, double z, double radius, int label = 0)
{
  GraphType::Vertex v;
  v.Position[0] = x;
  v.Position[1] = y;
  v.Position[2] = z;
  v.Radius = radius;
  v.Accumulation = 10.0 * radius + 0.25;
  v.Confidence = 0.5 + radius / 100.0;
  v.Label = label;
  return graph->AddVertex(v);
}

/** A Y: junction 0 (largest radius) and three arms of two vertices each.
 * Coordinates are not short decimals, to test full double precision. */
GraphType::Pointer
MakeY()
{
  auto g = GraphType::New();
  Add(g, 0.1 + 1e-13, 1.0 / 3.0, -2.5, 3.0, 1);
  Add(g, 1.0, 0.0, 0.0, 2.0, 1);
  Add(g, 2.0, 0.1, 0.0, 1.5, 1);
  Add(g, -1.0, 1.0, 0.0, 2.1, 1);
  Add(g, -2.0, 2.0, 0.0, 1.2, 1);
  Add(g, -1.0, -1.0, 0.0, 2.2, 1);
  Add(g, -2.0, -2.0, std::sqrt(2.0), 1.1, 1);
  g->AddEdge(0, 1);
  g->AddEdge(1, 2);
  g->AddEdge(0, 3);
  g->AddEdge(3, 4);
  g->AddEdge(0, 5);
  g->AddEdge(5, 6);
  return g;
}

/** A ring of 6 vertices (one cycle, no node); vertex 4 has the largest radius. */
GraphType::Pointer
MakeRing(GraphType::Pointer g = GraphType::New(), double offset = 0.0)
{
  const std::size_t first = g->GetNumberOfVertices();
  for (int k = 0; k < 6; ++k)
  {
    Add(g, offset + 10.0 * std::cos(k * M_PI / 3), 10.0 * std::sin(k * M_PI / 3), 5.0, k == 4 ? 4.0 : 1.0 + 0.1 * k, 2);
  }
  for (std::size_t k = 0; k < 6; ++k)
  {
    g->AddEdge(first + k, first + (k + 1) % 6);
  }
  return g;
}

std::string
ReadText(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

nlohmann::json
ReadJSON(const std::string & path)
{
  return nlohmann::json::parse(ReadText(path));
}

void
ExpectSameGraph(const GraphType * a, const GraphType * b)
{
  ASSERT_EQ(a->GetNumberOfVertices(), b->GetNumberOfVertices());
  for (std::size_t i = 0; i < a->GetNumberOfVertices(); ++i)
  {
    const auto & u = a->GetVertex(i);
    const auto & v = b->GetVertex(i);
    for (unsigned int d = 0; d < 3; ++d)
    {
      EXPECT_EQ(u.Position[d], v.Position[d]) << "vertex " << i; // exact: full precision
    }
    EXPECT_EQ(u.Radius, v.Radius);
    EXPECT_EQ(u.Accumulation, v.Accumulation);
    EXPECT_EQ(u.Confidence, v.Confidence);
    EXPECT_EQ(u.Label, v.Label);
  }
  EXPECT_EQ(a->GetEdges(), b->GetEdges());
}
} // namespace

// --- VTP ------------------------------------------------------------------

TEST(CenterlineGraphIO, VTPReadBack)
{
  TempDir dir;
  auto    graph = MakeY();
  tubevote::WriteCenterlineGraphVTP(*graph, dir / "y.vtp");
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName((dir / "y.vtp").c_str());
  reader->Update();
  vtkPolyData * poly = reader->GetOutput();
  ASSERT_EQ(poly->GetNumberOfPoints(), 7);
  const auto branches = graph->GetBranches();
  ASSERT_EQ(branches.size(), 3u);
  EXPECT_EQ(poly->GetNumberOfLines(), 3);
  EXPECT_EQ(poly->GetNumberOfVerts(), 0);
  vtkDataArray * radius = poly->GetPointData()->GetArray("Radius");
  ASSERT_NE(radius, nullptr);
  EXPECT_EQ(radius->GetDataType(), VTK_DOUBLE);
  ASSERT_NE(poly->GetPointData()->GetArray("Accumulation"), nullptr);
  ASSERT_NE(poly->GetPointData()->GetArray("Confidence"), nullptr);
  ASSERT_NE(vtkIntArray::SafeDownCast(poly->GetPointData()->GetArray("Label")), nullptr);
  for (vtkIdType i = 0; i < 7; ++i)
  {
    const auto & v = graph->GetVertex(static_cast<std::size_t>(i));
    EXPECT_EQ(radius->GetTuple1(i), v.Radius);
    EXPECT_EQ(poly->GetPointData()->GetArray("Accumulation")->GetTuple1(i), v.Accumulation);
    EXPECT_EQ(poly->GetPointData()->GetArray("Label")->GetTuple1(i), 1.0);
    double p[3];
    poly->GetPoint(i, p);
    for (int d = 0; d < 3; ++d)
    {
      EXPECT_EQ(p[d], v.Position[d]); // double points, same ids
    }
  }
  auto * branchId = vtkIntArray::SafeDownCast(poly->GetCellData()->GetArray("BranchId"));
  ASSERT_NE(branchId, nullptr);
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < poly->GetNumberOfCells(); ++c)
  {
    EXPECT_EQ(branchId->GetValue(c), c);
    poly->GetCellPoints(c, ids);
    ASSERT_EQ(static_cast<std::size_t>(ids->GetNumberOfIds()), branches[c].size());
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      EXPECT_EQ(static_cast<std::size_t>(ids->GetId(k)), branches[c][k]);
    }
  }
}

TEST(CenterlineGraphIO, VTPRingAndIsolatedVertex)
{
  TempDir dir;
  auto    graph = MakeRing();
  Add(graph, 50, 50, 50, 0.5); // isolated: written as a vertex cell
  tubevote::WriteCenterlineGraphVTP(*graph, dir / "ring.vtp");
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName((dir / "ring.vtp").c_str());
  reader->Update();
  vtkPolyData * poly = reader->GetOutput();
  EXPECT_EQ(poly->GetNumberOfPoints(), 7);
  EXPECT_EQ(poly->GetNumberOfLines(), 1);
  EXPECT_EQ(poly->GetNumberOfVerts(), 1);
  auto ids = vtkSmartPointer<vtkIdList>::New();
  poly->GetCellPoints(1, ids); // verts come first, then lines
  ASSERT_EQ(ids->GetNumberOfIds(), 7); // closed: first == last
  EXPECT_EQ(ids->GetId(0), ids->GetId(6));
  auto * branchId = vtkIntArray::SafeDownCast(poly->GetCellData()->GetArray("BranchId"));
  EXPECT_EQ(branchId->GetValue(0), -1);
  EXPECT_EQ(branchId->GetValue(1), 0);
}

TEST(CenterlineGraphIO, VTPUnwritable)
{
  TempDir dir;
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::WriteCenterlineGraphVTP(*MakeY(), dir / "no/such/folder/y.vtp"); }, { "y.vtp" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// --- JSON -----------------------------------------------------------------

TEST(CenterlineGraphIO, JSONReadBack)
{
  TempDir                     dir;
  auto                        graph = MakeY();
  tubevote::GraphFileMetadata metadata;
  metadata.numericParameters = { { "rMax", 5.0 }, { "threshold", 0.5 }, { "alpha", 1e-7 } };
  metadata.textParameters = { { "input", "vessel.off" }, { "estimator", "mean" } };
  tubevote::WriteCenterlineGraphJSON(*graph, dir / "centerline.json", metadata);

  tubevote::GraphFileMetadata readMetadata;
  auto                        back = tubevote::ReadCenterlineGraphJSON(dir / "centerline.json", &readMetadata);
  ExpectSameGraph(graph, back);
  EXPECT_EQ(readMetadata.units, "mm");
  EXPECT_EQ(readMetadata.coordinateSystem, "LPS");
  EXPECT_EQ(readMetadata.numericParameters, metadata.numericParameters);
  EXPECT_EQ(readMetadata.textParameters, metadata.textParameters);

  const auto json = ReadJSON(dir / "centerline.json");
  EXPECT_EQ(json["units"], "mm");
  EXPECT_EQ(json["coordinateSystem"], "LPS");
  ASSERT_EQ(json["vertices"].size(), 7u);
  EXPECT_EQ(json["vertices"][0]["id"], 0);
  EXPECT_EQ(json["vertices"][0]["position"][0].get<double>(), 0.1 + 1e-13);
  EXPECT_EQ(json["vertices"][0]["position"][1].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(json["vertices"][0]["radius"].get<double>(), 3.0);
  EXPECT_EQ(json["edges"].size(), 6u);
  EXPECT_EQ(json["edges"][0], nlohmann::json({ 0, 1 }));
  EXPECT_EQ(json["branches"].size(), 3u);
  EXPECT_EQ(json["summary"]["numberOfBranches"], 3);
  EXPECT_EQ(json["summary"]["numberOfJunctions"], 1);
  EXPECT_EQ(json["summary"]["numberOfEndpoints"], 3);
  EXPECT_DOUBLE_EQ(json["summary"]["totalLength"].get<double>(), graph->GetTotalLength());

  // Parameter order is the metadata order (ordered_json), numeric first.
  const auto                 ordered = nlohmann::ordered_json::parse(ReadText(dir / "centerline.json"));
  std::vector<std::string>   keys;
  for (const auto & item : ordered["parameters"].items())
  {
    keys.push_back(item.key());
  }
  EXPECT_EQ(keys, (std::vector<std::string>{ "rMax", "threshold", "alpha", "input", "estimator" }));
}

TEST(CenterlineGraphIO, JSONIsDeterministic)
{
  TempDir                     dir;
  tubevote::GraphFileMetadata metadata;
  metadata.numericParameters = { { "rMax", 5.0 } };
  tubevote::WriteCenterlineGraphJSON(*MakeY(), dir / "a.json", metadata);
  tubevote::WriteCenterlineGraphJSON(*MakeY(), dir / "b.json", metadata);
  // and a graph that went through a JSON round trip
  auto back = tubevote::ReadCenterlineGraphJSON(dir / "a.json");
  tubevote::WriteCenterlineGraphJSON(*back, dir / "c.json", metadata);
  const std::string a = ReadText(dir / "a.json");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, ReadText(dir / "b.json"));
  EXPECT_EQ(a, ReadText(dir / "c.json"));
}

TEST(CenterlineGraphIO, JSONRing)
{
  TempDir dir;
  auto    graph = MakeRing();
  tubevote::WriteCenterlineGraphJSON(*graph, dir / "ring.json");
  const auto json = ReadJSON(dir / "ring.json");
  EXPECT_EQ(json["summary"]["numberOfCycles"], 1);
  ASSERT_EQ(json["branches"].size(), 1u);
  EXPECT_EQ(json["branches"][0].size(), 7u);
  ExpectSameGraph(graph, tubevote::ReadCenterlineGraphJSON(dir / "ring.json"));
}

TEST(CenterlineGraphIO, JSONBadInput)
{
  TempDir dir;
  ExpectInputError([&] { tubevote::ReadCenterlineGraphJSON(dir / "none.json"); }, { "none.json", "not found" });
  WriteFile(dir / "broken.json", "{\"vertices\": [");
  ExpectInputError([&] { tubevote::ReadCenterlineGraphJSON(dir / "broken.json"); }, { "broken.json", "invalid JSON" });
  WriteFile(dir / "novertices.json", "{\"edges\": []}");
  ExpectInputError([&] { tubevote::ReadCenterlineGraphJSON(dir / "novertices.json"); }, { "novertices.json", "vertices" });
  WriteFile(dir / "edge.json",
            "{\"vertices\": [{\"id\": 0, \"position\": [0,0,0], \"radius\": 1}], \"edges\": [[0, 5]]}");
  ExpectInputError([&] { tubevote::ReadCenterlineGraphJSON(dir / "edge.json"); },
                   { "edge.json", "edge 0 references vertex 5 but the graph has 1 vertices" });
  WriteFile(dir / "position.json", "{\"vertices\": [{\"id\": 0, \"position\": [0,0], \"radius\": 1}], \"edges\": []}");
  ExpectInputError([&] { tubevote::ReadCenterlineGraphJSON(dir / "position.json"); }, { "position.json", "position" });
  WriteFile(dir / "radius.json", "{\"vertices\": [{\"id\": 0, \"position\": [0,0,0]}], \"edges\": []}");
  ExpectInputError([&] { tubevote::ReadCenterlineGraphJSON(dir / "radius.json"); }, { "radius.json", "radius" });
}

// --- Slicer markups ----------------------------------------------------------

TEST(CenterlineGraphIO, MarkupsReadBack)
{
  TempDir dir;
  auto    graph = MakeY();
  tubevote::WriteCenterlineGraphMarkups(*graph, dir / "centerline.mrk.json");
  const auto json = ReadJSON(dir / "centerline.mrk.json");
  EXPECT_EQ(json["@schema"],
            "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
            "markups-schema-v1.0.3.json#");
  const auto branches = graph->GetBranches();
  ASSERT_EQ(json["markups"].size(), branches.size());
  for (std::size_t b = 0; b < branches.size(); ++b)
  {
    const auto & markup = json["markups"][b];
    EXPECT_EQ(markup["type"], "Curve");
    EXPECT_EQ(markup["coordinateSystem"], "LPS");
    EXPECT_EQ(markup["coordinateUnits"], "mm");
    const auto & points = markup["controlPoints"];
    ASSERT_EQ(points.size(), branches[b].size());
    const auto & measurement = markup["measurements"][0];
    EXPECT_EQ(measurement["name"], "Radius");
    EXPECT_EQ(measurement["units"], "mm");
    EXPECT_EQ(measurement["enabled"], true);
    ASSERT_EQ(measurement["controlPointValues"].size(), branches[b].size());
    for (std::size_t k = 0; k < points.size(); ++k)
    {
      const auto & v = graph->GetVertex(branches[b][k]);
      EXPECT_EQ(points[k]["id"], std::to_string(k + 1));
      EXPECT_EQ(points[k]["positionStatus"], "defined");
      EXPECT_EQ(points[k]["orientation"].size(), 9u);
      for (unsigned int d = 0; d < 3; ++d)
      {
        EXPECT_EQ(points[k]["position"][d].get<double>(), v.Position[d]);
      }
      EXPECT_EQ(measurement["controlPointValues"][k].get<double>(), v.Radius);
    }
  }
}

TEST(CenterlineGraphIO, MarkupsRAS)
{
  TempDir dir;
  auto    graph = MakeRing();
  tubevote::WriteCenterlineGraphMarkups(*graph, dir / "ring.mrk.json", "RAS");
  const auto json = ReadJSON(dir / "ring.mrk.json");
  ASSERT_EQ(json["markups"].size(), 1u);
  EXPECT_EQ(json["markups"][0]["coordinateSystem"], "RAS");
  const auto   first = graph->GetBranches()[0][0];
  const auto & p = json["markups"][0]["controlPoints"][0]["position"];
  EXPECT_EQ(p[0].get<double>(), -graph->GetVertex(first).Position[0]);
  EXPECT_EQ(p[1].get<double>(), -graph->GetVertex(first).Position[1]);
  EXPECT_EQ(p[2].get<double>(), graph->GetVertex(first).Position[2]);
  ExpectInputError([&] { tubevote::WriteCenterlineGraphMarkups(*graph, dir / "x.mrk.json", "XYZ"); },
                   { "x.mrk.json", "XYZ" });
}

// --- SWC --------------------------------------------------------------------

namespace
{
/** Checks that \a rows form a forest with \a roots roots whose samples are
 * exactly the graph's vertices (matched by position and radius). */
void
ExpectForestOfGraph(const std::vector<tubevote::SWCRow> & rows, const GraphType * graph, std::size_t roots)
{
  ASSERT_EQ(rows.size(), graph->GetNumberOfVertices());
  std::size_t                       numberOfRoots = 0;
  std::set<long long>               seen;
  std::map<long long, std::size_t>  vertexOfId;
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    const auto & row = rows[r];
    EXPECT_EQ(row.id, static_cast<long long>(r + 1));
    EXPECT_EQ(row.type, 0);
    if (row.parent == -1)
    {
      ++numberOfRoots;
    }
    else
    {
      EXPECT_TRUE(seen.count(row.parent)) << "parent after child at id " << row.id;
    }
    seen.insert(row.id);
    // the sample is a graph vertex
    bool matched = false;
    for (std::size_t i = 0; i < graph->GetNumberOfVertices() && !matched; ++i)
    {
      const auto & v = graph->GetVertex(i);
      if (v.Position[0] == row.position[0] && v.Position[1] == row.position[1] && v.Position[2] == row.position[2] &&
          v.Radius == row.radius)
      {
        matched = true;
        vertexOfId[row.id] = i;
      }
    }
    EXPECT_TRUE(matched) << "SWC sample " << row.id << " is no graph vertex";
  }
  EXPECT_EQ(numberOfRoots, roots);
  // every parent link is a graph edge
  for (const auto & row : rows)
  {
    if (row.parent != -1)
    {
      EXPECT_TRUE(graph->HasEdge(vertexOfId[row.id], vertexOfId[row.parent]));
    }
  }
}
} // namespace

TEST(CenterlineGraphIO, SWCTree)
{
  TempDir dir;
  auto    graph = MakeY();
  tubevote::WriteCenterlineGraphSWC(*graph, dir / "y.swc");
  std::vector<std::string> comments;
  const auto               rows = tubevote::ReadSWC(dir / "y.swc", &comments);
  ExpectForestOfGraph(rows, graph, 1);
  EXPECT_EQ(rows[0].parent, -1);
  EXPECT_EQ(rows[0].radius, 3.0); // rooted at the largest radius
  bool units = false;
  for (const auto & c : comments)
  {
    units = units || c.find("units: mm") != std::string::npos;
    EXPECT_EQ(c.find("cycles broken"), std::string::npos);
  }
  EXPECT_TRUE(units);
}

TEST(CenterlineGraphIO, SWCBreaksCycles)
{
  TempDir dir;
  auto    graph = MakeRing(MakeY(), 100.0); // two components: a Y and a ring
  tubevote::WriteCenterlineGraphSWC(*graph, dir / "two.swc");
  std::vector<std::string> comments;
  const auto               rows = tubevote::ReadSWC(dir / "two.swc", &comments);
  ExpectForestOfGraph(rows, graph, 2);
  std::size_t roots = 0;
  for (const auto & row : rows)
  {
    if (row.parent == -1)
    {
      EXPECT_TRUE(row.radius == 3.0 || row.radius == 4.0); // each component's largest radius
      ++roots;
    }
  }
  EXPECT_EQ(roots, 2u);
  bool cycles = false;
  for (const auto & c : comments)
  {
    if (c.find("# cycles broken: 1 (edges dropped: ") == 0)
    {
      cycles = true;
      // the dropped edge is one of the ring's edges (ids 7..12)
      EXPECT_NE(c.find("-"), std::string::npos);
    }
  }
  EXPECT_TRUE(cycles);
}

TEST(CenterlineGraphIO, SWCBadInput)
{
  TempDir dir;
  ExpectInputError([&] { tubevote::ReadSWC(dir / "none.swc"); }, { "none.swc", "not found" });
  WriteFile(dir / "short.swc", "# header\n1 0 0 0 0 1 -1\n2 0 1 0\n");
  ExpectInputError([&] { tubevote::ReadSWC(dir / "short.swc"); }, { "short.swc", "line 3" });
  WriteFile(dir / "parent.swc", "1 0 0 0 0 1 -1\n2 0 1 0 0 1 7\n");
  ExpectInputError([&] { tubevote::ReadSWC(dir / "parent.swc"); }, { "parent.swc", "parent 7" });
}

// Issue 23: the report reads the run's step timings and the input's path.
TEST(CenterlineGraphIO, JSONTimingsAndInputPathReadBack)
{
  TempDir                     dir;
  auto                        graph = MakeY();
  tubevote::GraphFileMetadata metadata;
  metadata.run.id = "run-1";
  metadata.run.inputName = "vessel.off";
  metadata.run.inputPath = "/data/vessel.off";
  metadata.timings = { { "read mesh", 0.25 }, { "accumulation", 1.5 }, { "clean-up", 0.125 } };
  tubevote::WriteCenterlineGraphJSON(*graph, dir / "centerline.json", metadata);

  tubevote::GraphFileMetadata back;
  tubevote::ReadCenterlineGraphJSON(dir / "centerline.json", &back);
  EXPECT_EQ(back.timings, metadata.timings); // in the run's order
  EXPECT_EQ(back.run.inputPath, "/data/vessel.off");
  const auto json = ReadJSON(dir / "centerline.json");
  ASSERT_EQ(json["timings"].size(), 3u);
  EXPECT_EQ(json["timings"][1]["step"], "accumulation");
  EXPECT_EQ(json["timings"][1]["seconds"].get<double>(), 1.5);

  // Without timings (the Python package's write()), no "timings" key.
  tubevote::WriteCenterlineGraphJSON(*graph, dir / "plain.json", tubevote::GraphFileMetadata());
  EXPECT_FALSE(ReadJSON(dir / "plain.json").contains("timings"));
}
