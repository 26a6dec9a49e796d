/*=========================================================================
 *  Issue 22, point 4: an output folder is always one run's. Concurrent,
 *  killed (SIGKILL at seeded random points) and failed runs of `tubevote
 *  centerline` into one folder leave a complete set of one run's files
 *  (each carrying the run id of centerline.json where its format allows)
 *  or the previous folder, and no temporaries or staging folders once a
 *  run has committed after them. Point 6 (ii): 20 parallel runs, each
 *  into its own folder, all give the graph of a single run.
 *=========================================================================*/
#include "tvCenterlineGraphIO.h"
#include "tvCommandRunner.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <vtkFieldData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace fs = std::filesystem;
using tubevote::testing::CommandOptions;
using tubevote::testing::CommandResult;
using tubevote::testing::RunCommand;

namespace
{
const std::vector<std::string> RunFiles = { "centerline.json", "centerline.vtp", "centerline.mrk.json",
                                            "centerline.swc",  "thickness.vtp",  "branches.csv",
                                            "components.csv",  "accumulation.nrrd", "confidence.nrrd",
                                            "radius.nrrd" };

fs::path
Work(const std::string & name)
{
  const fs::path dir = fs::path(TUBEVOTE_FOLDER_CLI_WORK_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string>
Centerline(const fs::path & out, double threshold)
{
  std::ostringstream t;
  t << threshold;
  return { TUBEVOTE_EXECUTABLE, "centerline", TUBEVOTE_SAMPLE_MESH,       "--rmax", "4.8", "--quiet",
           "--threads",         "1",          "--confidence-threshold", t.str(),  "-o",  out.string() };
}

std::string
ReadText(const fs::path & path)
{
  std::ifstream      in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string
VTPRunId(const fs::path & path)
{
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  auto * array = vtkStringArray::SafeDownCast(reader->GetOutput()->GetFieldData()->GetAbstractArray("TubeVoteRunId"));
  return array && array->GetNumberOfValues() == 1 ? array->GetValue(0) : std::string();
}

/** Hidden leftovers of runs: temporaries in the folder, staging folders
 * next to it. */
std::vector<std::string>
Leftovers(const fs::path & out)
{
  std::vector<std::string> found;
  for (const auto & e : fs::directory_iterator(out))
    if (e.path().filename().string().rfind(".tvtmp-", 0) == 0)
      found.push_back(e.path().string());
  for (const auto & e : fs::directory_iterator(out.parent_path()))
    if (e.path().filename().string().find(".tvstage-") != std::string::npos)
      found.push_back(e.path().string());
  return found;
}

/** The folder is one run's complete set: every file of a run is there and
 * carries the id of centerline.json (the CSV files carry none). Returns
 * the run's confidence threshold. */
double
ExpectOneRunsFolder(const fs::path & out)
{
  for (const auto & name : RunFiles)
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name << " missing in " << out;
  const auto json = nlohmann::json::parse(ReadText(out / "centerline.json"));
  const std::string id = json.at("run").at("id").get<std::string>();
  EXPECT_FALSE(id.empty());
  EXPECT_EQ(json["run"]["tubevoteVersion"], TUBEVOTE_VERSION_STRING);
  EXPECT_EQ(json["run"]["input"], fs::path(TUBEVOTE_SAMPLE_MESH).filename().string());
  EXPECT_EQ(json["run"]["inputCRC32"].get<std::string>().size(), 8u);
  EXPECT_EQ(VTPRunId(out / "centerline.vtp"), id);
  EXPECT_EQ(VTPRunId(out / "thickness.vtp"), id);
  EXPECT_EQ(nlohmann::json::parse(ReadText(out / "centerline.mrk.json")).at("tubevote").at("runId"), id);
  EXPECT_NE(ReadText(out / "centerline.swc").find("\n# run: " + id + "\n"), std::string::npos);
  for (const char * map : { "accumulation.nrrd", "confidence.nrrd", "radius.nrrd" })
  {
    const std::string head = ReadText(out / map).substr(0, 2048);
    EXPECT_NE(head.find("\ntubevote_run_id:=" + id + "\n"), std::string::npos) << map;
  }
  EXPECT_NE(ReadText(out / ".tubevote-run").find("tubevote-run " + id + "\n"), std::string::npos);
  return json["parameters"]["confidenceThreshold"].get<double>();
}

/** Every file and its bytes, hidden ones too. */
std::map<std::string, std::string>
Snapshot(const fs::path & out)
{
  std::map<std::string, std::string> files;
  for (const auto & e : fs::directory_iterator(out))
    files[e.path().filename().string()] = ReadText(e.path());
  return files;
}
} // namespace

TEST(OutputFolder, ConcurrentRunsLeaveOneRunsCompleteSet)
{
  const fs::path           out = Work("concurrent") / "out";
  std::vector<double>      thresholds = { 0.40, 0.45, 0.50, 0.55, 0.60, 0.65 };
  std::vector<CommandResult> results(thresholds.size());
  std::vector<std::thread> runs;
  for (std::size_t k = 0; k < thresholds.size(); ++k)
    runs.emplace_back([&, k]() { results[k] = RunCommand(Centerline(out, thresholds[k]), CommandOptions{ 120.0 }); });
  for (auto & t : runs)
    t.join();
  for (const auto & r : results)
    ASSERT_EQ(r.exitCode, 0) << r;
  const double threshold = ExpectOneRunsFolder(out);
  EXPECT_NE(std::find(thresholds.begin(), thresholds.end(), threshold), thresholds.end());
  EXPECT_TRUE(Leftovers(out).empty()) << Leftovers(out).front();
  // A user's file in the folder survives the swaps.
  std::ofstream(out / "notes.txt") << "mine\n";
  ASSERT_EQ(RunCommand(Centerline(out, 0.5), CommandOptions{ 120.0 }).exitCode, 0);
  EXPECT_EQ(ReadText(out / "notes.txt"), "mine\n");
}

TEST(OutputFolder, KilledRunsLeaveOneRunOrNone)
{
  const fs::path out = Work("killed") / "out";
  // A run's duration: the shorter of two (the first may pay for cold caches).
  double duration = 1e9;
  for (int k = 0; k < 2; ++k)
  {
    const auto r = RunCommand(Centerline(out, 0.5), CommandOptions{ 120.0 });
    ASSERT_EQ(r.exitCode, 0) << r;
    duration = std::min(duration, r.seconds);
  }
  std::mt19937                           random(22);
  std::uniform_real_distribution<double> when(0.02, 0.95);
  // One run goes on while ten others are killed, at delays spread over a
  // run's duration, into the same folder.
  CommandResult goingOn;
  std::thread   other([&]() { goingOn = RunCommand(Centerline(out, 0.45), CommandOptions{ 120.0 }); });
  std::vector<std::thread> killed;
  std::atomic<int>         kills{ 0 };
  for (int k = 0; k < 10; ++k)
  {
    CommandOptions options{ 120.0 };
    options.interruptAfter = when(random) * duration;
    options.interruptSignal = SIGKILL;
    killed.emplace_back([&, options, k]() {
      const auto r = RunCommand(Centerline(out, 0.55 + 0.01 * k), options);
      EXPECT_TRUE(r.signal == SIGKILL || r.exitCode == 0) << r;
      kills += r.signal == SIGKILL;
    });
    if (k % 2 == 1)
    {
      for (auto & t : killed)
        t.join();
      killed.clear();
      // At any point between the kills, read as a careful reader does:
      // under a shared lock, so that no commit swaps the folder meanwhile.
      const int lock = ::open((out / ".tubevote.lock").c_str(), O_RDONLY | O_CLOEXEC);
      ASSERT_GE(lock, 0);
      ASSERT_EQ(::flock(lock, LOCK_SH), 0);
      ExpectOneRunsFolder(out);
      ::close(lock);
    }
  }
  other.join();
  ASSERT_EQ(goingOn.exitCode, 0) << goingOn;
  EXPECT_GE(kills.load(), 4) << "the delays did not fall inside the runs";
  ExpectOneRunsFolder(out);
  // The next commit removes what the killed runs left.
  ASSERT_EQ(RunCommand(Centerline(out, 0.5), CommandOptions{ 120.0 }).exitCode, 0);
  EXPECT_EQ(ExpectOneRunsFolder(out), 0.5);
  EXPECT_TRUE(Leftovers(out).empty()) << Leftovers(out).front();
}

TEST(OutputFolder, FailedRunLeavesThePreviousFolderByteIdentical)
{
  const fs::path dir = Work("failed");
  const fs::path out = dir / "out";
  ASSERT_EQ(RunCommand(Centerline(out, 0.5), CommandOptions{ 120.0 }).exitCode, 0);
  const auto before = Snapshot(out);
  // Bad input: refused before anything is written.
  auto bad = RunCommand({ TUBEVOTE_EXECUTABLE, "centerline", std::string(TUBEVOTE_BAD_CORPUS_DIR) + "/truncated.off",
                          "--rmax", "1", "--quiet", "-o", out.string() });
  EXPECT_EQ(bad.exitCode, 2) << bad;
  EXPECT_EQ(Snapshot(out), before);
  // A failure while writing, after the staging folder was made: an
  // explicit output under a file.
  std::ofstream(dir / "afile") << "x";
  auto command = Centerline(out, 0.6);
  command.insert(command.end(), { "--output-curve", (dir / "afile" / "curve.mrk.json").string() });
  bad = RunCommand(command, CommandOptions{ 120.0 });
  EXPECT_EQ(bad.exitCode, 2) << bad;
  EXPECT_EQ(Snapshot(out), before);
  EXPECT_TRUE(Leftovers(out).empty()) << Leftovers(out).front();
}

TEST(Soak, TwentyParallelRunsGiveTheGraphOfOneRun)
{
  const fs::path dir = Work("parallel");
  ASSERT_EQ(RunCommand(Centerline(dir / "reference", 0.5), CommandOptions{ 120.0 }).exitCode, 0);
  const auto reference = tubevote::ReadCenterlineGraphJSON((dir / "reference" / "centerline.json").string());
  std::vector<CommandResult> results(20);
  std::vector<std::thread>   runs;
  for (std::size_t k = 0; k < results.size(); ++k)
    runs.emplace_back([&, k]() {
      results[k] = RunCommand(Centerline(dir / ("run" + std::to_string(k)), 0.5), CommandOptions{ 240.0 });
    });
  for (auto & t : runs)
    t.join();
  for (std::size_t k = 0; k < results.size(); ++k)
  {
    ASSERT_EQ(results[k].exitCode, 0) << results[k];
    const fs::path folder = dir / ("run" + std::to_string(k));
    const auto     graph = tubevote::ReadCenterlineGraphJSON((folder / "centerline.json").string());
    ASSERT_EQ(graph->GetNumberOfVertices(), reference->GetNumberOfVertices()) << "run " << k;
    ASSERT_EQ(graph->GetEdges(), reference->GetEdges()) << "run " << k;
    for (std::size_t i = 0; i < graph->GetNumberOfVertices(); ++i)
    {
      EXPECT_EQ(graph->GetVertex(i).Position, reference->GetVertex(i).Position) << "run " << k << " vertex " << i;
      EXPECT_EQ(graph->GetVertex(i).Radius, reference->GetVertex(i).Radius) << "run " << k << " vertex " << i;
    }
  }
}
