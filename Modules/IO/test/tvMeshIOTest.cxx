/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::ReadTriangleMesh: one small good file per format with
// known counts and a known coordinate, and one tiny bad file per error case.

#include "tvIOTestUtilities.h"
#include "tvMeshIO.h"

#include <vtkCellArray.h>
#include <vtkPLYWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataWriter.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>

using tubevote::testing::ExpectInputError;
using tubevote::testing::TempDir;
using tubevote::testing::WriteFile;

namespace
{
// A square pyramid: a quad base, 4 side triangles, one repeated-vertex face
// and one zero-area (collinear) face; vertex 5 is unused.
const std::vector<std::array<double, 3>> Points = {
  { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0.5, 0.5, 1 }, { 9, 9, 9 }, { 2, 0, 0 }
};
const std::vector<std::vector<int>> Faces = { { 0, 3, 2, 1 }, { 0, 1, 4 }, { 1, 2, 4 }, { 2, 3, 4 },
                                              { 3, 0, 4 },    { 0, 0, 1 }, { 0, 1, 6 } };
// The same surface with the base split in two triangles (for STL).
const std::vector<std::vector<int>> TriangleFaces = { { 0, 3, 2 }, { 0, 2, 1 }, { 0, 1, 4 }, { 1, 2, 4 },
                                                      { 2, 3, 4 }, { 3, 0, 4 }, { 0, 0, 1 } };

std::string
OFFText()
{
  std::ostringstream s;
  s << "OFF\n# a comment\n" << Points.size() << " " << Faces.size() << " 0\n";
  for (const auto & p : Points)
  {
    s << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  for (const auto & f : Faces)
  {
    s << f.size();
    for (int id : f)
    {
      s << " " << id;
    }
    s << "\n";
  }
  return s.str();
}

vtkSmartPointer<vtkPolyData>
MakePolyData(const std::vector<std::vector<int>> & faces)
{
  auto points = vtkSmartPointer<vtkPoints>::New();
  for (const auto & p : Points)
  {
    points->InsertNextPoint(p[0], p[1], p[2]);
  }
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  for (const auto & f : faces)
  {
    polys->InsertNextCell(static_cast<vtkIdType>(f.size()));
    for (int id : f)
    {
      polys->InsertCellPoint(id);
    }
  }
  auto polyData = vtkSmartPointer<vtkPolyData>::New();
  polyData->SetPoints(points);
  polyData->SetPolys(polys);
  return polyData;
}

void
AppendFloat(std::string & bytes, float value)
{
  char b[4];
  std::memcpy(b, &value, 4); // the test machine is little-endian like STL
  bytes.append(b, 4);
}

std::string
BinarySTL(const std::string & header80, const std::vector<std::vector<int>> & faces)
{
  std::string bytes = header80;
  bytes.resize(80, ' ');
  const auto n = static_cast<std::uint32_t>(faces.size());
  for (int k = 0; k < 4; ++k)
  {
    bytes.push_back(static_cast<char>((n >> (8 * k)) & 0xFF));
  }
  for (const auto & f : faces)
  {
    for (int k = 0; k < 3; ++k)
    {
      AppendFloat(bytes, 0.0f);
    }
    for (int id : f)
    {
      for (int d = 0; d < 3; ++d)
      {
        AppendFloat(bytes, static_cast<float>(Points[id][d]));
      }
    }
    bytes.append(2, '\0');
  }
  return bytes;
}

void
ExpectApex(const tubevote::TriangleMeshType * mesh)
{
  // The apex (0.5, 0.5, 1) must be one of the mesh points.
  bool found = false;
  for (auto it = mesh->GetPoints()->Begin(); it != mesh->GetPoints()->End(); ++it)
  {
    const auto & p = it.Value();
    found = found || (p[0] == 0.5f && p[1] == 0.5f && p[2] == 1.0f);
  }
  EXPECT_TRUE(found);
  for (auto it = mesh->GetCells()->Begin(); it != mesh->GetCells()->End(); ++it)
  {
    EXPECT_EQ(it.Value()->GetNumberOfPoints(), 3u);
  }
}

// Counts expected from a file holding Points and Faces as they are.
void
ExpectPyramidCounts(const tubevote::MeshReadReport & report, const tubevote::TriangleMeshType * mesh)
{
  EXPECT_EQ(report.numberOfPoints, 7u);
  EXPECT_EQ(report.numberOfInputFaces, 7u);
  EXPECT_EQ(report.numberOfTriangles, 6u);
  EXPECT_EQ(report.numberOfDegenerateFaces, 2u);
  EXPECT_EQ(report.numberOfNonTriangleFacesTriangulated, 1u);
  EXPECT_EQ(mesh->GetNumberOfPoints(), 7u);
  EXPECT_EQ(mesh->GetNumberOfCells(), 6u);
  const auto & apex = mesh->GetPoint(4);
  EXPECT_FLOAT_EQ(apex[0], 0.5f);
  EXPECT_FLOAT_EQ(apex[1], 0.5f);
  EXPECT_FLOAT_EQ(apex[2], 1.0f);
  ExpectApex(mesh);
}
} // namespace

TEST(MeshIO, ReadsOFF)
{
  TempDir dir;
  WriteFile(dir / "pyramid.off", OFFText());
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.off", &report);
  EXPECT_EQ(report.format, "OFF");
  ExpectPyramidCounts(report, mesh);
}

TEST(MeshIO, ReadsUpperCaseExtension)
{
  TempDir dir;
  WriteFile(dir / "PYRAMID.OFF", OFFText());
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "PYRAMID.OFF", &report);
  ExpectPyramidCounts(report, mesh);
}

