/*=========================================================================
 *  End-to-end tests of `tubevote centerline` (issues 4 and 6).
 *
 *  Every test runs the real binary with RunCommand (tvCommandRunner.h:
 *  a hang is killed at its timeout and fails the test), capturing stdout,
 *  stderr, the exit code or signal, the wall time and the peak RSS.
 *
 *  stderr rule (the choice documented here): with --quiet, a failing run
 *  prints exactly one line on stderr, "tubevote: error: <problem>", and
 *  nothing on stdout. Without --quiet, a non-tty stderr also gets the step
 *  lines "[i/N] step ..." before it; the error is then the last line and
 *  every other line is a step line (BadInput.ProgressLinesPrecedeTheError).
 *
 *  Inputs: the bad-input corpus Testing/Data/bad (make_corpus.sh) and
 *  phantoms written by tvMakePhantom into a cache folder of the build tree,
 *  made once (atomically, by rename) and shared by the tests.
 *=========================================================================*/
#include "tvCenterlineGraphIO.h"
#include "tvCommandRunner.h"
#include "tvGraphMetrics.h"
#include "tvMaskTools.h"
#include "tvMurrayTree.h"
#include "tvVoxelize.h"
#include "tvWoodKnots.h"
#include "tvTubeTree.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "itkMeshFileWriter.h"
#include "tvTriangleMesh.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using tubevote::testing::CommandOptions;
using tubevote::testing::CommandResult;
using tubevote::testing::RunCommand;
using tubevote::testing::TubeTree;

