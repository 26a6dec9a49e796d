/*=========================================================================
 *  The 3D Slicer CLI module: the --xml description, the wrapper, the
 *  return-parameter file (every declared value, in volume, mesh and
 *  every-label runs) and the progress tags, on the real binary.
 *
 *  What Slicer relies on (see Applications/tubevote/tvSlicerModule.cxx):
 *  `EXE --xml` prints a description its ModuleDescriptionParser accepts;
 *  Slicer then runs `EXE --returnparameterfile F --<longflag> value ...`,
 *  reads `name = value` lines from F and the last <filter-progress> of stdout.
 *=========================================================================*/
#include "itkCenterlineGraph.h"
#include "itkImage.h"
#include "itkImageRegionIterator.h"
#include "tvCenterlineGraphIO.h"
#include "tvSlicerTestUtilities.h"
#include "tvTriangleMesh.h"
#include "tvTubeTree.h"
#include "tvVoxelize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <regex>
#include <set>

using namespace tvtest;
using tubevote::testing::TubeTree;

namespace
{
/** stdout of `tubevote ARGUMENTS` (the --xml description). */
std::string
Xml(std::vector<std::string> arguments)
{
  arguments.insert(arguments.begin(), TUBEVOTE_EXECUTABLE);
  const auto r = RunProgram(arguments);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return r.out;
}

/** One parameter of the description. */
struct Parameter
{
  std::string tag, attributes, name, flag, longflag, channel, body;
};

std::vector<Parameter>
Parameters(const std::string & xml)
{
  static const std::regex block(
    R"(<(integer|float|double|boolean|string|directory|file|image|geometry|pointfile|transform|table|point|region|)"
    R"(integer-vector|float-vector|double-vector|string-vector|string-enumeration|integer-enumeration|)"
    R"(float-enumeration|double-enumeration)(\s[^>]*)?>([\s\S]*?)</\1>)");
  auto field = [](const std::string & body, const std::string & tag) {
    const std::regex f("<" + tag + R"((?:\s[^>]*)?>\s*([^<]*?)\s*</)" + tag + ">");
    std::smatch      m;
    return std::regex_search(body, m, f) ? m[1].str() : std::string();
  };
  std::vector<Parameter> list;
  for (std::sregex_iterator it(xml.begin(), xml.end(), block), end; it != end; ++it)
  {
    Parameter p;
    p.tag = (*it)[1];
    p.attributes = (*it)[2];
    p.body = (*it)[3];
    p.name = field(p.body, "name");
    p.flag = field(p.body, "flag");
    p.longflag = field(p.body, "longflag");
    p.channel = field(p.body, "channel");
    list.push_back(p);
  }
  return list;
}

bool
IsReturnParameter(const Parameter & p)
{
  return p.channel == "output" && p.flag.empty() && p.longflag.empty() &&
         p.body.find("<index>") == std::string::npos;
}

/** A small Y-branch mask (0.5 mm voxels) written to `path`. */
void
WriteYMask(const fs::path & path)
{
  const auto mask = tubevote::testing::Voxelize(TubeTree::MakeYBranch(), itk::Vector<double, 3>(0.5));
  WriteImageFile(mask.GetPointer(), path);
}

double
EdgeLengthSum(const itk::CenterlineGraph & g)
{
  double sum = 0.0;
  for (const auto & e : g.GetEdges())
    sum += g.GetVertex(e.first).Position.EuclideanDistanceTo(g.GetVertex(e.second).Position);
  return sum;
}

/** A two-label map (label 3: a tube of radius 2.5 mm along z; label 7: one
 * of radius 2 mm along x, 12 mm away) on a 0.5 mm grid, written to `path`. */
void
WriteTwoLabelMap(const fs::path & path)
{
  const TubeTree a = TubeTree::MakeCylinder(30.0, 2.5, TubeTree::MakeVector(0, 0, 1));
  tubevote::testing::Point3 c(0.0);
  c[1] = 12.0;
  const TubeTree                      b = TubeTree::MakeCylinder(24.0, 2.0, TubeTree::MakeVector(1, 0, 0), c);
  tubevote::testing::VoxelizeOptions options;
  options.Spacing.Fill(0.5);
  options.ExplicitGeometry = true;
  options.Origin[0] = -18.0;
  options.Origin[1] = -8.0;
  options.Origin[2] = -20.0;
  options.Size[0] = 73;
  options.Size[1] = 57;
  options.Size[2] = 81;
  const auto ma = tubevote::testing::Voxelize(a, options);
  const auto mb = tubevote::testing::Voxelize(b, options);
  using LabelImage = itk::Image<unsigned char, 3>;
  auto map = LabelImage::New();
  map->CopyInformation(ma);
  map->SetRegions(ma->GetLargestPossibleRegion());
  map->Allocate(true);
  itk::ImageRegionIterator<LabelImage> it(map, map->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
    it.Set(ma->GetPixel(it.GetIndex()) ? 3 : (mb->GetPixel(it.GetIndex()) ? 7 : 0));
  WriteImageFile(map.GetPointer(), path);
}

/** The Y-branch phantom's surface (0.5 mm edges), written as ASCII OFF. */
void
WriteYBranchMesh(const fs::path & path)
{
  const auto    mesh = tubevote::testing::MakeTubeMesh(TubeTree::MakeYBranch());
  std::ofstream out(path);
  out << std::setprecision(9) << "OFF\n" << mesh.vertices.size() << " " << mesh.faces.size() << " 0\n";
  for (const auto & v : mesh.vertices)
    out << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const auto & f : mesh.faces)
    out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
}

/** A number of centerline.json's "parameters". */
double
NumericParameter(const tubevote::GraphFileMetadata & meta, const std::string & name)
{
  for (const auto & p : meta.numericParameters)
    if (p.first == name)
      return p.second;
  ADD_FAILURE() << "no parameter " << name << " in centerline.json";
  return std::numeric_limits<double>::quiet_NaN();
}

/** Runs `arguments` as Slicer does (the wrapper, --returnparameterfile F)
 * and checks F against the description and the run's centerline.json:
 * every declared return parameter is there once, in its declared type's
 * format (integer: decimal digits; double: a finite number read back whole),
 * vertexCount and branchCount are the graph's, totalLength is its summed
 * edge length. Returns the values and the graph's metadata. */
std::map<std::string, std::string>
RunAndCheckReturnParameters(const std::vector<std::string> & arguments, const fs::path & dir, const fs::path & json,
                            tubevote::GraphFileMetadata & meta)
{
  const fs::path           params = dir / "slicer.params";
  std::vector<std::string> command{ TUBEVOTE_SLICER_WRAPPER, "--returnparameterfile", params.string() };
  command.insert(command.end(), arguments.begin(), arguments.end());
  CommandOptions options{ 300.0 };
  options.workingDirectory = dir.string();
  const auto r = RunProgram(command, options);
  EXPECT_EQ(r.exitCode, 0) << r.err << "\n" << r.out;
  const auto values = ReadReturnParameters(params);

  std::set<std::string> declared;
  for (const auto & p : Parameters(Xml({ "--xml" })))
  {
    if (!IsReturnParameter(p))
      continue;
    declared.insert(p.name);
    const auto it = values.find(p.name);
    if (it == values.end())
    {
      ADD_FAILURE() << p.name << " (" << p.tag << ") is declared but missing from the return-parameter file";
      continue;
    }
    const std::string & text = it->second;
    if (p.tag == "integer")
    {
      EXPECT_TRUE(std::regex_match(text, std::regex("-?[0-9]+"))) << p.name << " = '" << text << "' is not an integer";
    }
    else if (p.tag == "double" || p.tag == "float")
    {
      char *       end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      EXPECT_TRUE(!text.empty() && *end == '\0' && std::isfinite(value))
        << p.name << " = '" << text << "' is not a finite number";
    }
    else
    {
      ADD_FAILURE() << "no format check for the return type <" << p.tag << "> of " << p.name;
    }
  }
  // The description's return values, as the Slicer module documents them.
  EXPECT_EQ(declared, (std::set<std::string>{ "vertexCount", "branchCount", "totalLength", "rmaxUsed" }));
  for (const auto & v : values)
    EXPECT_EQ(declared.count(v.first), 1u) << v.first << " is returned but not declared";

  const auto graph = tubevote::ReadCenterlineGraphJSON(json.string(), &meta);
  EXPECT_GT(graph->GetNumberOfVertices(), 0u);
  if (values.count("vertexCount") == 1 && values.count("branchCount") == 1 && values.count("totalLength") == 1)
  {
    EXPECT_EQ(std::stoull(values.at("vertexCount")), graph->GetNumberOfVertices());
    EXPECT_EQ(std::stoull(values.at("branchCount")), graph->GetBranches().size());
    // The shortest round-trip form: the value of centerline.json exactly.
    EXPECT_DOUBLE_EQ(std::stod(values.at("totalLength")), graph->GetTotalLength());
    EXPECT_NEAR(std::stod(values.at("totalLength")), EdgeLengthSum(*graph), 1e-9 * EdgeLengthSum(*graph));
  }
  return values;
}
} // namespace