TEST(MeshIO, ReadsASCIIPLY)
{
  TempDir            dir;
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\ncomment test\nelement vertex " << Points.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << Faces.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto & p : Points)
  {
    s << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  for (const auto & f : Faces)
  {
    s << f.size();
    for (int id : f)
    {
      s << " " << id;
    }
    s << "\n";
  }
  WriteFile(dir / "pyramid.ply", s.str());
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.ply", &report);
  EXPECT_EQ(report.format, "PLY");
  ExpectPyramidCounts(report, mesh);
}

TEST(MeshIO, ReadsBinaryPLY)
{
  TempDir dir;
  auto    writer = vtkSmartPointer<vtkPLYWriter>::New();
  writer->SetInputData(MakePolyData(Faces));
  writer->SetFileTypeToBinary();
  writer->SetFileName((dir / "pyramid.ply").c_str());
  ASSERT_EQ(writer->Write(), 1);
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.ply", &report);
  ExpectPyramidCounts(report, mesh);
}

TEST(MeshIO, ReadsASCIISTL)
{
  TempDir dir;
  auto    writer = vtkSmartPointer<vtkSTLWriter>::New();
  writer->SetInputData(MakePolyData({ TriangleFaces.begin(), TriangleFaces.end() - 1 }));
  writer->SetFileTypeToASCII();
  writer->SetFileName((dir / "pyramid.stl").c_str());
  ASSERT_EQ(writer->Write(), 1);
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.stl", &report);
  EXPECT_EQ(report.format, "STL (ASCII)");
  EXPECT_EQ(report.numberOfTriangles, 6u);
  EXPECT_EQ(report.numberOfPoints, 5u); // STL repeats corners; VTK merges them
  ExpectApex(mesh);
}

TEST(MeshIO, ReadsBinarySTL)
{
  TempDir dir;
  WriteFile(dir / "pyramid.stl", BinarySTL("binary STL written by a test", TriangleFaces));
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.stl", &report);
  EXPECT_EQ(report.format, "STL (binary)");
  EXPECT_EQ(report.numberOfInputFaces, 7u);
  EXPECT_EQ(report.numberOfTriangles, 6u);
  EXPECT_EQ(report.numberOfDegenerateFaces, 1u);
  EXPECT_EQ(report.numberOfPoints, 5u);
  ExpectApex(mesh);
}

// Regression: binary STL whose 80-byte header starts with "solid" (written so
// by several CAD tools) must not be parsed as ASCII STL.
TEST(MeshIO, ReadsBinarySTLWithSolidHeader)
{
  TempDir dir;
  WriteFile(dir / "solid.stl", BinarySTL("solid pyramid exported by CAD", TriangleFaces));
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "solid.stl", &report);
  EXPECT_EQ(report.format, "STL (binary)");
  EXPECT_EQ(report.numberOfTriangles, 6u);
  ExpectApex(mesh);
}

TEST(MeshIO, ReadsVTKWrittenBinarySTL)
{
  TempDir dir;
  auto    writer = vtkSmartPointer<vtkSTLWriter>::New();
  writer->SetInputData(MakePolyData({ TriangleFaces.begin(), TriangleFaces.end() - 1 }));
  writer->SetFileTypeToBinary();
  writer->SetFileName((dir / "pyramid.stl").c_str());
  ASSERT_EQ(writer->Write(), 1);
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.stl", &report);
  EXPECT_EQ(report.format, "STL (binary)");
  EXPECT_EQ(report.numberOfTriangles, 6u);
  EXPECT_EQ(report.numberOfPoints, 5u);
  ExpectApex(mesh);
}

