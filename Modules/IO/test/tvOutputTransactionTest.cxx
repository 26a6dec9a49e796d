/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::OutputTransaction: commit renames all temporaries; a
// failure before commit leaves previous files untouched and no temporaries.

#include "tvIOTestUtilities.h"
#include "tvOutputTransaction.h"

#include <sys/stat.h>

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
