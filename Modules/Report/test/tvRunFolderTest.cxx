/*=========================================================================
 *  ReadRunFolder (tvRunFolder.h): a run folder's centerline.json, checked,
 *  and where the run's input is now.
 *=========================================================================*/
#include "tvRunFolder.h"

#include "tvInputError.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>

namespace fs = std::filesystem;

namespace
{
struct Folder
{
  fs::path path;
  Folder()
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() / (std::string("tvreport-") + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path / "run");
  }
  ~Folder()
  {
    std::error_code e;
    fs::remove_all(path, e);
  }
};

void
Write(const fs::path & path, const std::string & text)
{
  std::ofstream(path, std::ios::binary) << text;
}

std::string
Graph(const std::string & run)
{
  return R"({"vertices": [{"id": 0, "position": [0, 0, 0], "radius": 1}], "edges": [], "branches": [], "run": )" +
         run + "}";
}

void
ExpectInputError(const std::string & folder, std::initializer_list<const char *> words)
{
  try
  {
    tubevote::ReadRunFolder(folder);
    ADD_FAILURE() << "no InputError for " << folder;
  }
  catch (const tubevote::InputError & e)
  {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const char * w : words)
      EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
  }
}
} // namespace

TEST(RunFolder, BadFoldersGiveOneLineErrorsNamingThem)
{
  Folder f;
  ExpectInputError((f.path / "nowhere").string(), { "nowhere", "no such folder" });
  Write(f.path / "file.txt", "x");
  ExpectInputError((f.path / "file.txt").string(), { "file.txt", "is not a folder" });
  ExpectInputError((f.path / "run").string(), { "run", "holds no centerline.json" });
  Write(f.path / "run" / "centerline.json", R"({"vertices": [)");
  ExpectInputError((f.path / "run").string(), { "centerline.json", "is not valid JSON" });
  Write(f.path / "run" / "centerline.json", R"({"vertices": [], "edges": []})");
  ExpectInputError((f.path / "run").string(), { "centerline.json", "\"branches\"" });
  Write(f.path / "run" / "centerline.json", "[1, 2]");
  ExpectInputError((f.path / "run").string(), { "\"vertices\"" });
  Write(f.path / "run" / "centerline.json", R"({"vertices": [{"id": 0, "position": [0, 0]}], "edges": [], "branches": []})");
  ExpectInputError((f.path / "run").string(), { "vertex 0", "position" });
  Write(f.path / "run" / "centerline.json",
        R"({"vertices": [{"id": 0, "position": [0, 0, 0], "radius": 1}], "edges": [[0, 1]], "branches": []})");
  ExpectInputError((f.path / "run").string(), { "edge", "[0,1]" });
}

TEST(RunFolder, FindsTheInputWhereTheRunReadIt)
{
  Folder f;
  fs::create_directories(f.path / "data");
  Write(f.path / "data" / "scan.off", "12345");
  const std::string record = R"({"input": "scan.off", "inputBytes": 5, "inputPath": ")" +
                             (f.path / "data" / "scan.off").string() + "\"}";
  Write(f.path / "run" / "centerline.json", Graph(record));
  const auto run = tubevote::ReadRunFolder((f.path / "run").string());
  EXPECT_EQ(run.inputPath, (f.path / "data" / "scan.off").string());
  EXPECT_TRUE(run.inputNote.empty());
  EXPECT_EQ(run.graph["vertices"].size(), 1u);
}

TEST(RunFolder, FindsAMovedInputBesideTheFolderOnlyWithItsSize)
{
  Folder f;
  const std::string record = R"({"input": "scan.off", "inputBytes": 5, "inputPath": "/no/such/scan.off"})";
  Write(f.path / "run" / "centerline.json", Graph(record));
  Write(f.path / "scan.off", "12345"); // beside the run folder
  EXPECT_EQ(tubevote::ReadRunFolder((f.path / "run").string()).inputPath, (f.path / "scan.off").string());

  Write(f.path / "scan.off", "123456"); // another file of that name
  const auto changed = tubevote::ReadRunFolder((f.path / "run").string());
  EXPECT_TRUE(changed.inputPath.empty());
  EXPECT_NE(changed.inputNote.find("/no/such/scan.off is no longer there"), std::string::npos) << changed.inputNote;
  EXPECT_NE(changed.inputNote.find("5 bytes"), std::string::npos) << changed.inputNote;

  Write(f.path / "run" / "centerline.json", Graph("{}")); // arrays, no file (Python)
  EXPECT_EQ(tubevote::ReadRunFolder((f.path / "run").string()).inputNote, "the run records no input file");
}
