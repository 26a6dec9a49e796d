/*=========================================================================
 *  Tests of the pictures (tvRender.h): a Y-branch phantom and its axis are
 *  rendered to a PNG, read back with vtkPNGReader, and checked: not blank,
 *  background in the corners, and tube colours (saturated viridis, the
 *  right end of the map for the thick trunk) where the known axis points
 *  project with the camera the picture was made with.
 *
 *  Without a DISPLAY the render code starts its own Xvfb (tvHeadless.h);
 *  the tests skip only when no OpenGL context can be created at all.
 *=========================================================================*/
#include "itkImageRegionIteratorWithIndex.h"
#include "tvHeadless.h"
#include "tvInputError.h"
#include "tvRender.h"
#include "tvTriangleMesh.h"
#include "tvTubeTree.h"

#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <unistd.h>

namespace
{
namespace fs = std::filesystem;
using tubevote::testing::TubeTree;

#define TV_REQUIRE_OPENGL()                                                                                           \
  do                                                                                                                  \
  {                                                                                                                   \
    std::string why;                                                                                                  \
    if (!tubevote::EnsureOpenGL(&why))                                                                                \
    {                                                                                                                 \
      std::cout << "[  SKIPPED ] no OpenGL context: " << why << std::endl;                                          \
      GTEST_SKIP() << "no OpenGL context: " << why;                                                                   \
    }                                                                                                                 \
  } while (0)

/** The axis of a tree as a centerline graph, sampled every `step` mm,
 * branch ends that coincide merged into one vertex. */
itk::CenterlineGraph::Pointer
AxisGraph(const TubeTree & tree, double step)
{
  auto graph = itk::CenterlineGraph::New();
  std::vector<std::size_t> ends;
  auto                     vertexAt = [&](const tubevote::testing::AxisPoint & a, bool isEnd) {
    if (isEnd)
    {
      for (std::size_t id : ends)
      {
        if (graph->GetVertex(id).Position.EuclideanDistanceTo(a.Position) < 1e-6)
          return id;
      }
    }
    itk::CenterlineGraph::Vertex v;
    v.Position = a.Position;
    v.Radius = a.Radius;
    const auto id = graph->AddVertex(v);
    if (isEnd)
      ends.push_back(id);
    return id;
  };
  for (std::size_t b = 0; b < tree.GetNumberOfBranches(); ++b)
  {
    const double length = tree.GetBranchLength(b);
    const int    n = std::max(1, static_cast<int>(std::ceil(length / step)));
    std::size_t  previous = 0;
    for (int i = 0; i <= n; ++i)
    {
      const auto  a = tree.EvaluateBranch(b, length * i / n);
      std::size_t id = vertexAt(a, i == 0 || i == n);
      if (i > 0)
        graph->AddEdge(previous, id);
      previous = id;
    }
  }
  return graph;
}

struct Picture
{
  int                        width{ 0 };
  int                        height{ 0 };
  std::vector<unsigned char> rgb; // rows from the bottom, as vtkPNGReader