TEST(SlicerModule, XmlFromBothEntryPointsIsIdenticalAndWellFormed)
{
  const auto top = Xml({ "--xml" });
  const auto sub = Xml({ "centerline", "--xml" });
  EXPECT_EQ(top, sub);
  ASSERT_EQ(top.rfind("<?xml", 0), 0u) << "stdout must be the XML only";
  EXPECT_NE(top.find("<executable>"), std::string::npos);
  // Raw strings keep no HTML entities: CDATA is not decoded by Slicer.
  EXPECT_EQ(top.find("&auml;"), std::string::npos);
  EXPECT_EQ(top.find("&uuml;"), std::string::npos);
}

TEST(SlicerModule, XmlValidatesAgainstTheSubsetSchema)
{
  if (std::string(TUBEVOTE_XMLLINT).empty() || !fs::exists(TUBEVOTE_XMLLINT))
    GTEST_SKIP() << "xmllint not found";
  const auto dir = TestFolder();
  using Arguments = std::vector<std::string>;
  for (const auto & entry : { std::make_pair("--xml", Arguments{ "--xml" }),
                              std::make_pair("centerline --xml", Arguments{ "centerline", "--xml" }) })
  {
    const fs::path file = dir / "module.xml";
    std::ofstream(file) << Xml(entry.second);
    const auto r = RunProgram({ TUBEVOTE_XMLLINT, "--noout", "--schema", TUBEVOTE_SLICER_XSD, file.string() });
    EXPECT_EQ(r.exitCode, 0) << entry.first << ":\n" << r.err;
  }
}