TEST(MeshIO, ReadsOBJ)
{
  TempDir            dir;
  std::ostringstream s;
  s << "# pyramid\no pyramid\n";
  for (const auto & p : Points)
  {
    s << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  for (const auto & f : Faces)
  {
    s << "f";
    for (int id : f)
    {
      s << " " << id + 1;
    }
    s << "\n";
  }
  WriteFile(dir / "pyramid.obj", s.str());
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.obj", &report);
  EXPECT_EQ(report.format, "OBJ");
  ExpectPyramidCounts(report, mesh);
}

TEST(MeshIO, ReadsLegacyVTK)
{
  TempDir dir;
  auto    writer = vtkSmartPointer<vtkPolyDataWriter>::New();
  writer->SetInputData(MakePolyData(Faces));
  writer->SetFileName((dir / "pyramid.vtk").c_str());
  ASSERT_EQ(writer->Write(), 1);
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.vtk", &report);
  EXPECT_EQ(report.format, "VTK legacy");
  ExpectPyramidCounts(report, mesh);
}

TEST(MeshIO, ReadsVTP)
{
  TempDir dir;
  auto    writer = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
  writer->SetInputData(MakePolyData(Faces));
  writer->SetFileName((dir / "pyramid.vtp").c_str());
  ASSERT_EQ(writer->Write(), 1);
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.vtp", &report);
  EXPECT_EQ(report.format, "VTP");
  ExpectPyramidCounts(report, mesh);
}

// --- bad input ------------------------------------------------------------

TEST(MeshIO, MissingFile)
{
  TempDir dir;
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "nothere.off"); }, { "nothere.off", "not found" });
}

TEST(MeshIO, EmptyFile)
{
  TempDir dir;
  for (const char * name : { "empty.off", "empty.ply", "empty.stl", "empty.obj", "empty.vtk", "empty.vtp" })
  {
    WriteFile(dir / name, "");
    ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / name); }, { name, "empty" });
  }
}

TEST(MeshIO, UnsupportedExtension)
{
  TempDir dir;
  WriteFile(dir / "mesh.xyz3", "1 2 3\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "mesh.xyz3"); }, { "mesh.xyz3", "unsupported" });
}

TEST(MeshIO, OFFWrongMagic)
{
  TempDir dir;
  WriteFile(dir / "bad.off", "PLY\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "bad.off"); }, { "bad.off", "not an OFF file" });
}

TEST(MeshIO, OFFTruncated)
{
  TempDir dir;
  WriteFile(dir / "short.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "short.off"); }, { "short.off", "truncated", "2 faces" });
  WriteFile(dir / "short2.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "short2.off"); }, { "short2.off", "truncated", "4 vertices" });
  // Counts and a face size near the largest integer: a clear error, no
  // overflow (the sanitizer build checks) and no huge allocation.
  WriteFile(dir / "huge.off", "OFF\n9223372036854775807 9223372036854775807 0\n0 0 0\n1 0 0\n0 1 0\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "huge.off"); },
                   { "huge.off", "truncated", "9223372036854775807 vertices" });
  WriteFile(dir / "bigface.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n9223372036854775807 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "bigface.off"); },
                   { "bigface.off", "line 6", "face 0 announces 9223372036854775807 vertices but lists 3" });
  // Several parse chunks: the error reported is the first bad record, as a
  // serial reading would find it, whatever the threads.
  std::ostringstream many;
  const int          n = 30000;
  many << "OFF\n" << n << " 1 0\n";
  for (int i = 0; i < n; ++i)
  {
    many << (i == 12345 || i == 25000 ? "1 x 0" : "1 2 3") << "\n";
  }
  many << "3 0 1 2\n";
  WriteFile(dir / "many.off", many.str());
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "many.off"); },
                   { "many.off", "line 12348", "vertex 12345", "unparsable coordinate 'x'" });
}

// Number forms strtod takes and std::from_chars does not (a leading '+',
// hexadecimal) read the same; a token with trailing characters is an
// error, with the token in the message.
TEST(MeshIO, OFFNumberForms)
{
  TempDir dir;
  WriteFile(dir / "forms.off", "OFF\n3 1 0\n+0.5 -0 1e-1\n0x1p1 0 0\n 0\t1.25E0  0 \n3 0 1 2\n");
  const auto mesh = tubevote::ReadTriangleMesh(dir / "forms.off");
  ASSERT_EQ(mesh->GetNumberOfPoints(), 3u);
  EXPECT_FLOAT_EQ(mesh->GetPoint(0)[0], 0.5f);
  EXPECT_FLOAT_EQ(mesh->GetPoint(0)[2], 0.1f);
  EXPECT_FLOAT_EQ(mesh->GetPoint(1)[0], 2.0f);
  EXPECT_FLOAT_EQ(mesh->GetPoint(2)[1], 1.25f);
  WriteFile(dir / "junk.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1.5x 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "junk.off"); }, { "junk.off", "vertex 2", "'1.5x'" });
  WriteFile(dir / "id.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2a\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "id.off"); }, { "id.off", "face 0", "'2a'" });
}

TEST(MeshIO, OFFUnparsableCounts)
{
  TempDir dir;
  WriteFile(dir / "counts.off", "OFF\nfour two zero\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "counts.off"); }, { "counts.off", "numVertices" });
}

TEST(MeshIO, OFFNaNCoordinate)
{
  TempDir dir;
  WriteFile(dir / "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "nan.off"); }, { "nan.off", "vertex 1", "non-finite" });
  WriteFile(dir / "inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "inf.off"); }, { "inf.off", "vertex 2", "non-finite" });
}

TEST(MeshIO, OFFFaceIndexOutOfRange)
{
  TempDir dir;
  WriteFile(dir / "index.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 99\n");
  const std::string message = ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "index.off"); }, {});
  EXPECT_NE(message.find("index.off: face 1 references vertex 99 but the mesh has 4 vertices"), std::string::npos)
    << message;
}

TEST(MeshIO, OFFNoFaces)
{
  TempDir dir;
  WriteFile(dir / "nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "nofaces.off"); }, { "nofaces.off", "no faces" });
}

TEST(MeshIO, AllFacesDegenerate)
{
  TempDir dir;
  WriteFile(dir / "flat.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n3 0 0 1\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "flat.off"); }, { "flat.off", "all 2 faces are degenerate" });
}

TEST(MeshIO, PLYWrongMagic)
{
  TempDir dir;
  WriteFile(dir / "bad.ply", "plx\nformat ascii 1.0\nend_header\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "bad.ply"); }, { "bad.ply", "not a PLY file" });
}

TEST(MeshIO, PLYFaceIndexOutOfRange)
{
  TempDir dir;
  WriteFile(dir / "index.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "index.ply"); },
                   { "index.ply", "face 0 references vertex 7 but the mesh has 3 vertices" });
}

TEST(MeshIO, PLYTruncatedBinary)
{
  TempDir dir;
  auto    writer = vtkSmartPointer<vtkPLYWriter>::New();
  writer->SetInputData(MakePolyData(Faces));
  writer->SetFileTypeToBinary();
  writer->SetFileName((dir / "full.ply").c_str());
  ASSERT_EQ(writer->Write(), 1);
  std::ifstream in(dir / "full.ply", std::ios::binary);
  std::string   bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  WriteFile(dir / "cut.ply", bytes.substr(0, bytes.size() - 30));
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "cut.ply"); }, { "cut.ply" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(MeshIO, PLYNaN)
{
  TempDir dir;
  WriteFile(dir / "nan.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "nan.ply"); }, { "nan.ply" });
}

TEST(MeshIO, STLTruncatedBinary)
{
  TempDir     dir;
  std::string bytes = BinarySTL("binary", TriangleFaces);
  WriteFile(dir / "cut.stl", bytes.substr(0, bytes.size() - 10));
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "cut.stl"); }, { "cut.stl", "truncated", "7 triangles" });
  // The same with a "solid" header: still recognised as a truncated binary file.
  bytes = BinarySTL("solid looks ascii", TriangleFaces);
  WriteFile(dir / "cutsolid.stl", bytes.substr(0, bytes.size() - 10));
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "cutsolid.stl"); }, { "cutsolid.stl" });
}

TEST(MeshIO, STLNaN)
{
  TempDir     dir;
  std::string bytes = BinarySTL("binary", TriangleFaces);
  const float nan = std::nanf("");
  std::memcpy(&bytes[84 + 12], &nan, 4);
  WriteFile(dir / "nan.stl", bytes);
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "nan.stl"); }, { "nan.stl", "non-finite" });
}