  std::array<double, 3>
  At(int x, int y) const
  {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
    return { rgb[i] / 255.0, rgb[i + 1] / 255.0, rgb[i + 2] / 255.0 };
  }
};

Picture
ReadPicture(const std::string & path)
{
  vtkNew<vtkPNGReader> reader;
  EXPECT_TRUE(reader->CanReadFile(path.c_str())) << path;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkImageData * image = reader->GetOutput();
  Picture        p;
  int            dims[3];
  image->GetDimensions(dims);
  p.width = dims[0];
  p.height = dims[1];
  const int components = image->GetNumberOfScalarComponents();
  EXPECT_GE(components, 3);
  const auto * data = static_cast<const unsigned char *>(image->GetScalarPointer());
  p.rgb.resize(3 * static_cast<std::size_t>(p.width) * p.height);
  for (std::size_t i = 0; i < static_cast<std::size_t>(p.width) * p.height; ++i)
    for (int c = 0; c < 3; ++c)
      p.rgb[3 * i + c] = data[components * i + c];
  return p;
}

double
Saturation(const std::array<double, 3> & c)
{
  const double hi = std::max({ c[0], c[1], c[2] }), lo = std::min({ c[0], c[1], c[2] });
  return hi > 0.0 ? (hi - lo) / hi : 0.0;
}

bool
IsBackground(const std::array<double, 3> & c, const std::array<double, 3> & bg)
{
  return std::abs(c[0] - bg[0]) < 3.0 / 255 && std::abs(c[1] - bg[1]) < 3.0 / 255 && std::abs(c[2] - bg[2]) < 3.0 / 255;
}

class RenderTest : public ::testing::Test
{
protected:
  void
  SetUp() override
  {
    const auto * info = ::testing::UnitTest::GetInstance()->current_test_info();
    m_Dir = fs::temp_directory_path() / ("tvrender-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(m_Dir);
    fs::create_directories(m_Dir);
    m_Tree = TubeTree::MakeYBranch(); // trunk r 2 along +z to the origin, daughters r 1.5 in the xz plane
    tubevote::testing::MeshOptions mesh;
    mesh.EdgeLength = 0.5;
    m_Surface = tubevote::MeshToPolyData(*tubevote::testing::ToITKMesh(tubevote::testing::MakeTubeMesh(m_Tree, mesh)));
    m_Centerline = tubevote::GraphToPolyData(*AxisGraph(m_Tree, 0.5));
  }
  void
  TearDown() override
  {
    std::error_code ec;
    fs::remove_all(m_Dir, ec);
  }
  std::string
  Path(const std::string & name) const
  {
    return (m_Dir / name).string();
  }

  /** Axis samples that project onto tube colours. */
  void
  CheckAxisColours(const tubevote::RenderedView & view, const Picture & picture, double * trunkG, double * trunkB,
                   double * daughterG, double * daughterB)
  {
    std::size_t tested = 0, tube = 0;
    double      sums[4] = { 0, 0, 0, 0 };
    std::size_t counts[2] = { 0, 0 };
    for (const auto & a : m_Tree.SampleAxis(1.0))
    {
      // Away from the junction ball, where the colours blend.
      if (a.Position.GetVectorFromOrigin().GetNorm() < 3.0)
        continue;
      const auto px = view.Project(a.Position[0], a.Position[1], a.Position[2]);
      const int  x = static_cast<int>(std::lround(px[0])), y = static_cast<int>(std::lround(px[1]));
      ASSERT_TRUE(x >= 1 && y >= 1 && x < picture.width - 1 && y < picture.height - 1)
        << "axis point (" << a.Position << ") projects outside the picture: " << px[0] << ", " << px[1];
      ++tested;
      // The most saturated pixel of the 3x3 neighbourhood.
      std::array<double, 3> best{ 0, 0, 0 };
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
        {
          const auto c = picture.At(x + dx, y + dy);
          if (Saturation(c) > Saturation(best))
            best = c;
        }
      if (Saturation(best) > 0.3 && !IsBackground(best, view.background))
      {
        ++tube;
        const int k = a.Branch == 0 ? 0 : 1; // branch 0: the trunk (largest radius)
        sums[2 * k] += best[1];
        sums[2 * k + 1] += best[2];
        ++counts[k];
      }
    }
    ASSERT_GT(tested, 30u);
    EXPECT_GE(static_cast<double>(tube), 0.95 * static_cast<double>(tested))
      << tube << " of " << tested << " projected axis points are on tube colours";
    ASSERT_GT(counts[0], 0u);
    ASSERT_GT(counts[1], 0u);
    *trunkG = sums[0] / counts[0];
    *trunkB = sums[1] / counts[0];
    *daughterG = sums[2] / counts[1];
    *daughterB = sums[3] / counts[1];
  }

  fs::path                              m_Dir;
  TubeTree                              m_Tree;
  vtkSmartPointer<vtkPolyData>          m_Surface;
  vtkSmartPointer<vtkPolyData>          m_Centerline;
};

TEST_F(RenderTest, HeadlessContextIsAvailableOrExplained)
{
  std::string why;
  const bool  ok = tubevote::EnsureOpenGL(&why);
  std::cout << "EnsureOpenGL: " << (ok ? "yes" : "no") << ": " << why << std::endl;
  EXPECT_FALSE(why.empty());
  // The answer is cached.
  std::string again;
  EXPECT_EQ(tubevote::EnsureOpenGL(&again), ok);
  EXPECT_EQ(again, why);
}

TEST_F(RenderTest, YBranchAutomaticViewShowsTheTubesWhereTheAxisProjects)
{
  TV_REQUIRE_OPENGL();
  tubevote::RenderOptions options;
  options.width = 800;
  options.height = 600;
  const std::string png = Path("y.png");
  const auto        view = tubevote::RenderPNG(m_Surface, m_Centerline, options, png);
  ASSERT_TRUE(fs::exists(png));
  const Picture picture = ReadPicture(png);
  ASSERT_EQ(picture.width, 800);
  ASSERT_EQ(picture.height, 600);

  // The Y lies in the xz plane: the automatic view looks along y.
  EXPECT_GT(std::abs(view.viewDirection[1]), 0.99);
  EXPECT_NEAR(view.radiusRange[0], 1.5, 1e-9);
  EXPECT_NEAR(view.radiusRange[1], 2.0, 1e-9);

  // Not blank: a fair fraction of the pixels is not background.
  std::size_t differ = 0;
  for (int y = 0; y < picture.height; ++y)
    for (int x = 0; x < picture.width; ++x)
      differ += IsBackground(picture.At(x, y), view.background) ? 0 : 1;
  const double fraction = static_cast<double>(differ) / (picture.width * picture.height);
  EXPECT_GT(fraction, 0.08) << "the picture is (nearly) blank";
  EXPECT_LT(fraction, 0.9);

  // Corners: background.
  for (int cy : { 0, picture.height - 8 })
    for (int cx : { 0, picture.width - 8 })
      for (int y = cy; y < cy + 8; ++y)
        for (int x = cx; x < cx + 8; ++x)
          ASSERT_TRUE(IsBackground(picture.At(x, y), view.background)) << "corner pixel " << x << ", " << y;

  // Tube colours along the projected axis; the trunk (r 2 = top of the map,
  // viridis yellow) is greener than blue, the daughters (r 1.5 = bottom,
  // viridis purple) bluer than green.
  double tg = 0, tb = 0, dg = 0, db = 0;
  CheckAxisColours(view, picture, &tg, &tb, &dg, &db);
  EXPECT_GT(tg, tb + 0.2) << "trunk colour";
  EXPECT_GT(db, dg + 0.1) << "daughter colour";
  const auto top = tubevote::RadiusColor(view, 2.0);
  EXPECT_GT(top[1], top[2]);

  // A point well outside the shape but inside the 3-D view is background.
  const auto beside = view.Project(12.0, 0.0, -12.0); // right of the trunk, below the daughter
  EXPECT_TRUE(IsBackground(picture.At(static_cast<int>(beside[0]), static_cast<int>(beside[1])), view.background));
}

TEST_F(RenderTest, FixedViewsFollowParaViewConventions)
{
  TV_REQUIRE_OPENGL();
  tubevote::RenderOptions options;
  options.width = 640;
  options.height = 480;
  options.view = "+y"; // looking along +y, up +z: +x to the right
  const auto view = tubevote::RenderPNG(m_Surface, m_Centerline, options, Path("py.png"));
  EXPECT_NEAR(view.viewDirection[1], 1.0, 1e-9);
  EXPECT_NEAR(view.viewUp[2], 1.0, 1e-9);
  const auto right = view.Project(10.0, 0.0, 0.0), left = view.Project(-10.0, 0.0, 0.0);
  const auto top = view.Project(0.0, 0.0, 10.0), bottom = view.Project(0.0, 0.0, -10.0);
  EXPECT_GT(right[0], left[0]);
  EXPECT_GT(top[1], bottom[1]);
  double tg = 0, tb = 0, dg = 0, db = 0;
  CheckAxisColours(view, ReadPicture(Path("py.png")), &tg, &tb, &dg, &db);

  options.view = "-y"; // mirrored
  const auto mirrored = tubevote::RenderPNG(m_Surface, m_Centerline, options, Path("my.png"));
  EXPECT_LT(mirrored.Project(10.0, 0.0, 0.0)[0], mirrored.Project(-10.0, 0.0, 0.0)[0]);

  // Turning the camera by 90 degrees about +z from +y looks along +-x: the
  // Y is then edge-on, and still on tube colours along the axis.
  options.view = "+y";
  options.azimuth = 90.0;
  const auto turned = tubevote::RenderPNG(m_Surface, m_Centerline, options, Path("az.png"));
  EXPECT_GT(std::abs(turned.viewDirection[0]), 0.99);
}

TEST_F(RenderTest, CenterlineOnlyAndSizes)
{
  TV_REQUIRE_OPENGL();
  tubevote::RenderOptions options;
  tubevote::ParseRenderSize("320x200", options);
  EXPECT_EQ(options.width, 320);
  EXPECT_EQ(options.height, 200);
  options.title = "Y branch";
  const auto    view = tubevote::RenderPNG(nullptr, m_Centerline, options, Path("c.png"));
  const Picture picture = ReadPicture(Path("c.png"));
  EXPECT_EQ(picture.width, 320);
  EXPECT_EQ(picture.height, 200);
  double tg = 0, tb = 0, dg = 0, db = 0;
  CheckAxisColours(view, picture, &tg, &tb, &dg, &db);

  // A surface only (no colour bar) renders too.
  EXPECT_NO_THROW(tubevote::RenderPNG(m_Surface, nullptr, options, Path("s.png")));
  EXPECT_TRUE(fs::exists(Path("s.png")));
}

TEST(RenderOptionsTest, BadSizesAndViewsAreRejected)
{
  tubevote::RenderOptions options;
  for (const char * bad : { "", "800", "x600", "800x", "800x600x3", "10x10", "9000x100", "axb", "800 x 600" })
  {
    EXPECT_THROW(tubevote::ParseRenderSize(bad, options), std::invalid_argument) << bad;
  }
  EXPECT_TRUE(tubevote::IsRenderView("auto"));
  EXPECT_TRUE(tubevote::IsRenderView("-z"));
  EXPECT_FALSE(tubevote::IsRenderView("z"));
  options.view = "sideways";
  EXPECT_THROW(tubevote::RenderPNG(nullptr, nullptr, options, "never.png"), std::invalid_argument);
}

TEST(RenderVolumeTest, MaskSurfaceIsClosedAndInPhysicalSpace)
{
  // A ball of radius 5 mm in a 0.5 mm grid with a non-zero origin.
  using Image = tubevote::RenderImageType;
  auto                image = Image::New();
  Image::RegionType   region;
  Image::SizeType     size;
  size.Fill(30);
  region.SetSize(size);
  image->SetRegions(region);
  Image::SpacingType spacing;
  spacing.Fill(0.5);
  image->SetSpacing(spacing);
  Image::PointType origin;
  origin[0] = 100.0;
  origin[1] = -50.0;
  origin[2] = 7.0;
  image->SetOrigin(origin);
  image->Allocate(true);
  itk::Point<double, 3> centre;
  for (int k = 0; k < 3; ++k)
    centre[k] = origin[k] + 7.25;
  for (itk::ImageRegionIteratorWithIndex<Image> it(image, region); !it.IsAtEnd(); ++it)
  {
    itk::Point<double, 3> p;
    image->TransformIndexToPhysicalPoint(it.GetIndex(), p);
    it.Set(p.EuclideanDistanceTo(centre) <= 5.0 ? 3.0f : 0.0f);
  }
  tubevote::VolumeSurfaceOptions options;
  auto                           surface = tubevote::VolumeToSurface(*image, options);
  ASSERT_GT(surface->GetNumberOfPolys(), 100);
  double bounds[6];
  surface->GetBounds(bounds);
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(0.5 * (bounds[2 * k] + bounds[2 * k + 1]), centre[k], 0.3) << k;
    EXPECT_NEAR(bounds[2 * k + 1] - bounds[2 * k], 10.0, 1.0) << k;
  }
  options.label = "7"; // no such label
  EXPECT_THROW(tubevote::VolumeToSurface(*image, options), tubevote::InputError);
  options.label = "3";
  EXPECT_GT(tubevote::VolumeToSurface(*image, options)->GetNumberOfPolys(), 100);
}
} // namespace