TEST(SlicerModule, SchemaRejectsWhatSlicersParserRejects)
{
  if (std::string(TUBEVOTE_XMLLINT).empty() || !fs::exists(TUBEVOTE_XMLLINT))
    GTEST_SKIP() << "xmllint not found";
  const auto        dir = TestFolder();
  const std::string good = Xml({ "--xml" });
  auto replaced = [&](const std::string & from, const std::string & to) {
    std::string s = good;
    const auto  at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos)
      s.replace(at, from.size(), to);
    return s;
  };
  const std::vector<std::pair<std::string, std::string>> broken = {
    { "hyphen in a long flag", replaced("<longflag>inputVolume</longflag>", "<longflag>input-volume</longflag>") },
    { "upper-case coordinate system", replaced("coordinateSystem=\"lps\"", "coordinateSystem=\"LPS\"") },
    { "image type model", replaced("<image type=\"label\"", "<image type=\"model\"") },
    { "duplicate name", replaced("<name>outputRadius</name>", "<name>outputConfidence</name>") },
    { "unknown element", replaced("<label>Input model</label>", "<label>Input model</label><help>x</help>") },
    { "image without channel", replaced("<label>Radius map</label>\n      <channel>output</channel>",
                                        "<label>Radius map</label>") },
  };
  for (const auto & b : broken)
  {
    const fs::path file = dir / "broken.xml";
    std::ofstream(file) << b.second;
    const auto r = RunProgram({ TUBEVOTE_XMLLINT, "--noout", "--schema", TUBEVOTE_SLICER_XSD, file.string() });
    EXPECT_NE(r.exitCode, 0) << "schema accepted: " << b.first;
  }
}

