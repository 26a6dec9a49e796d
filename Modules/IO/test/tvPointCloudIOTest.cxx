/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::ReadPointCloud and IsPointCloudFile.

#include "tvIOTestUtilities.h"
#include "tvPointCloudIO.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkPLYWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <cmath>
#include <sstream>

using tubevote::testing::ExpectInputError;
using tubevote::testing::TempDir;
using tubevote::testing::WriteFile;

namespace
{
const char * const PLYHeaderWithNormals = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                          "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                                          "end_header\n";
}

TEST(PointCloudIO, ReadsASCIIPLYWithNormals)
{
  TempDir dir;
  WriteFile(dir / "cloud.ply", std::string(PLYHeaderWithNormals) + "0 0 0 0 0 2\n1 2 3 1 0 0\n-1 0.5 0 0 -1 0\n");
  tubevote::PointCloudReadReport report;
  auto                           cloud = tubevote::ReadPointCloud(dir / "cloud.ply", &report);
  EXPECT_EQ(report.numberOfPoints, 3u);
  EXPECT_TRUE(report.hasNormals);
  EXPECT_EQ(report.format, "PLY");
  ASSERT_EQ(cloud->GetNumberOfPoints(), 3u);
  EXPECT_FLOAT_EQ(cloud->GetPoint(1)[0], 1.0f);
  EXPECT_FLOAT_EQ(cloud->GetPoint(1)[2], 3.0f);
  EXPECT_FLOAT_EQ(cloud->GetPoint(2)[1], 0.5f);
  itk::OrientedPointSet3::PixelType n;
  ASSERT_TRUE(cloud->GetPointData(0, &n));
  EXPECT_FLOAT_EQ(n[2], 1.0f); // scaled to unit length
  ASSERT_TRUE(cloud->GetPointData(2, &n));
  EXPECT_FLOAT_EQ(n[1], -1.0f);
  EXPECT_TRUE(tubevote::IsPointCloudFile(dir / "cloud.ply"));
}

TEST(PointCloudIO, ReadsBinaryPLYWithoutNormals)
{
  TempDir dir;
  auto    points = vtkSmartPointer<vtkPoints>::New();
  for (int i = 0; i < 10; ++i)
  {
    points->InsertNextPoint(i, 2.0 * i, -0.5 * i);
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  auto writer = vtkSmartPointer<vtkPLYWriter>::New();
  writer->SetInputData(poly);
  writer->SetFileTypeToBinary();
  writer->SetFileName((dir / "cloud.ply").c_str());
  ASSERT_EQ(writer->Write(), 1);
  tubevote::PointCloudReadReport report;
  auto                           cloud = tubevote::ReadPointCloud(dir / "cloud.ply", &report);
  EXPECT_EQ(report.numberOfPoints, 10u);
  EXPECT_FALSE(report.hasNormals);
  EXPECT_FLOAT_EQ(cloud->GetPoint(7)[1], 14.0f);
  itk::OrientedPointSet3::PixelType n;
  ASSERT_TRUE(cloud->GetPointData(7, &n));
  EXPECT_EQ(n[0], 0.0f);
  EXPECT_EQ(n[1], 0.0f);
  EXPECT_EQ(n[2], 0.0f);
}

TEST(PointCloudIO, ReadsTextClouds)
{
  TempDir dir;
  WriteFile(dir / "cloud.xyz", "# x y z nx ny nz\n0 0 0 0 0 1\n\n1.5\t2 3   # trailing comment\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "cloud.xyz"); }, { "cloud.xyz", "line 4", "earlier lines have 6" });

  WriteFile(dir / "cloud.txt", "# points\n0 0 0\n1.5,2,3\n-1 -2 -3\n");
  tubevote::PointCloudReadReport report;
  auto                           cloud = tubevote::ReadPointCloud(dir / "cloud.txt", &report);
  EXPECT_EQ(report.numberOfPoints, 3u);
  EXPECT_FALSE(report.hasNormals);
  EXPECT_EQ(report.format, "text");
  EXPECT_FLOAT_EQ(cloud->GetPoint(1)[0], 1.5f);
  EXPECT_FLOAT_EQ(cloud->GetPoint(2)[2], -3.0f);

  WriteFile(dir / "cloud.pts", "2\n0 0 0 0 3 4\n1 1 1 1 0 0\n");
  cloud = tubevote::ReadPointCloud(dir / "cloud.pts", &report);
  EXPECT_EQ(report.numberOfPoints, 2u);
  EXPECT_TRUE(report.hasNormals);
  itk::OrientedPointSet3::PixelType n;
  ASSERT_TRUE(cloud->GetPointData(0, &n));
  EXPECT_FLOAT_EQ(n[1], 0.6f);
  EXPECT_FLOAT_EQ(n[2], 0.8f);
  EXPECT_TRUE(tubevote::IsPointCloudFile(dir / "cloud.pts"));
}

TEST(PointCloudIO, PLYWithFacesIsAMesh)
{
  TempDir dir;
  WriteFile(dir / "mesh.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_FALSE(tubevote::IsPointCloudFile(dir / "mesh.ply"));
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "mesh.ply"); }, { "mesh.ply", "1 faces", "mesh" });
  WriteFile(dir / "mesh.off", "OFF\n");
  EXPECT_FALSE(tubevote::IsPointCloudFile(dir / "mesh.off"));
}

