/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::OutputTransaction: commit renames all temporaries; a
// failure before commit leaves previous files untouched and no temporaries.

#include "tvIOTestUtilities.h"
#include "tvOutputTransaction.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

using tubevote::testing::ExpectInputError;
using tubevote::testing::TempDir;
using tubevote::testing::WriteFile;

namespace
{
std::string
ReadText(const std::string & path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::string>
ListFolder(const std::filesystem::path & folder)
{
  std::vector<std::string> names;
  for (const auto & entry : std::filesystem::directory_iterator(folder))
  {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}
} // namespace

TEST(OutputTransaction, CommitRenamesAll)
{
  TempDir           dir;
  const std::string out = dir / "results/run1"; // created with parents
  {
    tubevote::OutputTransaction tx(out);
    const std::string           a = tx.TemporaryPath("centerline.json");
    const std::string           b = tx.TemporaryPath("centerline.vtp");
    EXPECT_EQ(tx.TemporaryPath("centerline.json"), a);
    EXPECT_NE(a, tx.FinalPath("centerline.json"));
    EXPECT_EQ(std::filesystem::path(a).parent_path(), std::filesystem::path(out));
    EXPECT_EQ(std::filesystem::path(a).filename().string()[0], '.'); // hidden
    EXPECT_EQ(std::filesystem::path(a).extension(), ".json");          // extension kept
    WriteFile(a, "json");
    WriteFile(b, "vtp");
    EXPECT_FALSE(std::filesystem::exists(tx.FinalPath("centerline.json")));
    tx.Commit();
    EXPECT_TRUE(tx.IsCommitted());
  }
  EXPECT_EQ(ListFolder(out), (std::vector<std::string>{ "centerline.json", "centerline.vtp" }));
  EXPECT_EQ(ReadText(out + "/centerline.json"), "json");
  EXPECT_EQ(ReadText(out + "/centerline.vtp"), "vtp");
}

TEST(OutputTransaction, CommitReplacesOldFiles)
{
  TempDir dir;
  WriteFile(dir / "centerline.json", "old");
  tubevote::OutputTransaction tx(dir.Path().string());
  WriteFile(tx.TemporaryPath("centerline.json"), "new");
  tx.Commit();
  EXPECT_EQ(ReadText(dir / "centerline.json"), "new");
  EXPECT_EQ(ListFolder(dir.Path()), (std::vector<std::string>{ "centerline.json" }));
}

TEST(OutputTransaction, ExceptionBeforeCommitKeepsOldFiles)
{
  TempDir dir;
  WriteFile(dir / "centerline.json", "old json");
  WriteFile(dir / "centerline.vtp", "old vtp");
  try
  {
    tubevote::OutputTransaction tx(dir.Path().string());
    WriteFile(tx.TemporaryPath("centerline.json"), "new json");
    WriteFile(tx.TemporaryPath("centerline.vtp"), "half a fi");
    throw std::runtime_error("the run failed");
  }
  catch (const std::runtime_error &)
  {
  }
  EXPECT_EQ(ReadText(dir / "centerline.json"), "old json");
  EXPECT_EQ(ReadText(dir / "centerline.vtp"), "old vtp");
  EXPECT_EQ(ListFolder(dir.Path()), (std::vector<std::string>{ "centerline.json", "centerline.vtp" }));
}

TEST(OutputTransaction, CommitFailsWhenAFileWasNeverWritten)
{
  TempDir dir;
  WriteFile(dir / "a.json", "old a");
  tubevote::OutputTransaction tx(dir.Path().string());
  WriteFile(tx.TemporaryPath("a.json"), "new a");
  tx.TemporaryPath("b.json"); // never written
  ExpectInputError([&] { tx.Commit(); }, { "b.json", "never written" });
  EXPECT_EQ(ReadText(dir / "a.json"), "old a"); // nothing renamed
  EXPECT_EQ(ListFolder(dir.Path()), (std::vector<std::string>{ "a.json" }));
}

TEST(OutputTransaction, RejectsFolderNames)
{
  TempDir                     dir;
  tubevote::OutputTransaction tx(dir.Path().string());
  ExpectInputError([&] { tx.TemporaryPath("sub/x.json"); }, { "sub/x.json", "plain name" });
}

TEST(OutputTransaction, UnwritableFolder)
{
  TempDir dir;
  WriteFile(dir / "afile", "x");
  ExpectInputError([&] { tubevote::OutputTransaction tx(dir / "afile"); }, { "afile", "not a folder" });
  ExpectInputError([&] { tubevote::OutputTransaction tx(dir / "afile/sub"); }, { "afile/sub", "cannot create" });
  if (::geteuid() != 0) // root ignores permissions
  {
    std::filesystem::create_directory(dir / "readonly");
    ::chmod((dir / "readonly").c_str(), 0555);
    ExpectInputError([&] { tubevote::OutputTransaction tx(dir / "readonly"); }, { "readonly", "not writable" });
    ::chmod((dir / "readonly").c_str(), 0755);
  }
}

// ---------------------------------------------------- OutputScope::Folder
namespace
{
/** The names a folder-scope commit writes besides the run's files. */
std::vector<std::string>
WithFolderFiles(std::vector<std::string> names)
{
  names.push_back(".tubevote-run");
  names.push_back(".tubevote.lock");
  std::sort(names.begin(), names.end());
  return names;
}

/** Writes `path`, making its folder. */
void
Put(const std::filesystem::path & path, const std::string & content)
{
  std::filesystem::create_directories(path.parent_path());
  WriteFile(path.string(), content);
}

/** A pid that is no longer in use (a child that has exited). */
long
DeadPid()
{
  const pid_t child = ::fork();
  if (child == 0)
    ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return static_cast<long>(child);
}
} // namespace

TEST(OutputTransaction, FolderScopeStagesNextToTheFolderAndSwapsItIn)
{
  TempDir        dir;
  const auto     out = dir.Path() / "out";
  Put(out / "centerline.json", "old");
  Put(out / "notes.txt", "user");
  {
    tubevote::OutputTransaction tx(out.string(), tubevote::OutputScope::Folder, "20260101T000000Z-1-ab");
    ASSERT_FALSE(tx.GetStagingDirectory().empty());
    const std::filesystem::path staging(tx.GetStagingDirectory());
    EXPECT_EQ(staging.parent_path(), dir.Path());
    EXPECT_EQ(staging.filename().string().rfind(".out.tvstage-", 0), 0u);
    WriteFile(tx.TemporaryPath("centerline.json"), "new");
    WriteFile(tx.TemporaryPath("branches.csv"), "csv");
    EXPECT_EQ(ReadText((out / "centerline.json").string()), "old"); // nothing in place yet
    tx.Commit();
  }
  EXPECT_EQ(ListFolder(out), WithFolderFiles({ "branches.csv", "centerline.json", "notes.txt" }));
  EXPECT_EQ(ReadText((out / "centerline.json").string()), "new");
  EXPECT_EQ(ReadText((out / "notes.txt").string()), "user"); // the user's file is kept
  EXPECT_EQ(ReadText((out / ".tubevote-run").string()),
            "tubevote-run 20260101T000000Z-1-ab\ncenterline.json\nbranches.csv\n");
  EXPECT_EQ(ListFolder(dir.Path()), (std::vector<std::string>{ "out" })); // no staging left
  // The next run writes one file: the previous run's other file goes.
  {
    tubevote::OutputTransaction tx(out.string(), tubevote::OutputScope::Folder);
    WriteFile(tx.TemporaryPath("centerline.json"), "newer");
    tx.Commit();
  }
  EXPECT_EQ(ListFolder(out), WithFolderFiles({ "centerline.json", "notes.txt" }));
}

TEST(OutputTransaction, FolderScopeWithoutCommitLeavesTheFolderAndNoStaging)
{
  TempDir    dir;
  const auto out = dir.Path() / "out";
  Put(out / "centerline.json", "old");
  {
    tubevote::OutputTransaction tx(out.string(), tubevote::OutputScope::Folder);
    WriteFile(tx.TemporaryPath("centerline.json"), "new");
  }
  EXPECT_EQ(ListFolder(out), (std::vector<std::string>{ "centerline.json" }));
  EXPECT_EQ(ReadText((out / "centerline.json").string()), "old");
  EXPECT_EQ(ListFolder(dir.Path()), (std::vector<std::string>{ "out" }));
}

TEST(OutputTransaction, FolderScopeWithASubFolderRenamesEachFile)
{
  TempDir    dir;
  const auto out = dir.Path() / "out";
  std::filesystem::create_directories(out / "mine");
  Put(out / "mine" / "a.txt", "a");
  {
    tubevote::OutputTransaction tx(out.string(), tubevote::OutputScope::Folder);
    WriteFile(tx.TemporaryPath("centerline.json"), "new");
    tx.Commit();
  }
  EXPECT_EQ(ListFolder(out), WithFolderFiles({ "centerline.json", "mine" }));
  EXPECT_EQ(ReadText((out / "mine" / "a.txt").string()), "a");
  EXPECT_EQ(ListFolder(dir.Path()), (std::vector<std::string>{ "out" }));
  // A folder where a file goes: refused, nothing changed.
  std::filesystem::create_directories(out / "branches.csv");
  tubevote::OutputTransaction tx(out.string(), tubevote::OutputScope::Folder);
  WriteFile(tx.TemporaryPath("centerline.json"), "newer");
  WriteFile(tx.TemporaryPath("branches.csv"), "csv");
  ExpectInputError([&] { tx.Commit(); }, { "branches.csv", "not a file" });
  EXPECT_EQ(ReadText((out / "centerline.json").string()), "new");
  EXPECT_TRUE(std::filesystem::is_directory(out / "branches.csv"));
  EXPECT_EQ(ListFolder(dir.Path()), (std::vector<std::string>{ "out" }));
}

TEST(OutputTransaction, NextCommitRemovesTheStagingFolderOfADeadRun)
{
  TempDir    dir;
  const auto out = dir.Path() / "out";
  Put(out / "centerline.json", "old");
  const std::string deadId = "20260101T000000Z-" + std::to_string(DeadPid()) + "-00";
  // Killed before its exchange: still marked as staging.
  const auto unswapped = dir.Path() / (".out.tvstage-" + deadId);
  Put(unswapped / ".tubevote-staging", "");
  Put(unswapped / ".tubevote-run", "tubevote-run " + deadId + "\ncenterline.json\n");
  Put(unswapped / "centerline.json", "half");
  // Killed after its swap, before removing the old folder: a user file
  // added meanwhile comes back.
  const std::string deadId2 = "20260101T000001Z-" + std::to_string(DeadPid()) + "-01";
  const auto        swapped = dir.Path() / (".out.tvstage-" + deadId2);
  Put(swapped / ".tubevote-run", "tubevote-run earlier\ncenterline.json\n");
  Put(swapped / "centerline.json", "older");
  Put(swapped / "late.txt", "user");
  // A live run's staging folder (this process) stays.
  tubevote::OutputTransaction live(out.string(), tubevote::OutputScope::Folder);
  {
    tubevote::OutputTransaction tx(out.string(), tubevote::OutputScope::Folder);
    WriteFile(tx.TemporaryPath("centerline.json"), "new");
    tx.Commit();
  }
  EXPECT_EQ(ListFolder(out), WithFolderFiles({ "centerline.json", "late.txt" }));
  EXPECT_EQ(ReadText((out / "centerline.json").string()), "new");
  EXPECT_EQ(ListFolder(dir.Path()),
            (std::vector<std::string>{ std::filesystem::path(live.GetStagingDirectory()).filename().string(), "out" }));
}

TEST(OutputTransaction, MessagesNameStagedFilesAsTheirFinalPaths)
{
  EXPECT_EQ(tubevote::NameStagedFilesAsFinal("/a/.out.tvstage-20261218T160311Z-22060-886c2eeb6647ef37/centerline.json: "
                                             "disk full"),
            "/a/out/centerline.json: disk full");
  EXPECT_EQ(tubevote::NameStagedFilesAsFinal("/a/.out.tvstage-given/x: y"), "/a/.out.tvstage-given/x: y");
  // The id a staging folder really has.
  TempDir                     dir;
  tubevote::OutputTransaction tx((dir.Path() / "out").string(), tubevote::OutputScope::Folder);
  EXPECT_EQ(tubevote::NameStagedFilesAsFinal(tx.TemporaryPath("centerline.json")),
            (dir.Path() / "out" / "centerline.json").string());
}

TEST(OutputTransaction, FolderScopeThroughASymlinkSwapsItsTarget)
{
  TempDir    dir;
  const auto target = dir.Path() / "real";
  Put(target / "centerline.json", "old");
  std::filesystem::create_directory_symlink(target, dir.Path() / "link");
  {
    tubevote::OutputTransaction tx((dir.Path() / "link").string(), tubevote::OutputScope::Folder);
    WriteFile(tx.TemporaryPath("centerline.json"), "new");
    tx.Commit();
  }
  EXPECT_TRUE(std::filesystem::is_symlink(dir.Path() / "link"));
  EXPECT_EQ(ReadText((dir.Path() / "link" / "centerline.json").string()), "new");
  EXPECT_EQ(ListFolder(dir.Path()), (std::vector<std::string>{ "link", "real" }));
}