TEST(SlicerModule, ParametersFollowTheExecutionModelRules)
{
  const auto xml = Xml({ "--xml" });
  const auto parameters = Parameters(xml);
  ASSERT_GE(parameters.size(), 10u);
  const auto help = RunProgram({ TUBEVOTE_EXECUTABLE, "centerline", "--help" });
  ASSERT_EQ(help.exitCode, 0);

  const std::regex        identifier("[_A-Za-z][_A-Za-z0-9]*");
  std::set<std::string>   names, longflags;
  std::size_t             returned = 0;
  for (const auto & p : parameters)
  {
    SCOPED_TRACE(p.tag + " " + p.name);
    EXPECT_TRUE(std::regex_match(p.name, identifier));
    EXPECT_TRUE(names.insert(p.name).second) << "duplicate name";
    EXPECT_NE(p.body.find("<label>"), std::string::npos);
    EXPECT_NE(p.body.find("<description>"), std::string::npos);
    EXPECT_EQ(p.body.find("<index>"), std::string::npos) << "no positional parameters: Slicer would append them";
    if (IsReturnParameter(p))
    {
      ++returned;
      EXPECT_TRUE(p.tag == "integer" || p.tag == "float" || p.tag == "double" || p.tag == "string" ||
                  p.tag == "boolean")
        << "return parameters are plain values";
      continue;
    }
    ASSERT_FALSE(p.longflag.empty()) << "every input/output parameter has a long flag";
    EXPECT_TRUE(std::regex_match(p.longflag, identifier)) << "Slicer drops modules whose long flags have '-'";
    EXPECT_TRUE(longflags.insert(p.longflag).second) << "duplicate long flag";
    // The real CLI knows the flag (CLI11 lists every alias in --help).
    const std::regex inHelp("--" + p.longflag + R"((?![-_A-Za-z0-9]))");
    EXPECT_TRUE(std::regex_search(help.out, inHelp)) << "--" << p.longflag << " is not a tubevote centerline option";
    if (p.tag == "image" || p.tag == "geometry" || p.tag == "pointfile" || p.tag == "file")
    {
      EXPECT_TRUE(p.channel == "input" || p.channel == "output") << "file-like parameters need a channel";
    }
    if (p.tag == "pointfile")
    {
      EXPECT_NE(p.attributes.find("coordinateSystem=\"lps\""), std::string::npos);
      EXPECT_NE(p.attributes.find("fileExtensions=\".mrk.json\""), std::string::npos);
    }
    if (p.tag == "geometry")
    {
      EXPECT_NE(p.attributes.find("type=\"model\""), std::string::npos);
    }
  }
  EXPECT_EQ(returned, 4u);
}

TEST(SlicerModule, WrapperPrintsTheSameXmlAndFindsTubevote)
{
  const auto dir = TestFolder();
  ASSERT_TRUE(fs::exists(TUBEVOTE_SLICER_WRAPPER)) << TUBEVOTE_SLICER_WRAPPER;
  // Slicer only takes extension-less files (Linux, macOS) as CLI executables.
  EXPECT_EQ(fs::path(TUBEVOTE_SLICER_WRAPPER).filename().string().find('.'), std::string::npos);
  const auto expected = Xml({ "--xml" });
  const auto wrapped = RunProgram({ TUBEVOTE_SLICER_WRAPPER, "--xml" });
  EXPECT_EQ(wrapped.exitCode, 0) << wrapped.err;
  EXPECT_EQ(wrapped.out, expected);

  // A copy in a folder of its own, told where tubevote is.
  const fs::path alone = dir / "modules" / "TubeVoteCenterline";
  fs::create_directories(alone.parent_path());
  fs::copy_file(TUBEVOTE_SLICER_WRAPPER, alone);
  // Only PATH=/usr/bin:/bin and the variable, as `env -i` would leave.
  CommandOptions bare{ 300.0 };
  bare.clearEnvironment = true;
  bare.environment["PATH"] = "/usr/bin:/bin";
  CommandOptions told = bare;
  told.environment["TUBEVOTE_EXECUTABLE"] = TUBEVOTE_EXECUTABLE;
  const auto byVariable = RunProgram({ alone.string(), "--xml" }, told);
  EXPECT_EQ(byVariable.exitCode, 0) << byVariable.err;
  EXPECT_EQ(byVariable.out, expected);
  // And not told: a clear message and exit 127.
  const auto lost = RunProgram({ alone.string(), "--xml" }, bare);
  EXPECT_EQ(lost.exitCode, 127);
  EXPECT_NE(lost.err.find("cannot find the tubevote executable"), std::string::npos) << lost.err;
}

