/*=========================================================================
 *  MakeReportData and WriteReportPage (tvReportPage.h): the page holds its
 *  data, renderer and script, and text from the run cannot end its scripts.
 *=========================================================================*/
#include "tvReportPage.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace
{
tubevote::RunFolder
SmallRun(const std::string & inputName)
{
  tubevote::RunFolder run;
  run.folder = "out";
  run.graph = nlohmann::json::parse(R"({"units": "mm", "vertices": [
      {"id": 0, "position": [0, 0, 0], "radius": 1.5}, {"id": 1, "position": [1, 2, 3], "radius": 2.5}],
    "edges": [[0, 1]], "branches": [[0, 1]], "branchMeasurements": [{"id": 0, "length": 3.74}],
    "components": [{"id": 0}], "timings": [{"step": "read mesh", "seconds": 0.5}]})");
  run.graph["run"] = { { "input", inputName }, { "tubevoteVersion", "0.1.0" } };
  return run;
}

std::string
Read(const fs::path & p)
{
  std::ifstream     in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
} // namespace

TEST(ReportPage, DataHoldsTheGraphTablesAndSurface)
{
  tubevote::DisplaySurface surface;
  surface.positions = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  surface.triangles = { 0, 1, 2 };
  surface.inputCells = 10;
  const auto data = tubevote::MakeReportData(SmallRun("scan.off"), &surface, "");
  EXPECT_EQ(data["vertexCount"], 2);
  // 6 float32 = 24 bytes = 32 base64 characters; 2 radii = 8 bytes = 12.
  EXPECT_EQ(data["positions"].get<std::string>().size(), 32u);
  EXPECT_EQ(data["radii"], "AADAPwAAIEA="); // 1.5f, 2.5f little-endian
  EXPECT_EQ(data["branchMeasurements"][0]["length"], 3.74);
  EXPECT_EQ(data["timings"][0]["step"], "read mesh");
  EXPECT_EQ(data["surface"]["kind"], "triangles");
  EXPECT_EQ(data["surface"]["displayCells"], 1);
  EXPECT_EQ(data["surface"]["inputCells"], 10);
  EXPECT_EQ(data["renderer"]["version"], tubevote::ReportRendererVersion());

  const auto missing = tubevote::MakeReportData(SmallRun("scan.off"), nullptr, "the input x is no longer there");
  EXPECT_EQ(missing["surface"]["kind"], "missing");
  EXPECT_EQ(missing["surface"]["note"], "the input x is no longer there");
}

TEST(ReportPage, PageIsSelfContainedAndRunTextCannotEndItsScripts)
{
  const fs::path path = fs::temp_directory_path() / ("tvreport-page-" + std::to_string(::getpid()) + ".html");
  const auto     data = tubevote::MakeReportData(SmallRun("a</script><!--b.off"), nullptr, "");
  tubevote::WriteReportPage(data, path.string());
  const std::string page = Read(path);
  fs::remove(path);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(page.find("three.js " + std::string(tubevote::ReportRendererVersion()) + " (MIT licence)"),
            std::string::npos);
  EXPECT_NE(page.find("id=\"tv-three\""), std::string::npos);
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);
  // Nothing is loaded from elsewhere.
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("href=\"http"), std::string::npos);
  // The input name is in the title (escaped) and in the data, where '<' is \u003c.
  EXPECT_NE(page.find("<title>TubeVote report: a&lt;/script&gt;&lt;!--b.off</title>"), std::string::npos);
  const auto start = page.find("<script type=\"application/json\" id=\"tv-data\">");
  ASSERT_NE(start, std::string::npos);
  const auto body = start + std::string("<script type=\"application/json\" id=\"tv-data\">").size();
  const auto end = page.find("</script>", body);
  const auto json = nlohmann::json::parse(page.substr(body, end - body));
  EXPECT_EQ(json["run"]["input"], "a</script><!--b.off");
}
