/*=========================================================================
 *  MakeDisplaySurface (tvDisplaySurface.h): the report's surface stays under
 *  its triangle budget and keeps the shape.
 *=========================================================================*/
#include "tvDisplaySurface.h"

#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSphereSource.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace
{
/** Largest distance of a vertex to the sphere of radius r at the origin. */
double
MaximumSphereError(const tubevote::DisplaySurface & s, double r)
{
  double worst = 0.0;
  for (std::size_t i = 0; i + 2 < s.positions.size(); i += 3)
  {
    const double d = std::sqrt(s.positions[i] * s.positions[i] + s.positions[i + 1] * s.positions[i + 1] +
                               s.positions[i + 2] * s.positions[i + 2]);
    worst = std::max(worst, std::abs(d - r));
  }
  return worst;
}
} // namespace

TEST(DisplaySurface, DecimatesAboveTheBudgetAndKeepsTheShape)
{
  vtkNew<vtkSphereSource> sphere; // 10 mm radius, 2 x 300 x 298 = 178,800 triangles
  sphere->SetRadius(10.0);
  sphere->SetThetaResolution(300);
  sphere->SetPhiResolution(300);
  sphere->Update();
  const auto input = static_cast<std::size_t>(sphere->GetOutput()->GetNumberOfPolys());
  ASSERT_GT(input, 100000u);
  for (const std::size_t budget : { 40000u, 5000u })
  {
    const auto s = tubevote::MakeDisplaySurface(sphere->GetOutput(), budget);
    EXPECT_EQ(s.inputCells, input);
    const std::size_t triangles = s.triangles.size() / 3;
    EXPECT_LE(triangles, budget);
    EXPECT_GE(triangles, budget / 3) << "decimated far below the budget";
    // Every vertex id is a vertex; the vertices stay on the sphere (within
    // a bin, about sqrt(2 A / budget)).
    for (const auto id : s.triangles)
      ASSERT_LT(id, s.positions.size() / 3);
    const double bin = std::sqrt(2.0 * 4.0 * M_PI * 100.0 / static_cast<double>(budget));
    EXPECT_LT(MaximumSphereError(s, 10.0), bin) << budget;
  }
}

TEST(DisplaySurface, UnderTheBudgetKeepsEveryTriangle)
{
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(20);
  sphere->SetPhiResolution(20);
  sphere->Update();
  const auto s = tubevote::MakeDisplaySurface(sphere->GetOutput(), 40000);
  EXPECT_EQ(s.triangles.size() / 3, static_cast<std::size_t>(sphere->GetOutput()->GetNumberOfPolys()));
  EXPECT_EQ(s.positions.size() / 3, static_cast<std::size_t>(sphere->GetOutput()->GetNumberOfPoints()));
}

TEST(DisplaySurface, PointCloudKeepsEveryKthPointUpToTheBudget)
{
  vtkNew<vtkPoints> points;
  for (int i = 0; i < 10000; ++i)
    points->InsertNextPoint(i, 2 * i, 3 * i);
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(points);
  const auto s = tubevote::MakeDisplaySurface(cloud, 3000);
  EXPECT_TRUE(s.IsPoints());
  EXPECT_EQ(s.inputCells, 10000u);
  EXPECT_LE(s.positions.size() / 3, 3000u);
  EXPECT_GE(s.positions.size() / 3, 2500u);
  EXPECT_EQ(s.positions[3], 4.0f); // every 4th point: point 4 is (4, 8, 12)
}

TEST(DisplaySurface, RefusesNoSurfaceAndNoBudget)
{
  EXPECT_THROW(tubevote::MakeDisplaySurface(nullptr), std::invalid_argument);
  vtkNew<vtkPolyData> empty;
  EXPECT_THROW(tubevote::MakeDisplaySurface(empty, 0), std::invalid_argument);
  EXPECT_TRUE(tubevote::MakeDisplaySurface(empty).positions.empty());
}