TEST(SlicerModule, RunAsSlicerDoesReturnParametersAndProgress)
{
  const auto dir = TestFolder();
  const fs::path mask = dir / "y.nrrd";
  WriteYMask(mask);
  const fs::path params = dir / "slicer.params";
  // The command line Slicer builds: the wrapper, --returnparameterfile, then
  // every parameter with its long flag (scalars always, with their value).
  const auto r = RunProgram({ TUBEVOTE_SLICER_WRAPPER,
                              "--returnparameterfile", params.string(),
                              "--inputVolume", mask.string(),
                              "--rmax", "0",
                              "--confidenceThreshold", "0.5",
                              "--outputCurve", (dir / "curve.mrk.json").string(),
                              "--outputModel", (dir / "model.vtp").string(),
                              "--labelmapOut", (dir / "branches.nrrd").string(),
                              "--outputConfidence", (dir / "confidence.nrrd").string(),
                              "--outputRadius", (dir / "radius.nrrd").string(),
                              "--outputAccumulation", (dir / "accumulation.nrrd").string(),
                              "--outputDir", (dir / "all").string() });
  ASSERT_EQ(r.exitCode, 0) << r.err << "\n" << r.out;
  for (const char * f : { "curve.mrk.json", "model.vtp", "branches.nrrd", "confidence.nrrd", "radius.nrrd",
                          "accumulation.nrrd", "all/centerline.json" })
    EXPECT_TRUE(fs::exists(dir / f)) << f;

  // Return parameters: every declared one, matching centerline.json.
  const auto values = ReadReturnParameters(params);
  for (const auto & p : Parameters(Xml({ "--xml" })))
    if (IsReturnParameter(p))
      EXPECT_EQ(values.count(p.name), 1u) << p.name << " missing from the return-parameter file";
  tubevote::GraphFileMetadata meta;
  const auto graph = tubevote::ReadCenterlineGraphJSON((dir / "all" / "centerline.json").string(), &meta);
  const auto json = ReadText(dir / "all" / "centerline.json");
  ASSERT_GT(graph->GetNumberOfVertices(), 0u);
  EXPECT_EQ(std::stoul(values.at("vertexCount")), graph->GetNumberOfVertices());
  EXPECT_EQ(std::stoul(values.at("branchCount")), graph->GetBranches().size());
  EXPECT_NEAR(std::stod(values.at("totalLength")), EdgeLengthSum(*graph), 1e-3 * EdgeLengthSum(*graph) + 1e-6);
  double rmax = 0.0;
  for (const auto & p : meta.numericParameters)
    if (p.first == "rmax")
      rmax = p.second;
  EXPECT_GT(rmax, 0.0);
  EXPECT_NEAR(std::stod(values.at("rmaxUsed")), rmax, 1e-4 * rmax);
  // The automatic r_max: 1.2 x the largest inscribed ball (trunk radius 2 mm).
  EXPECT_NEAR(rmax, 1.2 * 2.0, 1.2 * 0.5 + 1e-6);

  // Progress: only tags on stdout, values in [0, 1], non-decreasing, and
  // every <filter-start> closed by a <filter-end>.
  std::istringstream lines(r.out);
  std::string        line;
  while (std::getline(lines, line))
    EXPECT_EQ(line.rfind("<", 0), 0u) << "non-tag line on stdout under Slicer: '" << line << "'";
  const std::regex progress(R"(<filter-progress>([^<]*)</filter-progress>)");
  double           last = -1.0;
  std::size_t      count = 0;
  for (std::sregex_iterator it(r.out.begin(), r.out.end(), progress), end; it != end; ++it)
  {
    const double value = std::stod((*it)[1]);
    EXPECT_GE(value, 0.0);
    EXPECT_LE(value, 1.0);
    EXPECT_GE(value, last) << "progress went back";
    last = value;
    ++count;
  }
  EXPECT_GT(count, 5u);
  auto occurrences = [&](const std::string & tag) {
    std::size_t n = 0;
    for (auto at = r.out.find(tag); at != std::string::npos; at = r.out.find(tag, at + 1))
      ++n;
    return n;
  };
  EXPECT_GE(occurrences("<filter-start>"), 3u);
  EXPECT_EQ(occurrences("<filter-start>"), occurrences("<filter-end>"));
  const auto lastEnd = r.out.rfind("</filter-end>");
  ASSERT_NE(lastEnd, std::string::npos);
  EXPECT_EQ(r.out.find('<', lastEnd + 1), std::string::npos) << "the run ends with <filter-end>";
}