TEST(MeshIO, STLTooShort)
{
  TempDir dir;
  WriteFile(dir / "tiny.stl", "abc");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "tiny.stl"); }, { "tiny.stl", "not an STL" });
}

TEST(MeshIO, STLNoFaces)
{
  TempDir dir;
  WriteFile(dir / "zero.stl", BinarySTL("binary", {}));
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "zero.stl"); }, { "zero.stl", "no faces" });
}

TEST(MeshIO, OBJOutOfRangeAndNoFaces)
{
  TempDir dir;
  WriteFile(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "points.obj"); }, { "points.obj", "no faces" });
  WriteFile(dir / "index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "index.obj"); },
                   { "index.obj", "face 0 references vertex 9 (counting from 1) but the mesh has 3 vertices" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(MeshIO, CorruptVTPIsSilent)
{
  TempDir dir;
  WriteFile(dir / "bad.vtp", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"3\"");
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "bad.vtp"); }, { "bad.vtp" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(MeshIO, VTKWrongMagicAndNotPolyData)
{
  TempDir dir;
  WriteFile(dir / "junk.vtk", "hello world\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "junk.vtk"); }, { "junk.vtk", "legacy VTK" });
  WriteFile(dir / "grid.vtk",
            "# vtk DataFile Version 3.0\ngrid\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nSPACING 1 1 1\n"
            "ORIGIN 0 0 0\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "grid.vtk"); }, { "grid.vtk", "POLYDATA" });
}

TEST(MeshIO, BuildTriangleMeshFanTriangulates)
{
  // A regular hexagon: one face, 4 fan triangles.
  std::vector<double> points;
  for (int k = 0; k < 6; ++k)
  {
    points.push_back(std::cos(k * M_PI / 3));
    points.push_back(std::sin(k * M_PI / 3));
    points.push_back(0.0);
  }
  tubevote::MeshReadReport report;
  auto mesh = tubevote::BuildTriangleMesh(points, { { 0, 1, 2, 3, 4, 5 } }, "hexagon", &report);
  EXPECT_EQ(mesh->GetNumberOfCells(), 4u);
  EXPECT_EQ(report.numberOfNonTriangleFacesTriangulated, 1u);
  EXPECT_EQ(report.numberOfDegenerateFaces, 0u);
}

// Robustness: every good file cut at several lengths, or with bytes
// overwritten, must either read or throw InputError; never crash, hang or
// print on stderr.
TEST(MeshIO, DamagedFilesNeverCrash)
{
  TempDir dir;
  WriteFile(dir / "good.off", OFFText());
  WriteFile(dir / "good.stl", BinarySTL("solid but binary", TriangleFaces));
  std::ostringstream obj;
  for (const auto & p : Points)
  {
    obj << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
  }
  obj << "f 1 4 3 2\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
  WriteFile(dir / "good.obj", obj.str());
  {
    auto ply = vtkSmartPointer<vtkPLYWriter>::New();
    ply->SetInputData(MakePolyData(Faces));
    ply->SetFileTypeToBinary();
    ply->SetFileName((dir / "good.ply").c_str());
    ply->Write();
    auto stl = vtkSmartPointer<vtkSTLWriter>::New();
    stl->SetInputData(MakePolyData({ TriangleFaces.begin(), TriangleFaces.end() - 1 }));
    stl->SetFileTypeToASCII();
    stl->SetFileName((dir / "ascii.stl").c_str());
    stl->Write();
    auto vtk = vtkSmartPointer<vtkPolyDataWriter>::New();
    vtk->SetInputData(MakePolyData(Faces));
    vtk->SetFileName((dir / "good.vtk").c_str());
    vtk->Write();
    vtk->SetFileTypeToBinary();
    vtk->SetFileName((dir / "binary.vtk").c_str());
    vtk->Write();
    auto vtp = vtkSmartPointer<vtkXMLPolyDataWriter>::New();
    vtp->SetInputData(MakePolyData(Faces));
    vtp->SetFileName((dir / "good.vtp").c_str());
    vtp->Write();
    vtp->SetDataModeToAscii();
    vtp->SetFileName((dir / "ascii.vtp").c_str());
    vtp->Write();
  }
  for (const std::string name :
       { "good.off", "good.stl", "ascii.stl", "good.obj", "good.ply", "good.vtk", "binary.vtk", "good.vtp", "ascii.vtp" })
  {
    std::ifstream     in(dir / name, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 20u) << name;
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
      for (std::size_t k = at; k < std::min(at + 8, damaged.size()); ++k)
      {
        damaged[k] = static_cast<char>(0xFF);
      }
      variants.push_back(damaged);
    }
    for (std::size_t v = 0; v < variants.size(); ++v)
    {
      const std::string path = dir / ("damaged" + std::to_string(v) + ext);
      WriteFile(path, variants[v]);
      ::testing::internal::CaptureStderr();
      try
      {
        tubevote::MeshReadReport report;
        tubevote::ReadTriangleMesh(path, &report);
        EXPECT_GT(report.numberOfTriangles, 0u);
      }
      catch (const tubevote::InputError & e)
      {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
        if (std::getenv("TUBEVOTE_PRINT_ERRORS") != nullptr)
        {
          std::cout << "  InputError: " << e.what() << std::endl;
        }
      }
      EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << name << " variant " << v;
    }
  }
}

// --- regressions found by fuzzing (Testing/Fuzz/tvFuzzMeshReader) ----------

// timeout-50071d84: VTK 9.1's vtkSTLReader looped for more than 27 s on this
// malformed ASCII STL ("facet" glued to other letters, a broken vertex line).
// ASCII STL is now parsed by TubeVote, in time linear in the file size.
TEST(MeshIO, RegressionFuzzAsciiSTLHang)
{
  static const char bytes[] = "solid t\n"
                              "facetQQQQQQQQQQQQQQQQQQ normal 0 0 1\n"
                              "outer loop\n"
                              "vertex 0QQQQQQQQQ norm 0 0\n"
                              "ver\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c"
                              "\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9c"
                              "\x9c\x9c\x9c\x9c\x9c\x9c\x9c\x9ctexsolid t\n";
  TempDir    dir;
  WriteFile(dir / "hang.stl", std::string(bytes, sizeof(bytes) - 1));
  const auto start = std::chrono::steady_clock::now();
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "hang.stl"); },
                   { "hang.stl", "line 2", "expected 'facet' or 'endsolid'", "facetQQQ" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);

  // Each later error of that file, once the earlier one is repaired.
  WriteFile(dir / "vertex.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0QQQQ norm 0 0\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "vertex.stl"); },
                   { "vertex.stl", "line 4", "expected a number", "0QQQQ" });
  WriteFile(dir / "word.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nver\x9ctexsolid t\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "word.stl"); },
                   { "word.stl", "line 5", "expected 'vertex' or 'endloop'" });
}

// The hand-written ASCII STL parser: accepted variants and one-line errors.
TEST(MeshIO, ASCIISTLParser)
{
  TempDir           dir;
  const std::string facet1 = " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
                             "  endloop\n endfacet\n";
  const std::string facet2 = " FACET NORMAL nan nan nan\n  OUTER LOOP\n   VERTEX 1 0 0\n   VERTEX 1 1 0\n"
                             "   VERTEX 0 1 0\n  ENDLOOP\n ENDFACET\n";
  // Upper-case keywords, a nan normal (ignored), two solids, CRLF, trailing NULs.
  WriteFile(dir / "two.stl", "solid first part\r\n" + facet1 + "endsolid first part\r\nSOLID\n" + facet2 +
                               "ENDSOLID\n" + std::string(3, '\0'));
  tubevote::MeshReadReport report;
  tubevote::ReadTriangleMesh(dir / "two.stl", &report);
  EXPECT_EQ(report.format, "STL (ASCII)");
  EXPECT_EQ(report.numberOfTriangles, 2u);
  EXPECT_EQ(report.numberOfPoints, 4u); // shared corners merged

  WriteFile(dir / "noend.stl", "solid a\n" + facet1);
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "noend.stl"); },
                   { "noend.stl", "expected 'facet' or 'endsolid', found the end of the file" });
  WriteFile(dir / "cut.stl", "solid a\n" + facet1.substr(0, 60));
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "cut.stl"); }, { "cut.stl", "ASCII STL line" });
  WriteFile(dir / "nan.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\n"
                             "endloop\nendfacet\nendsolid a\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "nan.stl"); }, { "nan.stl", "line 5", "non-finite" });
  WriteFile(dir / "big.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1e300 0 0\nvertex 0 1 0\n"
                             "endloop\nendfacet\nendsolid a\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "big.stl"); }, { "big.stl", "line 5", "float range" });
  WriteFile(dir / "twovertices.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
                             "endfacet\nendsolid a\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "twovertices.stl"); }, { "twovertices.stl", "2 vertices, expected 3" });
  WriteFile(dir / "empty.stl", "solid a\nfacet normal 0 0 1\nouter loop\nendloop\nendfacet\nendsolid a\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "empty.stl"); }, { "empty.stl", "0 vertices" });
  WriteFile(dir / "junk.stl", "solid a\n" + facet1 + "endsolid a\nsomething else\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "junk.stl"); },
                   { "junk.stl", "line 10", "expected 'solid'", "something" });
}

// crash-e43fbc35: a binary PLY whose face list is named "vertex_i&ndices".
// vtkPLYReader never set the face's vertex pointer and freed stack garbage
// (AddressSanitizer: bad-free). The header check now requires the list.
TEST(MeshIO, RegressionFuzzPLYFaceWithoutVertexIndices)
{
  static const char bytes[] = "ply\n"
                              "format binary_little_endian 1.0\n"
                              "element vertex 3\n"
                              "property float x\n"
                              "property float y\n"
                              "property float z\n"
                              "element face 1\n"
                              "property list uchar int vertex_i&ndices\n"
                              "end_header\n"
                              "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80?\x00\x00\x00\x00\x00\x00"
                              "\x00\x00\x00\x00\x00\x00\x00\x00\x80?\x00\x00\x00\x00\x03\x00\x00\x00\x00\x01\x00\x00"
                              "\x00\x02\x00\x00\x00";
  TempDir dir;
  WriteFile(dir / "noindices.ply", std::string(bytes, sizeof(bytes) - 1));
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "noindices.ply"); },
                   { "noindices.ply", "face element has no 'vertex_indices' property" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// The other PLY layouts vtkPLYReader cannot read safely (see CheckPLYLayout).
TEST(MeshIO, PLYLayoutChecks)
{
  TempDir     dir;
  const auto  vertexHeader = [](const std::string & properties) {
    return "ply\nformat ascii 1.0\nelement vertex 3\n" + properties;
  };
  const char * xyz = "property float x\nproperty float y\nproperty float z\n";
  const char * face = "element face 1\nproperty list uchar int vertex_indices\n";
  const char * body = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  struct Case
  {
    std::string Name;
    std::string Text;
    std::string Message;
  };
  const std::vector<Case> cases = {
    { "noy.ply", vertexHeader("property float x\nproperty float z\n") + face + body, "no 'y' property" },
    { "novertex.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n3 0 1 2\n",
      "no 'vertex' element" },
    { "listx.ply",
      vertexHeader("property list uchar float x\nproperty float y\nproperty float z\n") + face +
        "end_header\n1 0 0 0\n1 1 0 0\n1 0 1 0\n3 0 1 2\n",
      "vertex property 'x' is a list" },
    { "scalarindices.ply", vertexHeader(xyz) + "element face 1\nproperty int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n2\n",
      "'vertex_indices' is not a list" },
    { "floatindices.ply", vertexHeader(xyz) + "element face 1\nproperty list uchar float vertex_indices\n" + body,
      "floating-point type" },
    { "twovertex.ply", vertexHeader(xyz) + "element vertex 3\n" + xyz + face + body, "element 'vertex' twice" },
    { "twox.ply", vertexHeader(std::string(xyz) + "property float x\n") + face + body, "property 'x' twice" },
    { "partialnormals.ply", vertexHeader(std::string(xyz) + "property float nx\nproperty float ny\n") + face +
                              "end_header\n0 0 0 0 0\n1 0 0 0 0\n0 1 0 0 0\n3 0 1 2\n",
      "nx, ny but not all of nx, ny, nz" },
    { "texcoord.ply", vertexHeader(xyz) + face + "property list uchar float texcoord\n" +
                        "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 4 0 0 1 0\n",
      "4 texcoord values" },
  };
  for (const auto & c : cases)
  {
    WriteFile(dir / c.Name, c.Text);
    ::testing::internal::CaptureStderr();
    ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / c.Name); }, { c.Name, c.Message });
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << c.Name;
  }
  // A face of more than 255 vertices (VTK keeps an 8-bit count).
  std::ostringstream big;
  big << "ply\nformat ascii 1.0\nelement vertex 300\n" << xyz
      << "element face 1\nproperty list ushort int vertex_indices\nend_header\n";
  for (int k = 0; k < 300; ++k)
  {
    big << std::cos(k * 2 * M_PI / 300) << " " << std::sin(k * 2 * M_PI / 300) << " 0\n";
  }
  big << 300;
  for (int k = 0; k < 300; ++k)
  {
    big << " " << k;
  }
  big << "\n";
  WriteFile(dir / "bigface.ply", big.str());
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "bigface.ply"); }, { "bigface.ply", "300 vertices", "255" });
  // Still accepted: vertex_index instead of vertex_indices, and texcoord with 2 values per vertex.
  WriteFile(dir / "vertexindex.ply", vertexHeader(xyz) + "element face 1\nproperty list uchar int vertex_index\n" + body);
  EXPECT_EQ(tubevote::ReadTriangleMesh(dir / "vertexindex.ply")->GetNumberOfCells(), 1u);
  WriteFile(dir / "texcoordok.ply", vertexHeader(xyz) + face + "property list uchar float texcoord\n" +
                                      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 6 0 0 1 0 0 1\n");
  EXPECT_EQ(tubevote::ReadTriangleMesh(dir / "texcoordok.ply")->GetNumberOfCells(), 1u);
}