namespace
{
// ---------------------------------------------------------------- running
CommandResult
RunTubeVote(std::vector<std::string> arguments, const CommandOptions & options = CommandOptions())
{
  arguments.insert(arguments.begin(), TUBEVOTE_EXECUTABLE);
  return RunCommand(arguments, options);
}

std::vector<std::string>
Lines(const std::string & text)
{
  std::vector<std::string> lines;
  std::istringstream       in(text);
  std::string              line;
  while (std::getline(in, line))
  {
    if (!line.empty())
      lines.push_back(line);
  }
  return lines;
}

std::string
Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string
ReadBytes(const fs::path & path)
{
  std::ifstream      in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/** centerline.json without its "run" section (each run has an id of its
 * own) and its "timings" (each run its own): what two runs of one input
 * and parameters have in common. */
std::string
ReadGraphJSON(const fs::path & path)
{
  auto json = nlohmann::json::parse(ReadBytes(path));
  json.erase("run");
  json.erase("timings");
  return json.dump(2);
}

/** Every regular file under `dir` (relative name -> bytes). */
std::map<std::string, std::string>
Snapshot(const fs::path & dir)
{
  std::map<std::string, std::string> files;
  for (const auto & e : fs::recursive_directory_iterator(dir))
  {
    if (e.is_regular_file())
      files[fs::relative(e.path(), dir).string()] = ReadBytes(e.path());
  }
  return files;
}

/** Names of leftover temporaries under `dir` (".tvtmp-*") and of its
 * staging folders next to it (".<dir>.tvstage-*", and their files). */
std::vector<std::string>
Temporaries(const fs::path & dir)
{
  std::vector<std::string> found;
  const fs::path           parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
  const std::string        staging = "." + dir.filename().string() + ".tvstage-";
  for (const auto & e : fs::directory_iterator(parent))
  {
    if (e.path().filename().string().rfind(staging, 0) != 0)
      continue;
    found.push_back(e.path().string());
    for (const auto & f : fs::recursive_directory_iterator(e.path()))
      found.push_back(f.path().string());
  }
  if (!fs::exists(dir))
    return found;
  for (const auto & e : fs::recursive_directory_iterator(dir))
  {
    if (e.path().filename().string().rfind(".tvtmp-", 0) == 0)
      found.push_back(e.path().string());
  }
  return found;
}

// ---------------------------------------------------------------- folders
fs::path
WorkDir()
{
  static const fs::path dir = [] {
    fs::path d(TUBEVOTE_CLI_WORK_DIR);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

/** A fresh, empty folder for one test. */
fs::path
FreshDir(const std::string & name)
{
  const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = WorkDir() / "runs" / (std::string(info->test_suite_name()) + "." + info->name() + "." + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path
Corpus(const std::string & name)
{
  return fs::path(TUBEVOTE_BAD_CORPUS_DIR) / name;
}

/** A phantom file made by tvMakePhantom (cached: made once, atomically). */
std::string
Phantom(const std::string & name, const std::vector<std::string> & arguments)
{
  const fs::path dir = WorkDir() / "phantoms";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  if (fs::exists(path))
    return path.string();
  const fs::path           tmp = dir / ("tmp-" + std::to_string(::getpid()) + "-" + name);
  std::vector<std::string> a = { TVMAKEPHANTOM_EXECUTABLE };
  a.insert(a.end(), arguments.begin(), arguments.begin() + 1); // shape
  a.push_back(tmp.string());
  a.insert(a.end(), arguments.begin() + 1, arguments.end());
  const CommandResult r = RunCommand(a, CommandOptions{ 120.0 });
  if (r.exitCode != 0)
    throw std::runtime_error("tvMakePhantom failed: " + r.err);
  fs::rename(tmp.string() + ".truth.json", path.string() + ".truth.json");
  fs::rename(tmp, path);
  return path.string();
}

// The phantoms (tvMakePhantom defaults: scale 1, edge 0.5 mm).
TubeTree
YBranch()
{
  return TubeTree::MakeYBranch(TubeTree::YBranchParameters());
}
TubeTree
Torus()
{
  return TubeTree::MakeTorus(12.0, 2.0);
}
std::string
YBranchNoisyMesh()
{
  return Phantom("ybranch_onesided_noisy.off", { "ybranch", "--one-sided", "--noise", "0.05" });
}
std::string
YBranchMesh()
{
  return Phantom("ybranch.off", { "ybranch" });
}
std::string
TorusMesh()
{
  return Phantom("torus.off", { "torus" });
}

/** The outputs of a good run in `dir` (the default names). */
const std::vector<std::string> &
DefaultOutputs()
{
  static const std::vector<std::string> names = { "centerline.json",   "centerline.vtp",    "centerline.mrk.json",
                                                  "centerline.swc",    "accumulation.nrrd", "confidence.nrrd",
                                                  "radius.nrrd",       "thickness.vtp" };
  return names;
}

struct GoodRun
{
  CommandResult                 run;
  itk::CenterlineGraph::Pointer graph;
  tubevote::GraphFileMetadata   meta;
};

/** Runs a good case, checks exit 0 and that every output exists, and reads
 * the graph back. */
GoodRun
RunGood(const std::string & input, const fs::path & out, std::vector<std::string> extra)
{
  GoodRun g;
  std::vector<std::string> a = { "centerline", input, "-o", out.string() };
  a.insert(a.end(), extra.begin(), extra.end());
  g.run = RunTubeVote(a);
  EXPECT_EQ(g.run.exitCode, 0) << g.run;
  EXPECT_EQ(g.run.signal, 0) << g.run;
  for (const auto & name : DefaultOutputs())
  {
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name << " missing in " << out;
    if (fs::is_regular_file(out / name))
      EXPECT_GT(fs::file_size(out / name), 0u) << name;
  }
  EXPECT_TRUE(Temporaries(out).empty());
  if (fs::is_regular_file(out / "centerline.json"))
    g.graph = tubevote::ReadCenterlineGraphJSON((out / "centerline.json").string(), &g.meta);
  return g;
}

double
NumericParameter(const tubevote::GraphFileMetadata & meta, const std::string & name)
{
  for (const auto & p : meta.numericParameters)
  {
    if (p.first == name)
      return p.second;
  }
  ADD_FAILURE() << "no parameter " << name << " in centerline.json";
  return std::numeric_limits<double>::quiet_NaN();
}

/** Topology against the phantom truth, and precision / recall. */
void
ExpectMatchesTruth(const itk::CenterlineGraph & graph, const TubeTree & truth, double minimumPrecision,
                   double minimumRecall)
{
  tubevote::testing::MetricOptions m;
  m.EndMargin = truth.GetMaximumRadius();
  const auto metrics = tubevote::testing::EvaluateGraph(graph, truth, m);
  EXPECT_EQ(graph.GetJunctions().size(), truth.GetExpectedNumberOfJunctions()) << metrics;
  EXPECT_EQ(graph.GetEndpoints().size(), truth.GetExpectedNumberOfEndpoints()) << metrics;
  EXPECT_EQ(graph.GetNumberOfComponents(), 1u) << metrics;
  EXPECT_GE(metrics.Precision, minimumPrecision) << metrics;
  EXPECT_GE(metrics.Recall, minimumRecall) << metrics;
}

using FloatImage = itk::Image<float, 3>;
FloatImage::Pointer
ReadMap(const fs::path & path)
{
  auto reader = itk::ImageFileReader<FloatImage>::New();
  reader->SetFileName(path.string());
  reader->Update();
  return reader->GetOutput();
}

/** A failed run: no timeout or signal, exit `code`, empty stdout, and one
 * stderr line "tubevote: error: ..." holding `keyword` (case-insensitive)
 * and no object address. */
void
ExpectOneLineFailure(const CommandResult & r, int code, const std::string & keyword)
{
  EXPECT_FALSE(r.timedOut) << r;
  EXPECT_EQ(r.signal, 0) << r;
  EXPECT_EQ(r.exitCode, code) << r;
  const auto lines = Lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r;
  EXPECT_EQ(lines[0].rfind("tubevote: error: ", 0), 0u) << lines[0];
  EXPECT_NE(Lower(lines[0]).find(Lower(keyword)), std::string::npos)
    << "keyword '" << keyword << "' not in: " << lines[0];
  EXPECT_EQ(lines[0].find("(0x"), std::string::npos) << lines[0];
  EXPECT_TRUE(r.out.empty()) << r;
}

// =============================================================== bad input
struct BadCase
{
  std::string              name;
  std::vector<std::string> arguments; ///< after `centerline`; "@x" = corpus file x, "@@" = an output dir
  std::string              keyword;   ///< must appear (case-insensitive) in the error line
};

std::ostream &
operator<<(std::ostream & os, const BadCase & c)
{
  return os << c.name;
}

const std::vector<BadCase> &
BadCases()
{
  static const std::vector<BadCase> cases = {
    { "EmptyOFF", { "@empty.off", "--rmax", "2" }, "empty" },
    { "EmptyXYZ", { "@empty.xyz", "--rmax", "2" }, "empty" },
    { "TruncatedOFF", { "@truncated.off", "--rmax", "2" }, "truncated" },
    { "TruncatedPLY", { "@truncated.ply", "--rmax", "2" }, "ply" },
    { "TruncatedSTL", { "@truncated.stl", "--rmax", "2" }, "truncated" },
    { "WrongMagicOFF", { "@wrong_magic.off", "--rmax", "2" }, "not an off" },
    { "WrongMagicPLY", { "@wrong_magic.ply", "--rmax", "2" }, "ply" },
    { "NaNCoordinateOFF", { "@nan.off", "--rmax", "2" }, "non-finite" },
    { "InfCoordinateOFF", { "@inf.off", "--rmax", "2" }, "non-finite" },
    { "NaNCoordinateXYZ", { "@nan.xyz", "--rmax", "2" }, "finite" },
    { "InfCoordinateXYZ", { "@inf.xyz", "--rmax", "2" }, "finite" },
    { "FaceIndexOutOfRange", { "@face_out_of_range.off", "--rmax", "2" }, "range" },
    { "AllFacesDegenerate", { "@degenerate.off", "--rmax", "2" }, "degenerate" },
    { "SinglePointCloud", { "@one_point.xyz", "--rmax", "2" }, "point" },
    { "SingleVertexOFF", { "@one_vertex.off", "--rmax", "2" }, "face" },
    { "HugeExtent", { "@huge_extent.off", "--rmax", "1" }, "budget" },
    { "NegativeRmax", { "@cube.off", "--rmax", "-1" }, "--rmax" },
    { "ZeroRmax", { "@cube.off", "--rmax", "0" }, "--rmax" },
    { "AbsurdRmax", { "@cube.off", "--rmax", "1e9" }, "--rmax" },
    { "EmptyMask", { "@empty_mask.nrrd" }, "foreground" },
    { "FullMask", { "@full_mask.nrrd" }, "foreground" },
    { "Image2D", { "@image2d.nrrd" }, "3-d" },
    { "Image4D", { "@image4d.nrrd" }, "3-d" },
    { "FloatImageWithoutThreshold", { "@float_image.nrrd" }, "--threshold" },
    { "NonExistentPath", { "/nonexistent/tubevote/input.off", "--rmax", "2" }, "no such file" },
    { "OutputDirIsAFile", { "@cube.off", "--rmax", "1", "-o", "@output_is_a_file" }, "not a folder" },
    { "OutputDirUnderAFile", { "@cube.off", "--rmax", "1", "-o", "@output_is_a_file/out" }, "output" },
    { "RmaxNotANumber", { "@cube.off", "--rmax", "abc" }, "--rmax" },
    { "NegativeThreads", { "@cube.off", "--rmax", "1", "--threads", "-3" }, "--threads" },
    { "UnknownOption", { "@cube.off", "--rmax", "1", "--frobnicate" }, "--frobnicate" },
    { "MaxMemoryNotANumber", { "@cube.off", "--rmax", "1", "--max-memory", "lots" }, "--max-memory" },
    { "TinyMemoryBudget", { "@cube.off", "--rmax", "1", "--max-memory", "1k" }, "budget" },
    { "SampleSpacingNotANumber", { "@cube.off", "--rmax", "1", "--sample-spacing", "nan" }, "--sample-spacing" },
    { "TinySampleSpacing", { "@cube.off", "--rmax", "1", "--sample-spacing", "1e-9", "--max-memory", "3k" }, "sample spacing" },
    // Volumes whose data is not all there (issue 22): the keyword, then the
    // file's name, must be in the line.
    { "TruncatedMHA", { "@truncated.mha" }, "truncated.mha: truncated" },
    { "OverlongMHA", { "@overlong.mha" }, "over-long" },
    { "TruncatedMHDRaw", { "@truncated.mhd" }, "truncated_data.raw" },
    { "TruncatedZlibMHA", { "@truncated_zlib.mha" }, "truncated compressed" },
    { "CorruptZlibMHA", { "@corrupt_zlib.mha" }, "corrupt compressed" },
    { "TruncatedNIfTI", { "@truncated.nii" }, "truncated.nii: truncated" },
    { "OverlongNIfTI", { "@overlong.nii" }, "over-long" },
    { "TruncatedNIfTIGz", { "@truncated.nii.gz" }, "truncated.nii.gz: truncated" },
    { "CutStreamNIfTIGz", { "@cut_stream.nii.gz" }, "truncated compressed" },
    { "CorruptNIfTIGz", { "@corrupt.nii.gz" }, "corrupt compressed" },
    { "TruncatedNRRD", { "@truncated.nrrd" }, "truncated.nrrd: truncated" },
    { "TruncatedNHDRRaw", { "@truncated.nhdr" }, "truncated_nhdr.raw" },
    { "TruncatedGzipNRRD", { "@truncated_gzip.nrrd" }, "truncated compressed" },
    { "MissingNHDRData", { "@missing_data.nhdr" }, "no_such_data.raw named in the header does not exist" },
    { "SizeOverflowNRRD", { "@size_overflow.nrrd" }, "too large" },
    // Geometry.
    { "ZeroSpacing", { "@zero_spacing.mha" }, "spacing of axis 1 is 0" },
    { "NaNSpacing", { "@nan_spacing.mha" }, "ElementSpacing has 'nan'" },
    { "InfSpacing", { "@inf_spacing.mha" }, "ElementSpacing has 'inf'" },
    { "SingularDirection", { "@singular_direction.mha" }, "singular" },
    { "NaNDirection", { "@nan_direction.mha" }, "TransformMatrix has 'nan'" },
    { "HugeOrigin", { "@huge_origin.mha" }, "origin" },
    { "NaNOrigin", { "@nan_origin.mha" }, "Offset has 'nan'" },
  };
  return cases;
}

class BadInput : public ::testing::TestWithParam<BadCase>
{};

std::vector<std::string>
Expand(const std::vector<std::string> & arguments, const fs::path & out)
{
  std::vector<std::string> a = { "centerline" };
  bool                     hasOutput = false;
  for (const auto & x : arguments)
  {
    if (x == "-o")
      hasOutput = true;
    a.push_back(x.rfind("@", 0) == 0 ? Corpus(x.substr(1)).string() : x);
  }
  if (!hasOutput)
  {
    a.push_back("-o");
    a.push_back(out.string());
  }
  return a;
}

TEST_P(BadInput, ExitsTwoWithOneLine)
{
  const BadCase & c = GetParam();
  const fs::path  out = FreshDir("out");
  fs::remove(out); // a failed run must not even need it
  std::vector<std::string> a = Expand(c.arguments, out);
  a.push_back("--quiet");
  const CommandResult r = RunTubeVote(a, CommandOptions{ 30.0 });
  ExpectOneLineFailure(r, 2, c.keyword);
  EXPECT_LT(r.seconds, 5.0) << r;
  EXPECT_TRUE(Temporaries(out).empty());
  if (fs::exists(out))
    EXPECT_TRUE(fs::is_empty(out)) << "a failed run left files in " << out;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(BadCases()),
                         [](const ::testing::TestParamInfo<BadCase> & info) { return info.param.name; });

TEST(BadInputCorpus, EveryCorpusFileIsUsed)
{
  // The corpus in the repository and the table above stay in step.
  std::string used;
  for (const auto & c : BadCases())
    for (const auto & a : c.arguments)
      used += a + "\n";
  for (const auto & e : fs::directory_iterator(TUBEVOTE_BAD_CORPUS_DIR))
  {
    const std::string name = e.path().filename().string();
    if (name == "make_corpus.sh" || name == "truncated_data.raw" || name == "truncated_nhdr.raw")
      continue; // the detached data of truncated.mhd and truncated.nhdr
    EXPECT_NE(used.find("@" + name), std::string::npos) << name << " is in the corpus but no case uses it";
  }
}

TEST(BadInputCorpus, ProgressLinesPrecedeTheError)
{
  // Without --quiet (stderr is a pipe, not a tty): step lines, then the error
  // as the last line.
  const fs::path      out = FreshDir("out");
  const CommandResult r =
    RunTubeVote({ "centerline", Corpus("degenerate.off").string(), "--rmax", "2", "-o", out.string() });
  EXPECT_EQ(r.exitCode, 2) << r;
  const auto lines = Lines(r.err);
  ASSERT_FALSE(lines.empty()) << r;
  EXPECT_EQ(lines.back().rfind("tubevote: error: ", 0), 0u) << r;
  const std::regex step(R"(^(\[\d+/\d+\] .*|\s+done in .*))");
  for (std::size_t i = 0; i + 1 < lines.size(); ++i)
    EXPECT_TRUE(std::regex_match(lines[i], step)) << "not a step line: '" << lines[i] << "'";
}

TEST(BadInputCorpus, NoCommand)
{
  const CommandResult r = RunTubeVote({});
  EXPECT_EQ(r.exitCode, 2) << r;
  const auto lines = Lines(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("tubevote: error: ", 0), 0u) << r;
}

// ========================================================= environment
// A full disk, a folder without write permission: exit 3 (not 2, bad
// input), one line naming the cause and the file, nothing left behind.

TEST(EnvironmentFailure, DiskFullExitsThree)
{
  // A 4 KiB tmpfs, mounted in a user and mount namespace of the test's own
  // (no root needed, nothing mounted outside): the output folder and its
  // probe fit, the outputs do not. The script reports files left behind on
  // stderr, where the one-line rule catches them.
  if (RunCommand({ "unshare", "-r", "-m", "true" }).exitCode != 0)
    GTEST_SKIP() << "unshare -r -m is not permitted here";
  const fs::path      mount = FreshDir("tmpfs");
  const std::string   script = "mount -t tmpfs -o size=4k tmpfs \"$1\" || exit 99; "
                               "\"$2\" centerline \"$3\" --rmax 1 -o \"$1/out\" --quiet; rc=$?; "
                               "[ -z \"$(ls -A \"$1/out\" 2>/dev/null)\" ] || echo 'files left behind' >&2; exit $rc";
  const CommandResult r = RunCommand({ "unshare", "-r", "-m", "sh", "-c", script, "sh", mount.string(),
                                       TUBEVOTE_EXECUTABLE, Corpus("cube.off").string() });
  ASSERT_NE(r.exitCode, 99) << r;
  ExpectOneLineFailure(r, 3, "disk full (no space left on the device)");
  EXPECT_NE(r.err.find(mount.string() + "/out/"), std::string::npos) << "the file is not named: " << r;
}

TEST(EnvironmentFailure, PermissionDeniedExitsThree)
{
  // A folder the run may not write in: as root (who may write anywhere) the
  // run is made user nobody's with setpriv.
  const fs::path parent = FreshDir("readonly");
  fs::permissions(parent, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                            fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  std::vector<std::string> command = { TUBEVOTE_EXECUTABLE, "centerline", Corpus("cube.off").string(), "--rmax", "1",
                                       "-o", (parent / "out").string(), "--quiet" };
  if (::geteuid() == 0)
  {
    if (RunCommand({ "setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", "true" }).exitCode != 0)
      GTEST_SKIP() << "root, and setpriv cannot drop to nobody";
    command.insert(command.begin(), { "setpriv", "--reuid=65534", "--regid=65534", "--clear-groups" });
  }
  const CommandResult r = RunCommand(command);
  fs::permissions(parent, fs::perms::owner_all);
  ExpectOneLineFailure(r, 3, "permission denied");
  EXPECT_NE(r.err.find((parent / "out").string()), std::string::npos) << r;
  EXPECT_FALSE(fs::exists(parent / "out")) << r;
}

// =============================================================== good runs
TEST(GoodRun, YBranchOneSidedNoisyMesh)
{
  const fs::path out = FreshDir("out");
  const GoodRun  g = RunGood(YBranchNoisyMesh(), out, { "--rmax", "3", "--quiet" });
  ASSERT_TRUE(g.graph);
  ExpectMatchesTruth(*g.graph, YBranch(), 0.85, 0.75);

  // The maps share one grid, of the step written in centerline.json, and it
  // holds the whole phantom.
  const double h = NumericParameter(g.meta, "gridStep");
  auto         acc = ReadMap(out / "accumulation.nrrd");
  auto         conf = ReadMap(out / "confidence.nrrd");
  auto         rad = ReadMap(out / "radius.nrrd");
  for (auto * map : { conf.GetPointer(), rad.GetPointer() })
  {
    EXPECT_EQ(map->GetLargestPossibleRegion().GetSize(), acc->GetLargestPossibleRegion().GetSize());
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(map->GetOrigin()[k], acc->GetOrigin()[k], 1e-4);
  }
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(acc->GetSpacing()[k], h, 1e-5 * h);
  // Written gzip-compressed (mostly-zero maps: a 512^3 volume's raw maps
  // are 1.6 GB and took longer to write than the whole computation).
  for (const char * name : { "accumulation.nrrd", "confidence.nrrd", "radius.nrrd" })
  {
    const std::string bytes = ReadBytes(out / name);
    const std::string header = bytes.substr(0, bytes.find("\n\n"));
    EXPECT_NE(header.find("encoding: gzip"), std::string::npos) << name << ":\n" << header;
    EXPECT_LT(bytes.size(), acc->GetLargestPossibleRegion().GetNumberOfPixels()) << name;
  }
  tubevote::testing::Point3 lo, hi;
  YBranch().GetBounds(lo, hi);
  itk::Point<double, 3> plo, phi;
  for (int k = 0; k < 3; ++k)
  {
    plo[k] = lo[k];
    phi[k] = hi[k];
  }
  itk::Index<3> ilo, ihi;
  EXPECT_TRUE(acc->TransformPhysicalPointToIndex(plo, ilo));
  EXPECT_TRUE(acc->TransformPhysicalPointToIndex(phi, ihi));
  // Confidence in [0, 1].
  const float * c = conf->GetBufferPointer();
  const auto    n = conf->GetLargestPossibleRegion().GetNumberOfPixels();
  EXPECT_TRUE(std::all_of(c, c + n, [](float v) { return v >= 0.0f && v <= 1.0f; }));
}

// A mesh 5 times coarser than the grid: one ray per face leaves few rays in
// each voxel, the accumulation ties along them and the confident votes
// scatter; rays at most 2 grid steps apart on each face (the default) keep
// the tree.
TEST(FaceSampling, CoarseMeshOnAFineGrid)
{
  const std::string mesh = Phantom("ybranch_coarse.off", { "ybranch", "--edge", "1.5" });
  tubevote::testing::MetricOptions m;
  m.EndMargin = YBranch().GetMaximumRadius();
  const fs::path out = FreshDir("sampled");
  const GoodRun  sampled = RunGood(mesh, out, { "--rmax", "3", "--grid-step", "0.3", "--quiet" });
  ASSERT_TRUE(sampled.graph);
  EXPECT_NEAR(NumericParameter(sampled.meta, "sampleSpacing"), 0.6, 1e-9);
  const auto withSamples = tubevote::testing::EvaluateGraph(*sampled.graph, YBranch(), m);
  const GoodRun single =
    RunGood(mesh, FreshDir("single"), { "--rmax", "3", "--grid-step", "0.3", "--sample-spacing", "0", "--quiet" });
  ASSERT_TRUE(single.graph);
  const auto oneRay = tubevote::testing::EvaluateGraph(*single.graph, YBranch(), m);
  std::cout << "sampled: " << withSamples << "\none ray per face: " << oneRay << std::endl;
  ExpectMatchesTruth(*sampled.graph, YBranch(), 0.9, 0.9);
  EXPECT_LT(withSamples.MaxDistance, 0.25 * YBranch().GetMaximumRadius()); // one ray per face: 0.74 mm
  EXPECT_LT(withSamples.MeanRelativeRadiusError, 0.1);                     // one ray per face: 0.13
  EXPECT_EQ(NumericParameter(single.meta, "sampleSpacing"), 0.0);

  // The thickness of a subdivided face is the area-weighted mean over its
  // rays: within a quarter of the local radius (1.5-2 mm) of it on most
  // faces.
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((out / "thickness.vtp").string().c_str());
  reader->Update();
  vtkPolyData *  surface = reader->GetOutput();
  vtkDataArray * thickness = surface->GetCellData()->GetArray("Thickness");
  ASSERT_NE(thickness, nullptr);
  ASSERT_EQ(thickness->GetNumberOfTuples(), surface->GetNumberOfCells());
  const TubeTree tree = YBranch();
  vtkIdType      close = 0;
  for (vtkIdType c = 0; c < surface->GetNumberOfCells(); ++c)
  {
    vtkIdType         n = 0;
    const vtkIdType * ids = nullptr;
    surface->GetCellPoints(c, n, ids);
    tubevote::testing::Point3 centroid{ 0.0 };
    for (vtkIdType j = 0; j < n; ++j)
    {
      double x[3];
      surface->GetPoint(ids[j], x);
      for (int k = 0; k < 3; ++k)
        centroid[k] += x[k] / static_cast<double>(n);
    }
    const double r = tree.FindClosestAxisPoint(centroid).Point.Radius;
    const double t = thickness->GetTuple1(c);
    close += std::isfinite(t) && std::abs(t - r) <= 0.25 * r;
  }
  EXPECT_GE(static_cast<double>(close) / surface->GetNumberOfCells(), 0.8)
    << close << " of " << surface->GetNumberOfCells() << " faces have a thickness within r / 4 of the local radius";
}

// On a grid coarse for the tube (r = 1.5-2 mm, grid 0.8 mm) the vertices
// move across the branches to the rays' centre by default; --no-refine keeps
// the barycentres. The topology is the same.
TEST(Refinement, OnByDefaultOffWithNoRefine)
{
  const std::string mesh = Phantom("ybranch.off", { "ybranch" });
  tubevote::testing::MetricOptions m;
  m.EndMargin = YBranch().GetMaximumRadius();
  const std::vector<std::string> options = { "--rmax", "3", "--grid-step", "0.8", "--quiet" };
  const GoodRun                  refined = RunGood(mesh, FreshDir("refined"), options);
  auto                           plainOptions = options;
  plainOptions.push_back("--no-refine");
  const GoodRun plain = RunGood(mesh, FreshDir("plain"), plainOptions);
  ASSERT_TRUE(refined.graph);
  ASSERT_TRUE(plain.graph);
  auto text = [](const GoodRun & g) {
    for (const auto & p : g.meta.textParameters)
      if (p.first == "refinement")
        return p.second;
    return std::string("missing");
  };
  EXPECT_EQ(text(refined), "on");
  EXPECT_EQ(text(plain), "off");
  const auto a = tubevote::testing::EvaluateGraph(*refined.graph, YBranch(), m);
  const auto b = tubevote::testing::EvaluateGraph(*plain.graph, YBranch(), m);
  std::cout << "refined: " << a << "\nbarycentres: " << b << std::endl;
  EXPECT_EQ(a.NumberOfJunctions, b.NumberOfJunctions);
  EXPECT_EQ(a.NumberOfEndpoints, b.NumberOfEndpoints);
  EXPECT_EQ(a.NumberOfComponents, 1u);
  EXPECT_LT(a.MeanDistance, b.MeanDistance);
  EXPECT_GE(a.Recall, b.Recall);
}

TEST(GoodRun, TorusMeshAndThickness)
{
  const fs::path out = FreshDir("out");
  const GoodRun  g = RunGood(TorusMesh(), out, { "--rmax", "3", "--quiet" });
  ASSERT_TRUE(g.graph);
  ExpectMatchesTruth(*g.graph, Torus(), 0.9, 0.85);
  EXPECT_EQ(g.graph->GetNumberOfCycles(), 1u);

  // thickness.vtp: one Thickness value per face, ~ the tube radius (2 mm).
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((out / "thickness.vtp").string().c_str());
  reader->Update();
  vtkPolyData * mesh = reader->GetOutput();
  ASSERT_GT(mesh->GetNumberOfCells(), 1000);
  vtkDataArray * thickness = mesh->GetCellData()->GetArray("Thickness");
  ASSERT_NE(thickness, nullptr);
  ASSERT_EQ(thickness->GetNumberOfTuples(), mesh->GetNumberOfCells());
  vtkIdType close = 0;
  for (vtkIdType i = 0; i < thickness->GetNumberOfTuples(); ++i)
  {
    const double t = thickness->GetTuple1(i);
    close += std::isfinite(t) && std::abs(t - 2.0) <= 0.5;
  }
  EXPECT_GE(static_cast<double>(close) / mesh->GetNumberOfCells(), 0.8)
    << close << " of " << mesh->GetNumberOfCells() << " faces have a thickness within 0.5 mm of 2 mm";
}

// --no-maps: the same graph, without the three maps in the output folder;
// an explicit --output-<map> is still written.
TEST(GoodRun, NoMapsSkipsTheFolderMapsOnly)
{
  const fs::path  withMaps = FreshDir("with_maps");
  const fs::path  without = FreshDir("without_maps");
  const fs::path  extra = FreshDir("extra") / "radius.nrrd";
  const CommandResult a = RunTubeVote({ "centerline", TorusMesh(), "--rmax", "3", "-q", "-o", withMaps.string() });
  const CommandResult b = RunTubeVote({ "centerline", TorusMesh(), "--rmax", "3", "-q", "--no-maps", "--output-radius",
                                    extra.string(), "-o", without.string() });
  ASSERT_EQ(a.exitCode, 0) << a;
  ASSERT_EQ(b.exitCode, 0) << b;
  for (const char * map : { "accumulation.nrrd", "confidence.nrrd", "radius.nrrd" })
  {
    EXPECT_TRUE(fs::is_regular_file(withMaps / map)) << map;
    EXPECT_FALSE(fs::exists(without / map)) << map;
  }
  EXPECT_TRUE(fs::is_regular_file(extra));
  EXPECT_TRUE(Temporaries(without).empty());
  const auto ga = tubevote::ReadCenterlineGraphJSON((withMaps / "centerline.json").string());
  const auto gb = tubevote::ReadCenterlineGraphJSON((without / "centerline.json").string());
  ASSERT_EQ(ga->GetNumberOfVertices(), gb->GetNumberOfVertices());
  for (itk::CenterlineGraph::VertexIdType i = 0; i < ga->GetNumberOfVertices(); ++i)
  {
    EXPECT_EQ(ga->GetVertex(i).Position, gb->GetVertex(i).Position);
  }
  EXPECT_EQ(gb->GetNumberOfCycles(), 1u);
}

TEST(GoodRun, PointCloudWithNormals)
{
  const std::string cloud = Phantom("ybranch.xyz", { "ybranch" });
  const fs::path    out = FreshDir("out");
  const GoodRun     g = RunGood(cloud, out, { "--rmax", "3", "--quiet" });
  ASSERT_TRUE(g.graph);
  ExpectMatchesTruth(*g.graph, YBranch(), 0.85, 0.75);
}

/** Copies an x y z nx ny nz cloud to `cloud` as x y z only. */
void
StripNormals(const std::string & withNormals, const fs::path & cloud)
{
  std::ifstream in(withNormals);
  std::ofstream o(cloud);
  std::string   line;
  o << std::setprecision(10);
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream s(line);
    double             x, y, z;
    s >> x >> y >> z;
    o << x << " " << y << " " << z << "\n";
  }
}

TEST(GoodRun, PointCloudWithoutNormals)
{
  // x y z only: the normals are estimated (PCA), their sign voted.
  const std::string withNormals = Phantom("ybranch.xyz", { "ybranch" });
  const fs::path    dir = FreshDir("in");
  const fs::path    cloud = dir / "ybranch_xyz_only.xyz";
  StripNormals(withNormals, cloud);
  const fs::path out = FreshDir("out");
  const GoodRun  g = RunGood(cloud.string(), out, { "--rmax", "3", "--quiet" });
  ASSERT_TRUE(g.graph);
  ExpectMatchesTruth(*g.graph, YBranch(), 0.85, 0.75);
}

TEST(GoodRun, DenseNoisyOneSidedCloudIsOneTree)
{
  // A one-sided scan of the branching tree (radii 2, 1.4, 1 mm), a point
  // every 0.15 mm with 0.2 mm of noise, no normals: at its 0.12 mm spacing
  // the grid resolved the noise (17 components, 57 endpoints); the default
  // step now follows the noise (0.4 mm here) and the tree comes out whole.
  const std::string withNormals =
    Phantom("tree_dense_noisy.xyz", { "tree", "--one-sided", "--noise", "0.2", "--edge", "0.15", "--seed", "5" });
  const fs::path cloud = FreshDir("in") / "tree_xyz_only.xyz";
  StripNormals(withNormals, cloud);
  const fs::path out = FreshDir("out");
  const GoodRun  g = RunGood(cloud.string(), out, { "--rmax", "2.4", "--quiet" });
  ASSERT_TRUE(g.graph);
  EXPECT_EQ(g.graph->GetNumberOfComponents(), 1u);
  EXPECT_EQ(g.graph->GetJunctions().size(), 3u);
  EXPECT_EQ(g.graph->GetEndpoints().size(), 5u);
  EXPECT_GT(NumericParameter(g.meta, "gridStep"), 0.3);
  ExpectMatchesTruth(*g.graph, TubeTree::MakeBinaryTree(), 0.9, 0.9);
}

TEST(GoodRun, MaskVolume)
{
  const std::string mask = Phantom("ybranch_mask.nrrd", { "ybranch", "--edge", "0.4" });
  const fs::path    out = FreshDir("out");
  const GoodRun     g = RunGood(mask, out, { "--rmax", "3", "--quiet" });
  ASSERT_TRUE(g.graph);
  ExpectMatchesTruth(*g.graph, YBranch(), 0.85, 0.75);
  // The maps overlay the input volume: its own grid.
  auto input = ReadMap(mask);
  for (const char * name : { "accumulation.nrrd", "confidence.nrrd", "radius.nrrd" })
  {
    auto map = ReadMap(out / name);
    EXPECT_EQ(map->GetLargestPossibleRegion().GetSize(), input->GetLargestPossibleRegion().GetSize()) << name;
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(map->GetSpacing()[k], input->GetSpacing()[k], 1e-6) << name;
      EXPECT_NEAR(map->GetOrigin()[k], input->GetOrigin()[k], 1e-4) << name;
    }
  }
}

TEST(GoodRun, HelpNamesEveryOptionWithItsUnit)
{
  const CommandResult r = RunTubeVote({ "centerline", "--help" });
  EXPECT_EQ(r.exitCode, 0) << r;
  // option -> a unit (or the kind of value) its help line must name.
  const std::vector<std::pair<std::string, std::string>> options = {
    { "--rmax", "mm" },          { "--output-dir", "folder" },      { "--grid-step", "mm" },
    { "--confidence-threshold", "[0, 1]" }, { "--min-accumulation", "rays" }, { "--orientation", "auto" },
    { "--normal-smoothing", "mm" }, { "--sample-spacing", "mm" }, { "--dilation", "mm" },         { "--geodesic-interval", "mm" },
    { "--start-rule", "accumulation" }, { "--no-cleanup", "" },      { "--no-refine", "grid" },      { "--spur-length", "radii" },
    { "--bridge-gap", "radii" },   { "--bridge-angle", "degrees" }, { "--min-length", "mm" },
    { "--label", "label" },        { "--threshold", "value" },      { "--inside", "below" },
    { "--sigma", "mm" },           { "--threads", "threads" },      { "--max-memory", "512M" },
    { "--quiet", "" },             { "--no-maps", "" },             { "--output-curve", ".mrk.json" }, { "--output-model", ".vtp" },
    { "--output-accumulation", "image" }, { "--output-confidence", "image" }, { "--output-radius", "image" },
  };
  const auto lines = Lines(r.out);
  for (const auto & o : options)
  {
    const std::regex name("(^|[ ,])" + std::regex_replace(o.first, std::regex("-"), "\\-") + "($|[ ,=])");
    auto             it = std::find_if(lines.begin(), lines.end(), [&](const std::string & l) {
      return std::regex_search(l, name);
    });
    ASSERT_NE(it, lines.end()) << o.first << " missing from --help:\n" << r.out;
    // The description may wrap onto the next line.
    std::string text = *it;
    if (it + 1 != lines.end() && (it + 1)->find("--") == std::string::npos)
      text += " " + *(it + 1);
    EXPECT_NE(text.find(o.second), std::string::npos) << o.first << " help does not name '" << o.second << "': " << text;
  }
}

TEST(GoodRun, Version)
{
  const CommandResult r = RunTubeVote({ "--version" });
  EXPECT_EQ(r.exitCode, 0) << r;
  EXPECT_NE(r.out.find(std::string("tubevote ") + TUBEVOTE_VERSION_STRING), std::string::npos) << r;
}

// ============================================================= orientation
TEST(Orientation, WindingDoesNotChangeTheTopology)
{
  const std::vector<std::pair<std::string, std::string>> meshes = {
    { "wound", YBranchMesh() },
    { "inverted", Phantom("ybranch_flip_all.off", { "ybranch", "--flip", "all" }) },
    { "random", Phantom("ybranch_flip_random.off", { "ybranch", "--flip", "random", "--seed", "7" }) },
  };
  // auto (the default) votes per face; winding once per consistently wound
  // patch (the whole tube for the first two, small patches for the third).
  for (const std::string orientation : { "auto", "winding" })
  {
    std::vector<std::string> summaries;
    for (const auto & m : meshes)
    {
      SCOPED_TRACE(m.first + ", --orientation " + orientation);
      const fs::path out = FreshDir(m.first + "_" + orientation);
      const GoodRun  g = RunGood(m.second, out, { "--rmax", "3", "--orientation", orientation, "--quiet" });
      ASSERT_TRUE(g.graph);
      ExpectMatchesTruth(*g.graph, YBranch(), 0.85, 0.75);
      std::ostringstream s;
      s << g.graph->GetJunctions().size() << " junctions, " << g.graph->GetEndpoints().size() << " endpoints, "
        << g.graph->GetNumberOfComponents() << " components, " << g.graph->GetNumberOfCycles() << " cycles";
      summaries.push_back(s.str());
    }
    EXPECT_EQ(summaries[1], summaries[0]) << orientation;
    EXPECT_EQ(summaries[2], summaries[0]) << orientation;
  }
}

// --orientation winding on a one-sided noisy mesh wound inward: one vote for
// the whole (consistently wound) surface turns every face, as the truth
// says, and the graph matches the tree.
TEST(Orientation, WindingTurnsAConsistentMeshAsAWhole)
{
  const std::string mesh =
    Phantom("ybranch_onesided_noisy_inverted.off", { "ybranch", "--one-sided", "--noise", "0.05", "--flip", "all" });
  const fs::path out = FreshDir("winding");
  const GoodRun  g = RunGood(mesh, out, { "--rmax", "3", "--orientation", "winding", "--quiet" });
  ASSERT_TRUE(g.graph);
  ExpectMatchesTruth(*g.graph, YBranch(), 0.85, 0.75);
  // The same graph as when the winding is given: the vote turned every face.
  const fs::path given = FreshDir("given");
  const GoodRun  h = RunGood(mesh, given, { "--rmax", "3", "--orientation", "inward", "--quiet" });
  ASSERT_TRUE(h.graph);
  // The same trees; only the "# run:" lines differ.
  auto trees = [](const fs::path & swc) {
    std::string kept, line;
    std::istringstream in(ReadBytes(swc));
    while (std::getline(in, line))
      if (line.rfind("# run: ", 0) != 0)
        kept += line + "\n";
    return kept;
  };
  EXPECT_EQ(trees(out / "centerline.swc"), trees(given / "centerline.swc"));
}

// ====================================================== no partial output
TEST(NoPartialOutput, FailingLateWriterLeavesThePreviousRunUntouched)
{
  // A good run, then a run with other parameters whose last output cannot
  // be written (--output-radius under a path whose parent is a file): it
  // fails after the other outputs were written to temporaries.
  const fs::path out = FreshDir("out");
  RunGood(YBranchMesh(), out, { "--rmax", "3", "--quiet" });
  const auto before = Snapshot(out);
  ASSERT_GE(before.size(), DefaultOutputs().size()); // other outputs may be added
  const fs::path blocker = FreshDir("blocker") / "a_file";
  std::ofstream(blocker) << "x\n";
  const CommandResult r = RunTubeVote({ "centerline", YBranchMesh(), "--rmax", "3", "--confidence-threshold", "0.7",
                                    "-o", out.string(), "--output-radius", (blocker / "radius.nrrd").string(),
                                    "--quiet" });
  EXPECT_EQ(r.exitCode, 2) << r;
  EXPECT_EQ(Lines(r.err).size(), 1u) << r;
  EXPECT_TRUE(Temporaries(out).empty());
  EXPECT_TRUE(Snapshot(out) == before) << "the failed run changed the previous outputs";
}

TEST(NoPartialOutput, FailingCommitLeavesThePreviousRunUntouched)
{
  // A folder where a final file goes: every temporary is written, and the
  // commit (the renames) must fail before touching any previous file.
  const fs::path out = FreshDir("out");
  RunGood(YBranchMesh(), out, { "--rmax", "3", "--quiet" });
  fs::remove(out / "thickness.vtp");
  fs::create_directory(out / "thickness.vtp");
  const auto      before = Snapshot(out);
  const CommandResult r = RunTubeVote(
    { "centerline", YBranchMesh(), "--rmax", "3", "--confidence-threshold", "0.7", "-o", out.string(), "--quiet" });
  EXPECT_EQ(r.exitCode, 2) << r;
  ASSERT_EQ(Lines(r.err).size(), 1u) << r;
  EXPECT_NE(r.err.find("thickness.vtp"), std::string::npos) << r;
  EXPECT_TRUE(Temporaries(out).empty());
  EXPECT_TRUE(fs::is_directory(out / "thickness.vtp"));
  EXPECT_TRUE(Snapshot(out) == before) << "the failed commit changed the previous outputs";
}

// ============================================================ determinism
TEST(Determinism, SameJSONAcrossRunsAndThreadCounts)
{
  std::vector<std::string> json;
  for (const char * threads : { "2", "2", "1" })
  {
    const fs::path out = FreshDir(std::string("threads") + threads + "_" + std::to_string(json.size()));
    RunGood(YBranchNoisyMesh(), out, { "--rmax", "3", "--threads", threads, "--quiet" });
    json.push_back(ReadGraphJSON(out / "centerline.json"));
  }
  ASSERT_FALSE(json[0].empty());
  EXPECT_TRUE(json[1] == json[0]) << "two runs with --threads 2 differ";
  EXPECT_TRUE(json[2] == json[0]) << "--threads 1 and --threads 2 differ";
}

// ====================================================== vessel trees (issue 19)
namespace
{
/** Writes a tree's mask (0.5 mm voxels, boundary noise p) to `dir`, runs
 * tubevote with the defaults (--threads as given) and scores the graph. */
tubevote::testing::TreeMetrics
RunVesselTree(const TubeTree & tree, double noise, const fs::path & dir, const std::string & threads = "2",
              itk::CenterlineGraph::Pointer * graph = nullptr,
              const itk::Vector<double, 3> & spacing = itk::Vector<double, 3>(0.5),
              const itk::Matrix<double, 3, 3> & direction = itk::Matrix<double, 3, 3>::GetIdentity(),
              const std::vector<std::string> & extraArguments = {})
{
  namespace tvt = tubevote::testing;
  auto mask = tvt::Voxelize(tree, spacing, direction);
  if (noise > 0.0)
    mask = tvt::AddBoundaryNoise(mask, noise, 7);
  const fs::path input = dir / "tree.nrrd";
  auto           writer = itk::ImageFileWriter<tvt::MaskImageType>::New();
  writer->SetInput(mask);
  writer->SetFileName(input.string());
  writer->Update();
  const fs::path out = dir / "out";
  std::vector<std::string> arguments{ "--quiet", "--threads", threads };
  arguments.insert(arguments.end(), extraArguments.begin(), extraArguments.end());
  GoodRun g = RunGood(input.string(), out, arguments);
  if (graph != nullptr)
    *graph = g.graph;
  const auto json = nlohmann::json::parse(ReadBytes(out / "centerline.json"));
  EXPECT_EQ(json["extraction"]["meshInsideMask"], 0.0); // a volume: its own mask
  tvt::TreeMetricOptions options;
  options.VoxelSize = 0.5;
  return g.graph ? tvt::EvaluateTree(*g.graph, tree, options, mask.GetPointer()) : tvt::TreeMetrics();
}

TubeTree
SmallMurrayTree(std::uint32_t seed)
{
  tubevote::testing::MurrayTreeParameters p;
  p.Seed = seed;
  p.RootRadius = 2.0; // 4 voxels, tips 1 voxel
  p.MaximumBranches = 61;
  return tubevote::testing::MakeMurrayTree(p);
}
} // namespace

// Murray's-law trees (root 4 voxels, tips 1 voxel), clean and with boundary
// noise: the whole tree, one piece, its junctions and ends.
class VesselTreeCLI : public ::testing::TestWithParam<std::tuple<std::uint32_t, double>>
{};

TEST_P(VesselTreeCLI, MurrayTreeIsOneAccurateTree)
{
  const auto [seed, noise] = GetParam();
  const TubeTree tree = SmallMurrayTree(seed);
  const auto     m = RunVesselTree(tree, noise, FreshDir("tree"));
  SCOPED_TRACE(tubevote::testing::FormatTreeMetrics(m));
  // Measured (seeds 11, 12; noise 0, 0.3): F1 0.939-0.993, thin recall
  // 0.92-0.99, at most one truth junction unmatched; the recall floors are
  // issue 19's, its F1 floor (0.95) holds on the 229-branch trees of
  // Documentation/Validation.md, this 61-branch tree is thinner overall.
  // Seed 11 with noise went from 0.949 to 0.939 with the sampled Gaussian at
  // the boundary voxels (issue 20), which moves the normals of a noisy
  // boundary slightly; over tvTreeBench's seeds 11-16, noise 0 and 0.3, the
  // mean F1 is 0.970 against 0.971 (-0.006 to +0.010 per mask).
  EXPECT_GE(m.F1, 0.935);
  EXPECT_GE(m.ClassRecall[0], 0.90); // radius < 1.5 voxels
  EXPECT_GE(m.ClassRecall[1], 0.97);
  EXPECT_GE(m.ClassRecall[2], 0.97);
  EXPECT_EQ(m.Components, 1u);
  EXPECT_EQ(m.MaskComponents, 1u);
  EXPECT_LE(std::abs(static_cast<double>(m.Junctions) - static_cast<double>(m.TruthJunctions)), 2.0);
  EXPECT_LE(std::abs(static_cast<double>(m.Endpoints) - static_cast<double>(m.TruthEndpoints)), 2.0);
  EXPECT_GE(m.MatchedJunctions + 1, m.TruthJunctions);
  EXPECT_GE(m.TipWithin2, 0.9);
}

INSTANTIATE_TEST_SUITE_P(SeedsAndNoise,
                         VesselTreeCLI,
                         ::testing::Combine(::testing::Values(11u, 12u), ::testing::Values(0.0, 0.3)));

// The marching-cubes surface of the same trees (a closed mesh; --rmax the
// root radius): its inside is rasterised and plays the mask's part, so the
// mesh gives the whole tree in one piece too.
TEST_P(VesselTreeCLI, MurrayTreeMeshIsOneAccurateTree)
{
  namespace tvt = tubevote::testing;
  const auto [seed, noise] = GetParam();
  const TubeTree tree = SmallMurrayTree(seed);
  auto           mask = tvt::Voxelize(tree, itk::Vector<double, 3>(0.5));
  if (noise > 0.0)
    mask = tvt::AddBoundaryNoise(mask, noise, 7);
  const fs::path dir = FreshDir("mesh");
  const fs::path input = dir / "tree.off";
  auto           writer = itk::MeshFileWriter<tvt::ITKMeshType>::New();
  writer->SetInput(tvt::ToITKMesh(tvt::MakeMarchingCubesMesh(mask)));
  writer->SetFileName(input.string());
  writer->Update();
  const GoodRun g = RunGood(input.string(), dir / "out", { "--rmax", "2", "--quiet" });
  ASSERT_TRUE(g.graph);
  const auto json = nlohmann::json::parse(ReadBytes(dir / "out" / "centerline.json"));
  EXPECT_EQ(json["extraction"]["meshInsideMask"], 1.0); // a closed surface: its inside is the mask
  tvt::TreeMetricOptions options;
  options.VoxelSize = 0.5;
  const auto m = tvt::EvaluateTree(*g.graph, tree, options, mask.GetPointer());
  SCOPED_TRACE(tvt::FormatTreeMetrics(m));
  // Measured (seeds 11, 12; noise 0, 0.3): F1 0.95-0.99, thin recall
  // 0.91-0.99. Without the inside mask, the 229-branch tree's surface gave
  // F1 0.86 and thin recall 0.69 (Documentation/Validation.md).
  EXPECT_GE(m.F1, 0.93);
  EXPECT_GE(m.ClassRecall[0], 0.85);
  EXPECT_GE(m.ClassRecall[2], 0.97);
  EXPECT_EQ(m.Components, 1u);
  EXPECT_LE(std::abs(static_cast<double>(m.Junctions) - static_cast<double>(m.TruthJunctions)), 2.0);
  EXPECT_LE(std::abs(static_cast<double>(m.Endpoints) - static_cast<double>(m.TruthEndpoints)), 2.0);
  EXPECT_GE(m.TipWithin2, 0.8);
}

// The mesh path with the inside mask and the branch recovery: the same
// centerline.json for 1 and 2 threads.
TEST(VesselTreeCLI, MurrayTreeMeshDoesNotDependOnTheThreads)
{
  namespace tvt = tubevote::testing;
  const auto     mask = tvt::AddBoundaryNoise(tvt::Voxelize(SmallMurrayTree(12), itk::Vector<double, 3>(0.5)), 0.3, 7);
  const fs::path dir = FreshDir("mesh");
  const fs::path input = dir / "tree.off";
  auto           writer = itk::MeshFileWriter<tvt::ITKMeshType>::New();
  writer->SetInput(tvt::ToITKMesh(tvt::MakeMarchingCubesMesh(mask)));
  writer->SetFileName(input.string());
  writer->Update();
  std::vector<std::string> json;
  for (const char * threads : { "1", "2" })
  {
    const fs::path out = dir / (std::string("out") + threads);
    RunGood(input.string(), out, { "--rmax", "2", "--threads", threads, "--quiet" });
    json.push_back(ReadGraphJSON(out / "centerline.json"));
  }
  ASSERT_FALSE(json[0].empty());
  EXPECT_TRUE(json[0] == json[1]) << "--threads 1 and --threads 2 differ";
  EXPECT_EQ(nlohmann::json::parse(json[0])["extraction"]["meshInsideMask"], 1.0);
}

TEST(VesselTreeCLI, MurrayTreeDoesNotDependOnTheThreads)
{
  const TubeTree                tree = SmallMurrayTree(11);
  itk::CenterlineGraph::Pointer one, two;
  RunVesselTree(tree, 0.3, FreshDir("one"), "1", &one);
  RunVesselTree(tree, 0.3, FreshDir("two"), "2", &two);
  ASSERT_TRUE(one && two);
  ASSERT_EQ(one->GetNumberOfVertices(), two->GetNumberOfVertices());
  for (std::size_t v = 0; v < one->GetNumberOfVertices(); ++v)
    EXPECT_EQ(one->GetVertex(v).Position, two->GetVertex(v).Position);
  EXPECT_EQ(one->GetEdges(), two->GetEdges());
}

// An anisotropic, rotated grid (0.5 x 0.5 x 0.7 mm, the direction of
// tvTreeBench --rotate) is resampled to 0.5 mm before the vote
// (tvIsotropicResampling.h): the tree comes out as on an isotropic mask.
// Voted on its own grid (--native-grid) the dilation, slab and spur limits
// follow the 0.7 mm axis and the thin branches drift off.
TEST(VesselTreeCLI, AnisotropicRotatedMurrayTreeIsResampledToOneAccurateTree)
{
  const TubeTree                  tree = SmallMurrayTree(11);
  itk::Vector<double, 3>          spacing(0.5);
  spacing[2] = 0.7;
  const itk::Matrix<double, 3, 3> direction = tubevote::testing::MakeRotation(0.3, -0.4, 0.5);
  itk::CenterlineGraph::Pointer   graph;
  const fs::path                  dir = FreshDir("aniso");
  const auto resampled = RunVesselTree(tree, 0.0, dir, "2", &graph, spacing, direction);
  const auto native = RunVesselTree(tree, 0.0, FreshDir("native"), "2", nullptr, spacing, direction, { "--native-grid" });
  SCOPED_TRACE("resampled: " + tubevote::testing::FormatTreeMetrics(resampled));
  SCOPED_TRACE("native: " + tubevote::testing::FormatTreeMetrics(native));
  EXPECT_GE(resampled.F1, 0.94);
  EXPECT_GE(resampled.ClassRecall[0], 0.90);
  EXPECT_GE(resampled.ClassRecall[2], 0.97);
  EXPECT_EQ(resampled.Components, 1u);
  EXPECT_LE(std::abs(static_cast<double>(resampled.Junctions) - static_cast<double>(resampled.TruthJunctions)), 2.0);
  EXPECT_LE(std::abs(static_cast<double>(resampled.Endpoints) - static_cast<double>(resampled.TruthEndpoints)), 2.0);
  EXPECT_GT(resampled.F1, native.F1 + 0.02);
  // The run says so, and votes on the 0.5 mm grid.
  ASSERT_TRUE(graph);
  const auto json = nlohmann::json::parse(ReadBytes(dir / "out" / "centerline.json"));
  EXPECT_DOUBLE_EQ(json["parameters"]["gridStep"].get<double>(), 0.5);
}

TEST(VesselTreeCLI, ArteryBesideVeinStayTwoTrees)
{
  for (const double gap : { 0.5, 1.0 }) // one and two voxels of background between the walls
  {
    tubevote::testing::ArteryVeinParameters p;
    p.Gap = gap;
    const auto m = RunVesselTree(tubevote::testing::MakeArteryVeinPair(p), 0.0, FreshDir("gap" + std::to_string(gap)));
    SCOPED_TRACE(tubevote::testing::FormatTreeMetrics(m));
    EXPECT_EQ(m.MaskComponents, 2u);
    EXPECT_EQ(m.Components, 2u);
    EXPECT_GE(m.Precision, 0.95);
    EXPECT_GE(m.Recall, 0.93);
    EXPECT_EQ(m.MatchedJunctions, m.TruthJunctions);
  }
}

TEST(VesselTreeCLI, TouchingArteryAndVeinAreBothFoundAndJoinedOnce)
{
  // The walls overlap by half a voxel: one mask component with a
  // figure-eight cross-section. Before the sheet pruning the graph ran
  // along the waist and looped through both axes (precision 0.73, recall
  // 0.88, one cycle).
  tubevote::testing::ArteryVeinParameters p;
  p.Gap = -0.5;
  itk::CenterlineGraph::Pointer graph;
  const auto m = RunVesselTree(tubevote::testing::MakeArteryVeinPair(p), 0.0, FreshDir("touch"), "2", &graph);
  SCOPED_TRACE(tubevote::testing::FormatTreeMetrics(m));
  ASSERT_TRUE(graph);
  EXPECT_EQ(m.MaskComponents, 1u);
  EXPECT_EQ(m.Components, 1u);
  EXPECT_GE(m.Recall, 0.94);
  EXPECT_GE(m.Precision, 0.90);
  EXPECT_EQ(m.MatchedJunctions, m.TruthJunctions);
  EXPECT_EQ(m.MatchedEndpoints, m.TruthEndpoints);
  EXPECT_EQ(graph->GetNumberOfCycles(), 0u);
  // Two trees joined by one bridge: at most one junction more than theirs.
  EXPECT_LE(m.Junctions, m.TruthJunctions + 1);
}

TEST(VesselTreeCLI, WoodKnotsAreFollowedToThePithAndTheCap)
{
  // Twelve knots, cones from 1 mm at the pith to 5-15 mm, in a 1 mm mask
  // (voxelized at 1 mm below): before the end extension the centerline
  // stopped up to 4.5 mm short (75 % of the ends within 2 voxels).
  std::vector<tubevote::testing::WoodKnot> knots;
  const TubeTree tree = tubevote::testing::MakeWoodKnots(tubevote::testing::WoodKnotsParameters(), knots);
  namespace tvt = tubevote::testing;
  const auto     mask = tvt::Voxelize(tree, itk::Vector<double, 3>(1.0));
  const fs::path dir = FreshDir("knots");
  auto           writer = itk::ImageFileWriter<tvt::MaskImageType>::New();
  writer->SetInput(mask);
  writer->SetFileName((dir / "knots.nrrd").string());
  writer->Update();
  const GoodRun g = RunGood((dir / "knots.nrrd").string(), dir / "out", { "--quiet" });
  ASSERT_TRUE(g.graph);
  tvt::TreeMetricOptions options;
  options.VoxelSize = 1.0;
  const auto m = tvt::EvaluateTree(*g.graph, tree, options, mask.GetPointer());
  SCOPED_TRACE(tvt::FormatTreeMetrics(m));
  EXPECT_EQ(m.Components, 12u);
  EXPECT_EQ(m.Endpoints, 24u);
  EXPECT_EQ(m.MatchedEndpoints, 24u);
  EXPECT_DOUBLE_EQ(m.TipWithin2, 1.0);
  EXPECT_LE(m.TipMax, 2.0);
  EXPECT_GE(m.F1, 0.98);
}

TEST(VesselTreeCLI, ThinBranchLeavingAThickTrunkIsJoined)
{
  const auto m = RunVesselTree(tubevote::testing::MakeRightAngleBranch(), 0.0, FreshDir("t"));
  SCOPED_TRACE(tubevote::testing::FormatTreeMetrics(m));
  EXPECT_EQ(m.Components, 1u);
  EXPECT_EQ(m.Junctions, 1u);
  EXPECT_EQ(m.MatchedJunctions, 1u);
  EXPECT_EQ(m.MatchedEndpoints, 3u);
  EXPECT_GE(m.ClassRecall[0], 0.95);
  EXPECT_GE(m.F1, 0.97);
}

// =========================================================== interruption
TEST(Interruption, SigintStopsPromptlyWithoutTemporaries)
{
  // SIGINT at two known points of the run, held there by the
  // TUBEVOTE_TEST_PAUSE hook (a delay counted from a step line races with
  // a fast machine that finishes first): in the vote, before anything is
  // written, and after every temporary is written but none renamed.
  for (const char * point : { "accumulation", "commit" })
  {
    SCOPED_TRACE(std::string("SIGINT at ") + point);
    const fs::path out = FreshDir(std::string("out_") + point);
    fs::remove(out);
    CommandOptions ro;
    ro.environment["TUBEVOTE_TEST_PAUSE"] = point;
    ro.timeout = 120.0;
    ro.interruptAfter = 0.0;
    ro.interruptMarker = std::string("paused at ") + point;
    std::size_t temporariesAtPause = 0;
    ro.beforeInterrupt = [&] { temporariesAtPause = fs::exists(out) ? Temporaries(out).size() : 0; };
    const CommandResult r = RunTubeVote({ "centerline", YBranchMesh(), "--rmax", "3", "-o", out.string() }, ro);
    EXPECT_NE(r.err.find(ro.interruptMarker), std::string::npos) << "never reached the pause point\n" << r;
    EXPECT_EQ(r.signal, 0) << r;
    EXPECT_EQ(r.exitCode, 130) << r;
    EXPECT_GE(r.secondsAfterInterrupt, 0.0);
    EXPECT_LT(r.secondsAfterInterrupt, 2.0) << r;
    EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r;
    if (std::string(point) == "commit")
      EXPECT_GE(temporariesAtPause, 4u) << "the temporaries were not on disk at the pause";
    else
      EXPECT_EQ(temporariesAtPause, 0u);
    EXPECT_TRUE(Temporaries(out).empty());
    EXPECT_FALSE(fs::exists(out / "centerline.json"));
  }
}

// ========================================================== memory budget
TEST(MemoryBudget, EstimateWithinFactorTwoOfMeasuredPeak)
{
  // A mid-size run (a few hundred MB): the estimate printed in the summary
  // against the child's peak RSS (wait4's ru_maxrss, which also counts the
  // resident size of this test process at the fork: tens of MB, against
  // the run's hundreds).
  const fs::path      out = FreshDir("out");
  const CommandResult r = RunTubeVote(
    { "centerline", YBranchMesh(), "--rmax", "3", "--grid-step", "0.15", "-o", out.string() }, CommandOptions{ 120.0 });
  ASSERT_EQ(r.exitCode, 0) << r;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(estimated peak (\d+) bytes)"))) << r;
  const double estimate = std::stod(m[1].str());
  const double measured = r.peakRSSBytes;
  ASSERT_GT(measured, 50e6) << "not a mid-size run";
  EXPECT_GE(estimate, 0.5 * measured) << "estimate " << estimate << " B, measured peak " << measured << " B";
  EXPECT_LE(estimate, 2.0 * measured) << "estimate " << estimate << " B, measured peak " << measured << " B";
  std::cout << "estimated peak " << estimate / 1e6 << " MB, measured " << measured / 1e6 << " MB\n";
}

TEST(MemoryBudget, SmallBudgetRefuses)
{
  const fs::path      out = FreshDir("out");
  const CommandResult r = RunTubeVote(
    { "centerline", YBranchMesh(), "--rmax", "3", "--max-memory", "10M", "-o", out.string(), "--quiet" });
  EXPECT_EQ(r.exitCode, 2) << r;
  const auto lines = Lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r;
  EXPECT_NE(lines[0].find("bytes"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("budget of 10485760 bytes"), std::string::npos) << lines[0];
  EXPECT_FALSE(fs::exists(out / "centerline.json"));
}
} // namespace