// Every return value the description declares, in every kind of run: a
// volume (r_max estimated), a mesh (r_max given) and every label of a label
// map (one r_max per label; rmaxUsed is the largest).
TEST(SlicerModule, ReturnParameterFileOfAVolumeRun)
{
  const auto dir = TestFolder();
  WriteYMask(dir / "y.nrrd");
  tubevote::GraphFileMetadata meta;
  const auto values = RunAndCheckReturnParameters(
    { "--inputVolume", (dir / "y.nrrd").string(), "--outputDir", (dir / "out").string() }, dir,
    dir / "out" / "centerline.json", meta);
  ASSERT_EQ(values.count("rmaxUsed"), 1u);
  const double rmax = std::stod(values.at("rmaxUsed"));
  EXPECT_DOUBLE_EQ(rmax, NumericParameter(meta, "rmax"));
  EXPECT_NEAR(rmax, 1.2 * 2.0, 1.2 * 0.5); // 1.2 x the largest inscribed ball (trunk radius 2 mm)
}

TEST(SlicerModule, ReturnParameterFileOfAMeshRun)
{
  const auto dir = TestFolder();
  WriteYBranchMesh(dir / "y.off");
  tubevote::GraphFileMetadata meta;
  const auto values = RunAndCheckReturnParameters(
    { "--inputModel", (dir / "y.off").string(), "--rmax", "3", "--outputDir", (dir / "out").string() }, dir,
    dir / "out" / "centerline.json", meta);
  ASSERT_EQ(values.count("rmaxUsed"), 1u);
  EXPECT_EQ(std::stod(values.at("rmaxUsed")), 3.0); // as given
  EXPECT_DOUBLE_EQ(NumericParameter(meta, "rmax"), 3.0);
}

TEST(SlicerModule, ReturnParameterFileOfEveryLabelRun)
{
  const auto dir = TestFolder();
  WriteTwoLabelMap(dir / "labels.nrrd");
  tubevote::GraphFileMetadata meta;
  const auto values = RunAndCheckReturnParameters(
    { "--inputVolume", (dir / "labels.nrrd").string(), "--label", "all", "--outputDir", (dir / "out").string() }, dir,
    dir / "out" / "centerline.json", meta);
  ASSERT_EQ(values.count("rmaxUsed"), 1u);
  const double rmax = std::stod(values.at("rmaxUsed"));
  const double rmax3 = NumericParameter(meta, "rmax.label3");
  const double rmax7 = NumericParameter(meta, "rmax.label7");
  EXPECT_DOUBLE_EQ(rmax, std::max(rmax3, rmax7));
  EXPECT_NEAR(rmax3, 1.2 * 2.5, 1.2 * 0.5); // each label's own estimate: radii 2.5 and 2 mm
  EXPECT_NEAR(rmax7, 1.2 * 2.0, 1.2 * 0.5);
}
