/*=========================================================================
 *  TubeVote: centerline detection by confidence vote in accumulation map.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
// Tests of tubevote::WriteThicknessVTP (mesh and point-cloud variants), by
// reading the files back with vtkXMLPolyDataReader.

#include "tvIOTestUtilities.h"
#include "tvThicknessIO.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>

using tubevote::testing::TempDir;

namespace
{
vtkSmartPointer<vtkPolyData>
ReadVTP(const std::string & path)
{
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  return reader->GetOutput();
}
} // namespace

TEST(ThicknessIO, MeshCellData)
{
  TempDir dir;
  // Two triangles of a unit square.
  const std::vector<double> points = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 };
  auto mesh = tubevote::BuildTriangleMesh(points, { { 0, 1, 2 }, { 0, 2, 3 } }, "square");
  const std::vector<float> thickness = { 1.25f, std::nanf("") };
  tubevote::WriteThicknessVTP(*mesh, thickness, dir / "thickness.vtp");
  auto poly = ReadVTP(dir / "thickness.vtp");
  ASSERT_EQ(poly->GetNumberOfPoints(), 4);
  ASSERT_EQ(poly->GetNumberOfPolys(), 2);
  vtkDataArray * t = poly->GetCellData()->GetArray("Thickness");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->GetTuple1(0), 1.25);
  EXPECT_TRUE(std::isnan(t->GetTuple1(1)));
  auto ids = vtkSmartPointer<vtkIdList>::New();
  poly->GetCellPoints(1, ids);
  EXPECT_EQ(ids->GetId(0), 0);
  EXPECT_EQ(ids->GetId(1), 2);
  EXPECT_EQ(ids->GetId(2), 3);
  double p[3];
  poly->GetPoint(2, p);
  EXPECT_EQ(p[0], 1.0);
  EXPECT_EQ(p[1], 1.0);
  EXPECT_THROW(tubevote::WriteThicknessVTP(*mesh, { 1.0f }, dir / "bad.vtp"), std::invalid_argument);
}

TEST(ThicknessIO, PointCloudPointData)
{
  TempDir dir;
  auto    cloud = itk::OrientedPointSet3::New();
  for (unsigned int i = 0; i < 5; ++i)
  {
    itk::OrientedPointSet3::PointType p;
    p[0] = static_cast<float>(i);
    p[1] = 0.5f * i;
    p[2] = -1.0f;
    cloud->SetPoint(i, p);
    itk::OrientedPointSet3::PixelType n;
    n[0] = 0.0f;
    n[1] = 0.0f;
    n[2] = 1.0f;
    cloud->SetPointData(i, n);
  }
  const std::vector<float> thickness = { 0.5f, 1.0f, 1.5f, 2.0f, 2.5f };
  tubevote::WriteThicknessVTP(*cloud, thickness, dir / "points.vtp");
  auto poly = ReadVTP(dir / "points.vtp");
  ASSERT_EQ(poly->GetNumberOfPoints(), 5);
  EXPECT_EQ(poly->GetNumberOfVerts(), 5);
  vtkDataArray * t = poly->GetPointData()->GetArray("Thickness");
  ASSERT_NE(t, nullptr);
  for (vtkIdType i = 0; i < 5; ++i)
  {
    EXPECT_EQ(t->GetTuple1(i), thickness[i]);
  }
  ASSERT_NE(poly->GetPointData()->GetNormals(), nullptr);
  EXPECT_EQ(poly->GetPointData()->GetNormals()->GetComponent(3, 2), 1.0);
  double p[3];
  poly->GetPoint(3, p);
  EXPECT_EQ(p[1], 1.5);
}