// crash-17a39c2b / crash-a72fa1fb: legacy VTK 3.0 files whose POLYGONS
// section does not parse ("POLYGONS\xe11 4", or an id replaced by stray
// bytes). vtkPolyDataReader closed the file on the error and read on from
// the closed stream (segfault in vtkDataReader::ReadString). Legacy VTK is
// now parsed by TubeVote.
TEST(MeshIO, RegressionFuzzLegacyVTKBadCells)
{
  const std::string head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n";
  TempDir           dir;
  WriteFile(dir / "keyword.vtk", head + "POLYGONS\xe1" "1 4\n3 \x1e" "0 1 2\n");
  WriteFile(dir / "stray.vtk", head + "POLYGONS 1 4\n3 0 1\x01\x07\n");
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "keyword.vtk"); }, { "keyword.vtk", "unknown keyword" });
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "stray.vtk"); },
                   { "stray.vtk", "line 7", "cannot parse '1?\?' as a number" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  // The same file, repaired, is read (version 3 cell lists).
  WriteFile(dir / "good.vtk", head + "POLYGONS 1 4\n3 0 1 2\n");
  EXPECT_EQ(tubevote::ReadTriangleMesh(dir / "good.vtk")->GetNumberOfCells(), 1u);
  WriteFile(dir / "size.vtk", head + "POLYGONS 1 5\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "size.vtk"); }, { "size.vtk", "announces 5" });
}

TEST(MeshIO, ReadsBinaryLegacyVTK)
{
  TempDir dir;
  auto    writer = vtkSmartPointer<vtkPolyDataWriter>::New();
  writer->SetInputData(MakePolyData(Faces));
  writer->SetFileTypeToBinary();
  writer->SetFileName((dir / "pyramid.vtk").c_str());
  ASSERT_EQ(writer->Write(), 1);
  tubevote::MeshReadReport report;
  auto                     mesh = tubevote::ReadTriangleMesh(dir / "pyramid.vtk", &report);
  EXPECT_EQ(report.format, "VTK legacy");
  ExpectPyramidCounts(report, mesh);
  // Triangle strips, and a version 4.2 binary file with FIELD data.
  std::string bytes = "# vtk DataFile Version 4.2\nstrip\nBINARY\nDATASET POLYDATA\nFIELD FieldData 1\nTime 1 1 double\n";
  const unsigned char time[8] = { 0x3f, 0xf0, 0, 0, 0, 0, 0, 0 };
  bytes.append(reinterpret_cast<const char *>(time), 8);
  bytes += "\nPOINTS 4 float\n";
  for (const float v : { 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 1.f, 1.f, 0.f })
  {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    for (int b = 3; b >= 0; --b)
      bytes.push_back(static_cast<char>((u >> (8 * b)) & 0xFF));
  }
  bytes += "\nTRIANGLE_STRIPS 1 5\n";
  for (const std::uint32_t v : { 4u, 0u, 1u, 2u, 3u })
  {
    for (int b = 3; b >= 0; --b)
      bytes.push_back(static_cast<char>((v >> (8 * b)) & 0xFF));
  }
  bytes += "\nCELL_DATA 1\nSCALARS s float\nLOOKUP_TABLE default\n";
  WriteFile(dir / "strip.vtk", bytes);
  EXPECT_EQ(tubevote::ReadTriangleMesh(dir / "strip.vtk")->GetNumberOfCells(), 2u);
}

// Found by fuzzing the fixed reader: a NUL byte inside an ASCII PLY vertex
// line. vtkPLY reads lines with fgets, so the NUL ends the line, the vertex
// has one word instead of three and vtkPLY calls strtod on a null word
// (segfault). The body check now splits lines the way vtkPLY does.
TEST(MeshIO, RegressionFuzzPLYAsciiNulByte)
{
  static const char bytes[] = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 \x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
                              "0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n";
  TempDir dir;
  WriteFile(dir / "nul.ply", std::string(bytes, sizeof(bytes) - 1));
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "nul.ply"); }, { "nul.ply", "NUL byte in vertex 0 of 4" });
  // The same family: separators vtkPLY does not know, a blank line, a
  // control byte in the header.
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  WriteFile(dir / "vtab.ply", head + "0\v0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "vtab.ply"); }, { "vtab.ply", "missing values in vertex 0" });
  WriteFile(dir / "blank.ply", head + "0 0 0\n\n1 0 0\n0 1 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "blank.ply"); }, { "blank.ply", "blank line" });
  // vtkPLY rewrites "vertex_index" inside any line it reads, data included.
  WriteFile(dir / "word.ply", head + "0 0 0\n1 0 0\n0 vertex_index1 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "word.ply"); }, { "word.ply", "'vertex_index' in vertex 2" });
  WriteFile(dir / "header.ply", "ply\nformat ascii 1.0\nelement\vvertex 3\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "header.ply"); }, { "header.ply", "line 3", "control character" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  // Tabs and CRLF line ends are fine.
  WriteFile(dir / "crlf.ply", "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
                              "property float z\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\n"
                              "end_header\r\n0\t0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n");
  EXPECT_EQ(tubevote::ReadTriangleMesh(dir / "crlf.ply")->GetNumberOfCells(), 1u);
}

TEST(MeshIO, CoordinateBeyondFloat)
{
  TempDir dir;
  WriteFile(dir / "big.off", "OFF\n3 1 0\n0 0 0\n1e300 0 0\n0 1 0\n3 0 1 2\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "big.off"); },
                   { "big.off", "vertex 1 has a coordinate out of the float range" });
}

// Found by fuzzing: vtkOBJReader (VTK 9.1) segfaults on this damaged OBJ
// (short "v" lines, stray bytes in face lines, an empty "4/" reference).
// OBJ is now parsed by TubeVote.
TEST(MeshIO, RegressionFuzzOBJCrash)
{
  static const char bytes[] = "v 0 0 1v\xe0 0\nv 1 0 0\nv 0 1 0\nv 1\nf 1 4 2\nf 1  1 2 4/ 2\n"
                              "f 1  1 2 4\xfe\xff\xff\xfe\xfb" "0 1\n";
  TempDir dir;
  WriteFile(dir / "bad.obj", std::string(bytes, sizeof(bytes) - 1));
  ::testing::internal::CaptureStderr();
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "bad.obj"); },
                   { "bad.obj", "OBJ line 1", "cannot parse '1v" });
  WriteFile(dir / "short.obj", "v 0 0 1\nv 1 0 0\nv 0 1 0\nv 1\nf 1 2 3\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "short.obj"); },
                   { "short.obj", "OBJ line 4", "needs 3 coordinates" });
  WriteFile(dir / "ref.obj", "v 0 0 1\nv 1 0 0\nv 0 1 0\nf 1 2 /3\n");
  ExpectInputError([&] { tubevote::ReadTriangleMesh(dir / "ref.obj"); }, { "ref.obj", "bad vertex reference '/3'" });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  // Accepted: i/j/k and i//k references, negative (relative) ids, other
  // statements ignored.
  WriteFile(dir / "forms.obj", "mtllib a.mtl\no x\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0 0.5 0.5 0.5\nvn 0 0 1\n"
                               "vt 0 0\nusemtl m\ns off\nf 1/1/1 2//1 3\nf -3 -1 -2\n");
  tubevote::MeshReadReport report;
  tubevote::ReadTriangleMesh(dir / "forms.obj", &report);
  EXPECT_EQ(report.format, "OBJ");
  EXPECT_EQ(report.numberOfTriangles, 2u);
}
