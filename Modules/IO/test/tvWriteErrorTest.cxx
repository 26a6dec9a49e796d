/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::ThrowWriteError and the writers that use it (issue
// 22): a full disk (a symlink to /dev/full), a missing folder and a
// permission problem are EnvironmentErrors, named as such, in one line.

#include "tvCenterlineGraphIO.h"
#include "tvEnvironmentError.h"
#include "tvIOTestUtilities.h"
#include "tvImageIO.h"
#include "tvWriteError.h"

#include "itkImage.h"

#include <cerrno>
#include <filesystem>

using tubevote::testing::TempDir;

namespace
{
/** Runs \a f, expects an EnvironmentError whose one-line message holds
 * \a path and \a words. */
void
ExpectEnvironmentError(const std::function<void()> & f, const std::string & path, const std::string & words)
{
  try
  {
    f();
    ADD_FAILURE() << "no error for " << path;
  }
  catch (const tubevote::EnvironmentError & e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(words), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.find("0x"), std::string::npos) << message;
  }
  catch (const std::exception & e)
  {
    ADD_FAILURE() << "expected an EnvironmentError, got: " << e.what();
  }
}

itk::CenterlineGraph::Pointer
MakeSegment()
{
  auto                         graph = itk::CenterlineGraph::New();
  itk::CenterlineGraph::Vertex a, b;
  a.Radius = b.Radius = 1.0;
  b.Position[0] = 2.0;
  graph->AddEdge(graph->AddVertex(a), graph->AddVertex(b));
  return graph;
}

itk::Image<float, 3>::Pointer
MakeImage()
{
  auto                       image = itk::Image<float, 3>::New();
  const itk::Size<3>         size = { { 4, 4, 4 } };
  image->SetRegions(itk::ImageRegion<3>(size));
  image->Allocate(true);
  return image;
}
} // namespace

TEST(WriteError, DiskFullIsAnEnvironmentError)
{
  // Writes through a symlink to /dev/full fail with ENOSPC; the writers
  // may delete their failed file, which removes the symlink only.
  TempDir    dir;
  const auto graph = MakeSegment();
  for (const std::string name : { "centerline.json", "centerline.vtp", "centerline.swc", "map.nrrd" })
  {
    const std::string path = dir / name;
    std::filesystem::create_symlink("/dev/full", path);
    ExpectEnvironmentError(
      [&] {
        if (name == "centerline.json")
          tubevote::WriteCenterlineGraphJSON(*graph, path);
        else if (name == "centerline.vtp")
          tubevote::WriteCenterlineGraphVTP(*graph, path);
        else if (name == "centerline.swc")
          tubevote::WriteCenterlineGraphSWC(*graph, path);
        else
          tubevote::WriteImageFile(MakeImage().GetPointer(), path, false);
      },
      path, "disk full");
  }
}

TEST(WriteError, MissingFolderIsAnEnvironmentError)
{
  TempDir    dir;
  const auto graph = MakeSegment();
  const std::string json = dir / "gone/centerline.json";
  ExpectEnvironmentError([&] { tubevote::WriteCenterlineGraphJSON(*graph, json); }, json, "folder does not exist");
  const std::string vtp = dir / "gone/centerline.vtp";
  ExpectEnvironmentError([&] { tubevote::WriteCenterlineGraphVTP(*graph, vtp); }, vtp, "folder does not exist");
  const std::string nrrd = dir / "gone/map.nrrd";
  ExpectEnvironmentError([&] { tubevote::WriteImageFile(MakeImage().GetPointer(), nrrd); }, nrrd,
                         "folder does not exist");
}

TEST(WriteError, ErrnoNamesTheCause)
{
  TempDir           dir;
  const std::string path = dir / "x.json";
  ExpectEnvironmentError([&] { tubevote::ThrowWriteError(path, EACCES); }, path, "permission denied");
  ExpectEnvironmentError([&] { tubevote::ThrowWriteError(path, EROFS); }, path, "read-only file system");
  ExpectEnvironmentError([&] { tubevote::ThrowWriteError(path, EDQUOT); }, path, "disk full");
  ExpectEnvironmentError([&] { tubevote::ThrowWriteError(path, EIO, "the VTK writer failed"); }, path,
                         "cannot write (the VTK writer failed)");
  // A stale ENOENT while the folder exists is not "folder does not exist".
  ExpectEnvironmentError([&] { tubevote::ThrowWriteError(path, ENOENT, "x"); }, path, "cannot write (x)");
  // A file where a folder of the path should be: a bad path, not the machine.
  try
  {
    tubevote::ThrowWriteError(path, ENOTDIR);
  }
  catch (const tubevote::EnvironmentError & e)
  {
    ADD_FAILURE() << "ENOTDIR is a bad path, not an environment failure: " << e.what();
  }
  catch (const tubevote::InputError & e)
  {
    EXPECT_NE(std::string(e.what()).find("not a folder"), std::string::npos) << e.what();
  }
}
