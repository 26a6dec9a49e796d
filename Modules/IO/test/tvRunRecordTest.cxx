/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of the run record (tvRunRecord.h): the id's form, the input's
// CRC-32 against its published check value, the given ids refused, and
// the "run" section of centerline.json read back.

#include "tvCenterlineGraphIO.h"
#include "tvIOTestUtilities.h"
#include "tvRunRecord.h"
#include "tvUsageError.h"

#include <regex>

#include <unistd.h>

using tubevote::testing::ExpectInputError;
using tubevote::testing::TempDir;
using tubevote::testing::WriteFile;

TEST(RunRecord, IdNamesTimeProcessAndRandomDigits)
{
  const std::string id = tubevote::MakeRunId();
  EXPECT_TRUE(std::regex_match(id, std::regex("[0-9]{8}T[0-9]{6}Z-[0-9]+-[0-9a-f]{16}"))) << id;
  EXPECT_NE(id.find("-" + std::to_string(::getpid()) + "-"), std::string::npos) << id;
  EXPECT_NE(tubevote::MakeRunId(), id);
}

TEST(RunRecord, InputChecksumIsZlibsCRC32)
{
  TempDir dir;
  WriteFile(dir / "input.off", "123456789"); // CRC-32 check value: cbf43926
  const auto record = tubevote::MakeRunRecord("run-1", dir / "input.off");
  EXPECT_EQ(record.id, "run-1");
  EXPECT_EQ(record.version, std::string(tubevote::TubeVoteVersion()));
  EXPECT_EQ(record.inputName, "input.off");
  EXPECT_EQ(record.inputPath, std::filesystem::absolute(dir / "input.off").lexically_normal().string());
  EXPECT_EQ(record.inputBytes, 9u);
  EXPECT_EQ(record.inputCRC32, "cbf43926");
  EXPECT_TRUE(tubevote::MakeRunRecord("run-2", "").inputCRC32.empty());
  ExpectInputError([&] { tubevote::MakeRunRecord("run-3", dir / "missing.off"); }, { "missing.off", "checksum" });
}

TEST(RunRecord, GivenIdsArePlainNames)
{
  EXPECT_NO_THROW(tubevote::CheckRunId(""));
  EXPECT_NO_THROW(tubevote::CheckRunId("job-42.sample_3"));
  for (const std::string & bad : std::vector<std::string>{ "a b", "a/b", "..", "line\nbreak", std::string(129, 'x') })
    EXPECT_THROW(tubevote::CheckRunId(bad), tubevote::UsageError) << bad;
}

TEST(RunRecord, CenterlineJSONReadsTheRunBack)
{
  TempDir dir;
  auto    graph = itk::CenterlineGraph::New();
  graph->AddVertex(itk::CenterlineGraph::Vertex());
  tubevote::GraphFileMetadata metadata;
  metadata.run = { "20261218T000000Z-1-0123456789abcdef", "0.1.0", "in.off", 9, "cbf43926" };
  tubevote::WriteCenterlineGraphJSON(*graph, dir / "centerline.json", metadata);
  tubevote::GraphFileMetadata back;
  tubevote::ReadCenterlineGraphJSON(dir / "centerline.json", &back);
  EXPECT_EQ(back.run.id, metadata.run.id);
  EXPECT_EQ(back.run.version, "0.1.0");
  EXPECT_EQ(back.run.inputName, "in.off");
  EXPECT_EQ(back.run.inputBytes, 9u);
  EXPECT_EQ(back.run.inputCRC32, "cbf43926");
}
