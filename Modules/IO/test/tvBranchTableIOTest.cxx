/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// branches.csv / components.csv and the "branchMeasurements" / "components"
// of centerline.json (issue 8): read back and compared with the measurements.
#include "itkCenterlineGraphMeasurements.h"
#include "tvBranchTableIO.h"
#include "tvCenterlineGraphIO.h"
#include "tvInputError.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{
namespace fs = std::filesystem;
using itk::CenterlineGraph;

/** A Y (label 3: three branches at a junction) and a ring (label 7). */
CenterlineGraph::Pointer
MakeGraph()
{
  auto g = CenterlineGraph::New();
  auto add = [&](double x, double y, double z, double r, int label) {
    CenterlineGraph::Vertex v;
    v.Position[0] = x;
    v.Position[1] = y;
    v.Position[2] = z;
    v.Radius = r;
    v.Label = label;
    return g->AddVertex(v);
  };
  const auto j = add(0, 0, 0, 2.0, 3);
  auto       prev = j;
  for (int k = 1; k <= 4; ++k)
  {
    const auto v = add(0.1 * k * k, 0, -2.0 * k, 2.0 - 0.1 * k, 3);
    g->AddEdge(prev, v);
    prev = v;
  }
  for (const double sx : { 1.0, -1.0 })
  {
    prev = j;
    for (int k = 1; k <= 3; ++k)
    {
      const auto v = add(sx * 1.5 * k, 0.2 * k, 1.5 * k, 1.5, 3);
      g->AddEdge(prev, v);
      prev = v;
    }
  }
  const int n = 8;
  const auto first = g->GetNumberOfVertices();
  for (int k = 0; k < n; ++k)
  {
    const double a = 2.0 * 3.14159265358979323846 * k / n;
    add(30 + 5 * std::cos(a), 5 * std::sin(a), 0.0, 1.0, 7);
  }
  for (int k = 0; k < n; ++k)
    g->AddEdge(first + k, first + (k + 1) % n);
  return g;
}

std::string
Slurp(const std::string & path)
{
  std::ifstream     in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void
ExpectSame(double a, double b)
{
  if (std::isnan(a))
    EXPECT_TRUE(std::isnan(b));
  else
    EXPECT_EQ(a, b); // shortest round-trip form: exact
}

fs::path
WorkDir(const std::string & name)
{
  const fs::path dir = fs::temp_directory_path() / ("tvBranchTableIOTest-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
} // namespace

TEST(BranchTableIO, BranchesCSVReadsBackExactly)
{
  const auto graph = MakeGraph();
  itk::Vector<double, 3> axis;
  axis[0] = 1.0;
  axis[1] = 0.0;
  axis[2] = 1.0;
  const auto rows = itk::MeasureBranches(graph, axis);
  ASSERT_EQ(rows.size(), 4u);
  const auto dir = WorkDir("branches");
  const auto path = (dir / "branches.csv").string();
  tubevote::WriteBranchTableCSV(rows, path);
  const auto back = tubevote::ReadBranchTableCSV(path);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    const auto & a = rows[i];
    const auto & b = back[i];
    EXPECT_EQ(a.Id, b.Id);
    EXPECT_EQ(a.ComponentId, b.ComponentId);
    EXPECT_EQ(a.Label, b.Label);
    EXPECT_EQ(a.StartVertex, b.StartVertex);
    EXPECT_EQ(a.EndVertex, b.EndVertex);
    EXPECT_EQ(a.StartType, b.StartType);
    EXPECT_EQ(a.EndType, b.EndType);
    EXPECT_EQ(a.Closed, b.Closed);
    EXPECT_EQ(a.NumberOfVertices, b.NumberOfVertices);
    for (auto f : { &itk::BranchMeasurement::Length, &itk::BranchMeasurement::ChordLength,
                    &itk::BranchMeasurement::Tortuosity, &itk::BranchMeasurement::MeanRadius,
                    &itk::BranchMeasurement::MinimumRadius, &itk::BranchMeasurement::MaximumRadius,
                    &itk::BranchMeasurement::StartRadius, &itk::BranchMeasurement::EndRadius,
                    &itk::BranchMeasurement::MeanCurvature, &itk::BranchMeasurement::MaximumCurvature,
                    &itk::BranchMeasurement::AngleToReferenceAxis })
      ExpectSame(a.*f, b.*f);
    for (unsigned int k = 0; k < 3; ++k)
      ExpectSame(a.ChordDirection[k], b.ChordDirection[k]);
  }
  // Labels per component, the ring's undefined values.
  EXPECT_EQ(back[0].Label, 3);
  EXPECT_EQ(back[3].Label, 7);
  EXPECT_TRUE(back[3].Closed);
  EXPECT_TRUE(std::isnan(back[3].AngleToReferenceAxis));
  // Deterministic bytes.
  const auto again = (dir / "again.csv").string();
  tubevote::WriteBranchTableCSV(itk::MeasureBranches(graph, axis), again);
  EXPECT_EQ(Slurp(path), Slurp(again));
  EXPECT_EQ(Slurp(path).substr(0, Slurp(path).find('\n')), tubevote::BranchTableHeader());
}

TEST(BranchTableIO, ComponentsCSVReadsBackExactly)
{
  const auto graph = MakeGraph();
  const auto rows = itk::SummarizeComponents(graph);
  ASSERT_EQ(rows.size(), 2u);
  const auto path = (WorkDir("components") / "components.csv").string();
  tubevote::WriteComponentTableCSV(rows, path);
  const auto back = tubevote::ReadComponentTableCSV(path);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    EXPECT_EQ(rows[i].Id, back[i].Id);
    EXPECT_EQ(rows[i].Label, back[i].Label);
    EXPECT_EQ(rows[i].NumberOfVertices, back[i].NumberOfVertices);
    EXPECT_EQ(rows[i].NumberOfEdges, back[i].NumberOfEdges);
    EXPECT_EQ(rows[i].NumberOfBranches, back[i].NumberOfBranches);
    EXPECT_EQ(rows[i].NumberOfJunctions, back[i].NumberOfJunctions);
    EXPECT_EQ(rows[i].NumberOfEndpoints, back[i].NumberOfEndpoints);
    EXPECT_EQ(rows[i].NumberOfCycles, back[i].NumberOfCycles);
    EXPECT_EQ(rows[i].TotalLength, back[i].TotalLength);
    EXPECT_EQ(rows[i].Volume, back[i].Volume);
    for (unsigned int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(rows[i].BoundingBoxMinimum[k], back[i].BoundingBoxMinimum[k]);
      EXPECT_EQ(rows[i].BoundingBoxMaximum[k], back[i].BoundingBoxMaximum[k]);
    }
  }
  EXPECT_EQ(back[0].Label, 3);
  EXPECT_EQ(back[0].NumberOfBranches, 3u);
  EXPECT_EQ(back[1].Label, 7);
  EXPECT_EQ(back[1].NumberOfCycles, 1u);
}