TEST(PointCloudIO, BadInput)
{
  TempDir dir;
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "none.xyz"); }, { "none.xyz", "not found" });
  WriteFile(dir / "empty.xyz", "");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "empty.xyz"); }, { "empty.xyz", "empty" });
  WriteFile(dir / "comments.xyz", "# nothing here\n\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "comments.xyz"); }, { "comments.xyz", "no points" });
  WriteFile(dir / "nan.xyz", "0 0 0\n1 nan 0\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "nan.xyz"); }, { "nan.xyz", "line 2", "non-finite" });
  WriteFile(dir / "inf.xyz", "0 0 0\n1 1 -inf\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "inf.xyz"); }, { "inf.xyz", "non-finite" });
  WriteFile(dir / "word.xyz", "0 0 zero\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "word.xyz"); }, { "word.xyz", "cannot parse 'zero'" });
  WriteFile(dir / "cut.xyz", "0 0 0\n1 1\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "cut.xyz"); }, { "cut.xyz", "line 2", "found 2" });
  WriteFile(dir / "cut.pts", "5\n0 0 0\n1 1 1\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "cut.pts"); }, { "cut.pts", "truncated", "announces 5" });
  WriteFile(dir / "zero.xyz", "0 0 0 0 0 0\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "zero.xyz"); }, { "zero.xyz", "zero-length normal" });
  WriteFile(dir / "cut.ply", std::string(PLYHeaderWithNormals) + "0 0 0 0 0 1\n1 2 3 1 0 0\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "cut.ply"); }, { "cut.ply", "truncated" });
  WriteFile(dir / "nan.ply", std::string(PLYHeaderWithNormals) + "0 0 0 0 0 1\n1 nan 3 1 0 0\n0 0 1 0 1 0\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "nan.ply"); }, { "nan.ply", "non-finite" });
  WriteFile(dir / "bad.ply", "pyl\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "bad.ply"); }, { "bad.ply", "not a PLY" });
  WriteFile(dir / "header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "header.ply"); }, { "header.ply", "end_header" });
  WriteFile(dir / "cloud.las", "x");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "cloud.las"); }, { "cloud.las", "unsupported" });
}

// Robustness: good clouds cut at several lengths or with overwritten bytes
// must read or throw InputError; never crash, hang or print on stderr.
TEST(PointCloudIO, DamagedFilesNeverCrash)
{
  TempDir dir;
  {
    // vtkPLYWriter does not write normals: write both PLY flavours by hand.
    const std::string header = "element vertex 20\nproperty float x\nproperty float y\nproperty float z\n"
                               "property float nx\nproperty float ny\nproperty float nz\nend_header\n";
    std::string        binary = "ply\nformat binary_little_endian 1.0\n" + header;
    std::ostringstream ascii;
    ascii << "ply\nformat ascii 1.0\n" << header;
    for (int i = 0; i < 20; ++i)
    {
      const float values[6] = { static_cast<float>(i), 0.5f * i, 1.0f, 0.0f, 0.0f, 1.0f };
      binary.append(reinterpret_cast<const char *>(values), sizeof(values)); // little-endian test machine
      ascii << values[0] << " " << values[1] << " " << values[2] << " 0 0 1\n";
    }
    WriteFile(dir / "good.ply", binary);
    WriteFile(dir / "ascii.ply", ascii.str());
  }
  WriteFile(dir / "good.xyz", "# cloud\n0 0 0 0 0 1\n1 0 0 0 0 1\n2 0 0 0 0 1\n3 0 0 0 0 1\n4 0 0 0 0 1\n");
  for (const std::string name : { "good.ply", "ascii.ply", "good.xyz" })
  {
    tubevote::PointCloudReadReport full;
    tubevote::ReadPointCloud(dir / name, &full);
    EXPECT_TRUE(full.hasNormals) << name;
    std::ifstream     in(dir / name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string ext = name.substr(name.find('.'));
    std::vector<std::string> variants;
    for (const double fraction : { 0.05, 0.3, 0.5, 0.7, 0.9, 0.99 })
    {
      variants.push_back(bytes.substr(0, static_cast<std::size_t>(fraction * bytes.size())));
    }
    for (const double fraction : { 0.1, 0.4, 0.6, 0.8, 0.95 })
    {
      std::string damaged = bytes;
      const auto  at = static_cast<std::size_t>(fraction * bytes.size());
      for (std::size_t k = at; k < std::min(at + 6, damaged.size()); ++k)
      {
        damaged[k] = static_cast<char>(0xFF);
      }
      variants.push_back(damaged);
    }
    for (std::size_t v = 0; v < variants.size(); ++v)
    {
      const std::string path = dir / ("damaged" + std::to_string(v) + ext);
      WriteFile(path, variants[v]);
      if (std::getenv("TUBEVOTE_PRINT_ERRORS") != nullptr)
      {
        std::cout << "reading " << name << " variant " << v << std::endl; // to find a crashing variant
      }
      ::testing::internal::CaptureStderr();
      try
      {
        tubevote::PointCloudReadReport report;
        tubevote::ReadPointCloud(path, &report);
        EXPECT_GT(report.numberOfPoints, 0u);
      }
      catch (const tubevote::InputError & e)
      {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
      }
      EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << name << " variant " << v;
    }
  }
}

// --- regressions found by fuzzing (Testing/Fuzz/tvFuzzPointCloudReader) ----

// crash-1d4afd89: a PLY cloud whose vertex element has x, q, z (no y).
// vtkPLYReader logged "Cannot read geometry", closed the file and went on
// with the freed PlyFile (segfault in vtkPLY::find_element). The header
// check now requires x, y and z before VTK runs.
TEST(PointCloudIO, RegressionFuzzPLYMissingY)
{
  static const char bytes[] = "ply\n"
                              "format ascii 1.0\n"
                              "element vertex 3\n"
                              "property float x\n"
                              "property float q\n"
                              "property float z\n"
                              "property float nx\n"
                              "property float ny\n"
                              "property float nz\n"
                              "end_header\n"
                              "0 0 0 0 0 1\n"
                              "1 0 0 0 0 1\n"
                              "0 1 0 0 0 1\n";
  TempDir dir;
  WriteFile(dir / "noy.ply", std::string(bytes, sizeof(bytes) - 1));
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "noy.ply"); },
                   { "noy.ply", "PLY vertex element has no 'y' property (x, y and z are required)" });
  ExpectInputError([&] { tubevote::IsPointCloudFile(dir / "noy.ply"); }, { "noy.ply", "no 'y' property" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// Normals must be all of nx, ny, nz or none: VTK silently drops a partial
// set, and the cloud would then be read as unoriented.
TEST(PointCloudIO, PLYPartialNormals)
{
  TempDir dir;
  WriteFile(dir / "nxnz.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                              "property float z\nproperty float nx\nproperty float nz\nend_header\n0 0 0 1 0\n1 0 0 0 1\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "nxnz.ply"); },
                   { "nxnz.ply", "normal properties nx, nz but not all of nx, ny, nz" });
  WriteFile(dir / "ny.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                            "property float z\nproperty float ny\nend_header\n0 0 0 1\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "ny.ply"); }, { "ny.ply", "normal property ny but not all" });
  WriteFile(dir / "noxyz.ply", "ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n0\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "noxyz.ply"); }, { "noxyz.ply", "no 'vertex' element" });
}

// Found by fuzzing the fixed reader: a text cloud coordinate of 68 digits is
// a finite double but becomes inf as a float (the fuzz target checks the
// cloud it gets back). Now an InputError; huge or tiny normals are scaled
// without overflow.
TEST(PointCloudIO, RegressionFuzzCoordinateBeyondFloat)
{
  TempDir dir;
  WriteFile(dir / "big.xyz", "66666666666 66666666666666 " + std::string(68, '6') + "\n");
  ExpectInputError([&] { tubevote::ReadPointCloud(dir / "big.xyz"); },
                   { "big.xyz", "point 0 has a coordinate out of the float range" });
  WriteFile(dir / "normals.xyz", "0 0 0 1e200 1e200 0\n1 0 0 0 3e-200 4e-200\n");
  auto                              cloud = tubevote::ReadPointCloud(dir / "normals.xyz");
  itk::OrientedPointSet3::PixelType n;
  ASSERT_TRUE(cloud->GetPointData(0, &n));
  EXPECT_NEAR(n[0], std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(n[1], std::sqrt(0.5), 1e-6);
  ASSERT_TRUE(cloud->GetPointData(1, &n));
  EXPECT_NEAR(n[1], 0.6, 1e-6);
  EXPECT_NEAR(n[2], 0.8, 1e-6);
}