TEST(BranchTableIO, CenterlineJSONHasTheSameRows)
{
  const auto                  graph = MakeGraph();
  tubevote::GraphFileMetadata meta;
  meta.referenceAxis[0] = 0.0;
  meta.referenceAxis[1] = 1.0;
  meta.referenceAxis[2] = 0.0;
  meta.extraction = { { "componentsDroppedBySize", 2.0 }, { "minimumComponentLength", 5.0 } };
  const auto path = (WorkDir("json") / "centerline.json").string();
  tubevote::WriteCenterlineGraphJSON(*graph, path, meta);
  const auto json = nlohmann::json::parse(Slurp(path));
  itk::Vector<double, 3> axis;
  axis.Fill(0.0);
  axis[1] = 1.0;
  const auto rows = itk::MeasureBranches(graph, axis);
  ASSERT_EQ(json["branchMeasurements"].size(), rows.size());
  ASSERT_EQ(json["branches"].size(), rows.size()); // the id lists stay
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    const auto & j = json["branchMeasurements"][i];
    EXPECT_EQ(j["id"].get<std::size_t>(), rows[i].Id);
    EXPECT_EQ(j["label"].get<int>(), rows[i].Label);
    EXPECT_EQ(j["startVertex"].get<std::size_t>(), rows[i].StartVertex);
    EXPECT_EQ(j["endVertex"].get<std::size_t>(), rows[i].EndVertex);
    EXPECT_EQ(j["length"].get<double>(), rows[i].Length);
    EXPECT_EQ(j["meanRadius"].get<double>(), rows[i].MeanRadius);
    EXPECT_EQ(j["numberOfVertices"].get<std::size_t>(), rows[i].NumberOfVertices);
    if (std::isnan(rows[i].AngleToReferenceAxis))
      EXPECT_TRUE(j["angleToReferenceAxis"].is_null());
    else
      EXPECT_EQ(j["angleToReferenceAxis"].get<double>(), rows[i].AngleToReferenceAxis);
  }
  ASSERT_EQ(json["components"].size(), 2u);
  EXPECT_EQ(json["components"][0]["label"], 3);
  EXPECT_EQ(json["components"][1]["label"], 7);
  EXPECT_EQ(json["extraction"]["componentsDroppedBySize"], 2.0);
  tubevote::GraphFileMetadata back;
  tubevote::ReadCenterlineGraphJSON(path, &back);
  ASSERT_EQ(back.extraction.size(), 2u);
  EXPECT_EQ(back.extraction[1].first, "minimumComponentLength");
  EXPECT_EQ(back.extraction[1].second, 5.0);
}

TEST(BranchTableIO, BadFilesThrow)
{
  const auto dir = WorkDir("bad");
  EXPECT_THROW(tubevote::ReadBranchTableCSV((dir / "missing.csv").string()), tubevote::InputError);
  {
    std::ofstream((dir / "header.csv").string()) << "id,length\n0,1\n";
  }
  EXPECT_THROW(tubevote::ReadBranchTableCSV((dir / "header.csv").string()), tubevote::InputError);
  {
    std::ofstream((dir / "short.csv").string()) << tubevote::BranchTableHeader() << "\n0,0,0\n";
  }
  EXPECT_THROW(tubevote::ReadBranchTableCSV((dir / "short.csv").string()), tubevote::InputError);
}
