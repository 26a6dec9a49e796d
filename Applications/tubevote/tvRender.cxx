/*=========================================================================
 *  TubeVote command line: pictures (see tvRender.h).
 *=========================================================================*/
#include "tvRender.h"
#include "tvInputKind.h"

#include "tvImageIO.h"
#include "itkImageIOFactory.h"
#include "itkImageRegionConstIteratorWithIndex.h"
#include "tvCenterlineGraphIO.h"
#include "tvForegroundRule.h"
#include "tvHeadless.h"
#include "tvInputError.h"
#include "tvPointCloudIO.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkDoubleArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkGlyph3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkMath.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkQuadricDecimation.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace tubevote
{
namespace fs = std::filesystem;
namespace
{
using Vec3 = std::array<double, 3>;

Vec3
Sub(const Vec3 & a, const Vec3 & b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
double
Dot(const Vec3 & a, const Vec3 & b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3
Scale(const Vec3 & a, double s)
{
  return { a[0] * s, a[1] * s, a[2] * s };
}
Vec3
Cross(const Vec3 & a, const Vec3 & b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
double
Norm(const Vec3 & a)
{
  return std::sqrt(Dot(a, a));
}
Vec3
Normalized(const Vec3 & a)
{
  const double n = Norm(a);
  return n > 0.0 ? Scale(a, 1.0 / n) : a;
}
/** Component of v orthogonal to unit d. */
Vec3
Orthogonal(const Vec3 & v, const Vec3 & d)
{
  return Sub(v, Scale(d, Dot(v, d)));
}


// Colours (RGB 0..1).
constexpr double kBackground[3] = { 1.0, 1.0, 1.0 };
constexpr double kSurface[3] = { 0.70, 0.74, 0.80 };
constexpr double kText[3] = { 0.10, 0.10, 0.10 };

/** matplotlib's viridis, 9 stops. */
vtkSmartPointer<vtkLookupTable>
Viridis(double lo, double hi)
{
  static const double stops[9][3] = { { 0.267, 0.005, 0.329 }, { 0.283, 0.141, 0.458 }, { 0.254, 0.265, 0.530 },
                                      { 0.207, 0.372, 0.553 }, { 0.164, 0.471, 0.558 }, { 0.128, 0.567, 0.551 },
                                      { 0.135, 0.659, 0.518 }, { 0.478, 0.821, 0.318 }, { 0.993, 0.906, 0.144 } };
  // Stops at t = 0, 1/8, ... except the last two (viridis is not uniform in
  // these nine samples: 0.75 -> 0.478 ..., 1.0 -> 0.993 ...).
  static const double at[9] = { 0.0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0 };
  auto                lut = vtkSmartPointer<vtkLookupTable>::New();
  const int           n = 256;
  lut->SetNumberOfTableValues(n);
  for (int i = 0; i < n; ++i)
  {
    const double t = static_cast<double>(i) / (n - 1);
    int          k = 0;
    while (k < 7 && t > at[k + 1])
      ++k;
    const double u = (t - at[k]) / (at[k + 1] - at[k]);
    lut->SetTableValue(i, stops[k][0] + u * (stops[k + 1][0] - stops[k][0]),
                       stops[k][1] + u * (stops[k + 1][1] - stops[k][1]),
                       stops[k][2] + u * (stops[k + 1][2] - stops[k][2]), 1.0);
  }
  lut->SetTableRange(lo, hi);
  return lut;
}

void
RadiusRange(vtkPolyData * centerline, double range[2])
{
  range[0] = 0.0;
  range[1] = 1.0;
  auto * radius = centerline ? centerline->GetPointData()->GetArray("Radius") : nullptr;
  if (radius && radius->GetNumberOfTuples() > 0)
  {
    radius->GetRange(range, 0);
  }
  if (!(range[1] > range[0]))
  {
    const double r = range[0];
    range[0] = r * 0.9;
    range[1] = r > 0.0 ? r * 1.1 : 1.0;
  }
}

/** Area-weighted sum of the face normals (raw winding) and the total area. */
Vec3
FaceNormalSum(vtkPolyData * surface, double & area)
{
  Vec3 sum{ 0.0, 0.0, 0.0 };
  area = 0.0;
  if (!surface || !surface->GetPolys())
    return sum;
  auto     polys = surface->GetPolys();
  vtkNew<vtkIdList> ids;
  polys->InitTraversal();
  while (polys->GetNextCell(ids))
  {
    if (ids->GetNumberOfIds() < 3)
      continue;
    double p0[3], p1[3], p2[3];
    surface->GetPoint(ids->GetId(0), p0);
    for (vtkIdType k = 1; k + 1 < ids->GetNumberOfIds(); ++k)
    {
      surface->GetPoint(ids->GetId(k), p1);
      surface->GetPoint(ids->GetId(k + 1), p2);
      const Vec3 n = Cross({ p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] }, { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] });
      sum = { sum[0] + 0.5 * n[0], sum[1] + 0.5 * n[1], sum[2] + 0.5 * n[2] };
      area += 0.5 * Norm(n);
    }
  }
  return sum;
}

/** Eigenvectors of the covariance of the points, by decreasing variance. */
bool
PrincipalAxes(vtkPoints * points, Vec3 axes[3], double values[3])
{
  const vtkIdType n = points ? points->GetNumberOfPoints() : 0;
  if (n < 3)
    return false;
  const vtkIdType step = std::max<vtkIdType>(1, n / 200000);
  double          mean[3] = { 0, 0, 0 };
  vtkIdType       count = 0;
  for (vtkIdType i = 0; i < n; i += step, ++count)
  {
    double p[3];
    points->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
      mean[k] += p[k];
  }
  for (int k = 0; k < 3; ++k)
    mean[k] /= static_cast<double>(count);
  double c0[3] = { 0, 0, 0 }, c1[3] = { 0, 0, 0 }, c2[3] = { 0, 0, 0 };
  double * c[3] = { c0, c1, c2 };
  for (vtkIdType i = 0; i < n; i += step)
  {
    double p[3];
    points->GetPoint(i, p);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        c[a][b] += (p[a] - mean[a]) * (p[b] - mean[b]);
  }
  double v0[3], v1[3], v2[3];
  double * v[3] = { v0, v1, v2 };
  vtkMath::Jacobi(c, values, v); // eigenvalues decreasing, eigenvectors in columns
  for (int e = 0; e < 3; ++e)
    axes[e] = { v[0][e], v[1][e], v[2][e] };
  return values[0] > 0.0;
}

/** The automatic view direction (see RenderOptions::view). */
Vec3
AutomaticDirection(vtkPolyData * surface, vtkPolyData * centerline)
{
  Vec3   axes[3];
  double values[3];
  bool   ok = centerline && PrincipalAxes(centerline->GetPoints(), axes, values);
  if (!ok)
    ok = surface && PrincipalAxes(surface->GetPoints(), axes, values);
  if (!ok)
    return { 0.0, 1.0, 0.0 };
  Vec3 d = axes[2];
  if (!(values[2] < 0.5 * values[1]))
  {
    // Not clearly planar (a straight tube, a ball): look across the main
    // axis, from a world axis (y, then x, then z) as close as possible.
    for (const Vec3 & w : { Vec3{ 0, 1, 0 }, Vec3{ 1, 0, 0 }, Vec3{ 0, 0, 1 } })
    {
      const Vec3 o = Orthogonal(w, axes[0]);
      if (Norm(o) > 0.7)
      {
        d = Normalized(o);
        break;
      }
    }
  }
  // Sign: towards the faces of a one-sided scan; else along +(largest axis).
  double     area = 0.0;
  const Vec3 s = FaceNormalSum(surface, area);
  if (area > 0.0 && std::abs(Dot(s, d)) > 0.2 * area)
  {
    return Dot(s, d) > 0.0 ? Scale(d, -1.0) : d;
  }
  int big = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(d[k]) > std::abs(d[big]))
      big = k;
  return d[big] < 0.0 ? Scale(d, -1.0) : d;
}

void
ViewDirectionAndUp(const RenderOptions & o, vtkPolyData * surface, vtkPolyData * centerline, Vec3 & d, Vec3 & up)
{
  const std::string v = Lower(o.view);
  up = { 0.0, 0.0, 1.0 };
  if (v == "+x")
    d = { 1, 0, 0 };
  else if (v == "-x")
    d = { -1, 0, 0 };
  else if (v == "+y")
    d = { 0, 1, 0 };
  else if (v == "-y")
    d = { 0, -1, 0 };
  else if (v == "+z")
    d = { 0, 0, 1 }, up = { 0, 1, 0 };
  else if (v == "-z")
    d = { 0, 0, -1 }, up = { 0, 1, 0 };
  else if (v == "iso")
    d = Normalized({ -1, -1, -1 });
  else
  {
    d = AutomaticDirection(surface, centerline);
    Vec3 u = Orthogonal({ 0, 0, 1 }, d);
    if (Norm(u) < 0.5)
      u = Orthogonal({ 0, 1, 0 }, d);
    up = u;
  }
  up = Normalized(Orthogonal(up, d));
}

/** The centerline ready for the tube filter: cleaned, with the active
 * scalars "TubeRadius" = max(scale x Radius, minimum). */
vtkSmartPointer<vtkPolyData>
PrepareTubes(vtkPolyData * centerline, double scale, double minimum)
{
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputData(centerline);
  clean->PointMergingOn();
  clean->SetTolerance(0.0);
  clean->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(clean->GetOutput());
  auto *    radius = out->GetPointData()->GetArray("Radius");
  vtkNew<vtkDoubleArray> tube;
  tube->SetName("TubeRadius");
  tube->SetNumberOfTuples(out->GetNumberOfPoints());
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i)
  {
    const double r = radius ? radius->GetTuple1(i) : 0.0;
    tube->SetValue(i, std::max(scale * (std::isfinite(r) ? r : 0.0), minimum));
  }
  out->GetPointData()->AddArray(tube);
  out->GetPointData()->SetActiveScalars("TubeRadius");
  return out;
}

/** Polyline ends and vertex cells: where balls close the tubes. */
vtkSmartPointer<vtkPolyData>
NodePoints(vtkPolyData * tubes)
{
  std::set<vtkIdType> nodes;
  vtkNew<vtkIdList>   ids;
  auto *              lines = tubes->GetLines();
  lines->InitTraversal();
  while (lines->GetNextCell(ids))
  {
    if (ids->GetNumberOfIds() > 0)
    {
      nodes.insert(ids->GetId(0));
      nodes.insert(ids->GetId(ids->GetNumberOfIds() - 1));
    }
  }
  auto * verts = tubes->GetVerts();
  verts->InitTraversal();
  while (verts->GetNextCell(ids))
  {
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
      nodes.insert(ids->GetId(k));
  }
  auto out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  out->GetPointData()->CopyAllocate(tubes->GetPointData(), static_cast<vtkIdType>(nodes.size()));
  vtkIdType next = 0;
  for (vtkIdType id : nodes)
  {
    points->InsertNextPoint(tubes->GetPoint(id));
    out->GetPointData()->CopyData(tubes->GetPointData(), id, next++);
  }
  out->SetPoints(points);
  out->GetPointData()->SetActiveScalars("TubeRadius");
  return out;
}

void
CollectPoints(vtkPolyData * data, double pad, std::vector<std::pair<Vec3, double>> & out)
{
  if (!data || !data->GetPoints())
    return;
  const vtkIdType n = data->GetNumberOfPoints();
  const vtkIdType step = std::max<vtkIdType>(1, n / 300000);
  auto *          r = data->GetPointData()->GetArray("TubeRadius");
  for (vtkIdType i = 0; i < n; i += step)
  {
    double p[3];
    data->GetPoint(i, p);
    out.push_back({ { p[0], p[1], p[2] }, r ? r->GetTuple1(i) : pad });
  }
}
} // namespace

vtkSmartPointer<vtkPolyData>
MeshToPolyData(const TriangleMeshType & mesh)
{
  auto              out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.GetNumberOfPoints()));
  std::vector<vtkIdType> index; // ITK point id -> VTK id (ids may be sparse)
  vtkIdType              next = 0;
  for (auto it = mesh.GetPoints()->Begin(); it != mesh.GetPoints()->End(); ++it, ++next)
  {
    const auto & p = it.Value();
    points->SetPoint(next, p[0], p[1], p[2]);
    if (it.Index() >= index.size())
      index.resize(it.Index() + 1, -1);
    index[it.Index()] = next;
  }
  vtkNew<vtkCellArray> polys;
  for (auto it = mesh.GetCells()->Begin(); it != mesh.GetCells()->End(); ++it)
  {
    const auto * cell = it.Value();
    if (cell->GetNumberOfPoints() < 3)
      continue;
    std::vector<vtkIdType> ids;
    for (auto p = cell->PointIdsBegin(); p != cell->PointIdsEnd(); ++p)
      ids.push_back(*p < index.size() ? index[*p] : -1);
    if (std::find(ids.begin(), ids.end(), -1) != ids.end())
      continue;
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  out->SetPoints(points);
  out->SetPolys(polys);
  return out;
}

vtkSmartPointer<vtkPolyData>
VolumeToSurface(const RenderImageType & volume, const VolumeSurfaceOptions & o)
{
  // The foreground as the pipeline reads it (tvForegroundRule.h).
  const bool     byThreshold = !std::isnan(o.threshold);
  ForegroundRule rule;
  if (byThreshold)
  {
    rule.mode = ForegroundRule::Mode::Threshold;
    rule.threshold = o.threshold;
    rule.insideBelow = o.insideBelow;
  }
  else if (!o.label.empty())
  {
    rule.mode = ForegroundRule::Mode::Label;
    try
    {
      rule.label = std::stof(o.label);
    }
    catch (const std::exception &)
    {
      throw InputError("--label: expected a number, got '" + o.label + "'");
    }
  }
  auto inside = [&rule](float v) { return rule.Inside(v); };
  // Bounding box of the foreground.
  const auto box = ForegroundBoundingRegion(&volume, rule);
  if (box.GetNumberOfPixels() == 0)
  {
    throw InputError("the volume has no foreground voxel: nothing to draw");
  }
  const itk::Index<3> lo = box.GetIndex();
  const itk::Index<3> hi = box.GetUpperIndex();
  // Copy with one voxel of background around, so the surface is closed.
  int dims[3];
  for (int k = 0; k < 3; ++k)
    dims[k] = static_cast<int>(hi[k] - lo[k] + 3);
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims);
  image->SetOrigin(static_cast<double>(lo[0] - 1), static_cast<double>(lo[1] - 1), static_cast<double>(lo[2] - 1));
  image->SetSpacing(1.0, 1.0, 1.0);
  vtkNew<vtkFloatArray> values;
  values->SetName("values");
  values->SetNumberOfTuples(static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  const float outside = byThreshold ? static_cast<float>(o.threshold + (o.insideBelow ? 1.0 : -1.0) * (1.0 + std::abs(o.threshold)))
                                    : 0.0f;
  values->Fill(outside);
  for (itk::ImageRegionConstIteratorWithIndex<RenderImageType> it(&volume, box); !it.IsAtEnd(); ++it)
  {
    const auto      idx = it.GetIndex();
    const vtkIdType id = (idx[0] - lo[0] + 1) + dims[0] * ((idx[1] - lo[1] + 1) + static_cast<vtkIdType>(dims[1]) * (idx[2] - lo[2] + 1));
    values->SetValue(id, byThreshold ? it.Get() : (inside(it.Get()) ? 1.0f : 0.0f));
  }
  image->GetPointData()->SetScalars(values);

  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, byThreshold ? o.threshold : 0.5);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  vtkSmartPointer<vtkPolyData> surface = contour->GetOutput();
  if (!byThreshold)
  {
    vtkNew<vtkWindowedSincPolyDataFilter> smooth;
    smooth->SetInputData(surface);
    smooth->SetNumberOfIterations(20);
    smooth->SetPassBand(0.05);
    smooth->NonManifoldSmoothingOn();
    smooth->NormalizeCoordinatesOn();
    smooth->BoundarySmoothingOff();
    smooth->FeatureEdgeSmoothingOff();
    smooth->Update();
    surface = smooth->GetOutput();
  }
  if (surface->GetNumberOfPolys() > 2000000)
  {
    vtkNew<vtkQuadricDecimation> decimate;
    decimate->SetInputData(surface);
    decimate->SetTargetReduction(1.0 - 2000000.0 / surface->GetNumberOfPolys());
    decimate->Update();
    surface = decimate->GetOutput();
  }
  // Continuous index -> physical point.
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(surface);
  const auto & origin = volume.GetOrigin();
  const auto & spacing = volume.GetSpacing();
  const auto & direction = volume.GetDirection();
  auto *       pts = out->GetPoints();
  for (vtkIdType i = 0; pts && i < pts->GetNumberOfPoints(); ++i)
  {
    double p[3], q[3];
    pts->GetPoint(i, p);
    for (int r = 0; r < 3; ++r)
    {
      q[r] = origin[r];
      for (int c = 0; c < 3; ++c)
        q[r] += direction[r][c] * spacing[c] * p[c];
    }
    pts->SetPoint(i, q);
  }
  return out;
}

vtkSmartPointer<vtkPolyData>
PointsToPolyData(const itk::OrientedPointSet3 & cloud)
{
  auto                 out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints>    points;
  vtkNew<vtkCellArray> verts;
  for (auto it = cloud.GetPoints()->Begin(); it != cloud.GetPoints()->End(); ++it)
  {
    const auto &    p = it.Value();
    const vtkIdType id = points->InsertNextPoint(p[0], p[1], p[2]);
    verts->InsertNextCell(1, &id);
  }
  out->SetPoints(points);
  out->SetVerts(verts);
  return out;
}

vtkSmartPointer<vtkPolyData>
GraphToPolyData(const itk::CenterlineGraph & graph)
{
  auto                   out = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints>      points;
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("Radius");
  for (const auto & v : graph.GetVertices())
  {
    points->InsertNextPoint(v.Position[0], v.Position[1], v.Position[2]);
    radius->InsertNextValue(v.Radius);
  }
  vtkNew<vtkCellArray> lines;
  for (const auto & branch : graph.GetBranches())
  {
    std::vector<vtkIdType> ids(branch.begin(), branch.end());
    lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  vtkNew<vtkCellArray> verts;
  const auto           adjacency = graph.GetAdjacency();
  for (std::size_t i = 0; i < graph.GetNumberOfVertices(); ++i)
  {
    if (adjacency[i].empty())
    {
      const vtkIdType id = static_cast<vtkIdType>(i);
      verts->InsertNextCell(1, &id);
    }
  }
  out->SetPoints(points);
  out->SetLines(lines);
  out->SetVerts(verts);
  out->GetPointData()->AddArray(radius);
  return out;
}

vtkSmartPointer<vtkPolyData>
ReadSurfaceForRender(const std::string & path, const VolumeSurfaceOptions & options)
{
  if (!fs::exists(path))
    throw InputError(path, "no such file");
  switch (ClassifyInput(path))
  {
    case InputKind::Volume:
    {
      const auto image = ReadImageFile<RenderImageType>(path);
      try
      {
        return VolumeToSurface(*image, options);
      }
      catch (const InputError & e)
      {
        throw InputError(path, e.what());
      }
    }
    case InputKind::PointCloud:
      return PointsToPolyData(*ReadPointCloud(path));
    case InputKind::Mesh:
      break;
  }
  return MeshToPolyData(*ReadTriangleMesh(path));
}

vtkSmartPointer<vtkPolyData>
ReadCenterlineForRender(const std::string & path)
{
  if (!fs::exists(path))
    throw InputError(path, "no such file");
  const std::string p = Lower(path);
  if (EndsWith(p, ".json"))
    return GraphToPolyData(*ReadCenterlineGraphJSON(path));
  if (EndsWith(p, ".vtp"))
  {
    vtkNew<vtkXMLPolyDataReader> reader;
    if (!reader->CanReadFile(path.c_str()))
      throw InputError(path, "not a VTK XML polydata file");
    reader->SetFileName(path.c_str());
    reader->Update();
    auto out = vtkSmartPointer<vtkPolyData>::New();
    out->ShallowCopy(reader->GetOutput());
    if (out->GetNumberOfPoints() == 0)
      throw InputError(path, "the centerline has no points");
    if (out->GetNumberOfLines() == 0 && out->GetNumberOfVerts() == 0)
      throw InputError(path, "the polydata has no lines or vertices: not a centerline");
    return out;
  }
  throw InputError(path, "a centerline is a .vtp (polylines) or a centerline.json");
}

std::array<double, 2>
RenderedView::Project(double x, double y, double z) const
{
  const double p[4] = { x, y, z, 1.0 };
  double       q[4] = { 0, 0, 0, 0 };
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      q[r] += worldToView[4 * r + c] * p[c];
  const double nx = q[0] / q[3], ny = q[1] / q[3];
  return { viewport[0] + 0.5 * (nx + 1.0) * (viewport[2] - viewport[0]),
           viewport[1] + 0.5 * (ny + 1.0) * (viewport[3] - viewport[1]) };
}

RenderedView
RenderRunPicture(const TriangleMeshType * mesh, const RenderImageType * volume, const VolumeSurfaceOptions & volumeOptions,
                 const itk::OrientedPointSet3 * points, const itk::CenterlineGraph & graph, const RenderOptions & options,
                 const std::string & pngPath)
{
  vtkSmartPointer<vtkPolyData> surface;
  if (mesh)
    surface = MeshToPolyData(*mesh);
  else if (volume)
    surface = VolumeToSurface(*volume, volumeOptions);
  else if (points)
    surface = PointsToPolyData(*points);
  auto centerline = GraphToPolyData(graph);
  return RenderPNG(surface, centerline, options, pngPath);
}

std::array<double, 3>
RadiusColor(const RenderedView & view, double r)
{
  auto   lut = Viridis(view.radiusRange[0], view.radiusRange[1]);
  double rgb[3];
  lut->GetColor(r, rgb);
  return { rgb[0], rgb[1], rgb[2] };
}

RenderedView
RenderPNG(vtkPolyData * surface, vtkPolyData * centerline, const RenderOptions & o, const std::string & pngPath)
{
  if (!IsRenderView(o.view))
    throw std::invalid_argument("--view: expected auto, +x, -x, +y, -y, +z, -z or iso, got '" + o.view + "'");
  if (surface && surface->GetNumberOfPoints() == 0)
    surface = nullptr;
  if (centerline && centerline->GetNumberOfPoints() == 0)
    centerline = nullptr;
  if (!surface && !centerline)
    throw std::invalid_argument("nothing to render: no surface and no centerline");
  RequireOpenGL();

  RenderedView view;
  view.width = o.width;
  view.height = o.height;
  view.background = { kBackground[0], kBackground[1], kBackground[2] };
  double range[2];
  RadiusRange(centerline, range);
  view.radiusRange = { range[0], range[1] };
  const bool hasRadius = centerline && centerline->GetPointData()->GetArray("Radius");

  // Camera axes.
  Vec3 d, up;
  ViewDirectionAndUp(o, surface, centerline, d, up);
  vtkNew<vtkCamera> camera;
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetPosition(-d[0], -d[1], -d[2]);
  camera->SetViewUp(up[0], up[1], up[2]);
  camera->Azimuth(o.azimuth);
  camera->Elevation(o.elevation);
  camera->OrthogonalizeViewUp();
  {
    double dp[3], vu[3];
    camera->GetDirectionOfProjection(dp);
    camera->GetViewUp(vu);
    d = { dp[0], dp[1], dp[2] };
    up = Normalized({ vu[0], vu[1], vu[2] });
  }
  const Vec3 right = Normalized(Cross(d, up));
  view.viewDirection = d;
  view.viewUp = up;

  // Framing: everything visible, tight, in the view plane.
  std::vector<std::pair<Vec3, double>> framing;
  CollectPoints(surface, 0.0, framing);
  CollectPoints(centerline, 0.0, framing);
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (const auto & pr : framing)
  {
    const double c[3] = { Dot(pr.first, right), Dot(pr.first, up), Dot(pr.first, d) };
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  const double extent = std::max({ hi[0] - lo[0], hi[1] - lo[1], 1e-9 });
  const double minimumTube = 0.0025 * extent;
  vtkSmartPointer<vtkPolyData> tubes = centerline ? PrepareTubes(centerline, o.tubeScale, minimumTube) : nullptr;
  double                       largestTube = 0.0;
  if (tubes)
  {
    double r[2];
    tubes->GetPointData()->GetArray("TubeRadius")->GetRange(r, 0);
    largestTube = r[1];
  }
  for (int k = 0; k < 3; ++k)
  {
    lo[k] -= largestTube;
    hi[k] += largestTube;
  }

  // Layout: the 3-D view, the colour bar in a strip on the right. With
  // fitWidth the width follows the shape (between 0.9 and 1.8 x height).
  const bool   bar = o.colorBar && hasRadius;
  const double H = o.height;
  const double barWidth = bar ? 0.2 * H : 0.0;
  double       W = o.width;
  if (o.fitWidth)
  {
    const double content = (hi[0] - lo[0]) / std::max(hi[1] - lo[1], 1e-9);
    W = 2.0 * std::round(0.5 * (std::clamp(content, 0.9, 1.8) * H + barWidth));
  }
  view.width = static_cast<int>(W);
  const double barFraction = bar ? std::min(0.3, barWidth / W) : 0.0;
  const double split = 1.0 - barFraction;
  view.viewport = { 0.0, 0.0, std::round(split * W), H };
  const double aspect = (split * W) / H;
  const double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]), cz = 0.5 * (lo[2] + hi[2]);
  const double titleMargin = o.title.empty() ? 1.0 : 1.08;
  const double halfHeight = 0.5 * std::max(hi[1] - lo[1], (hi[0] - lo[0]) / aspect) * 1.06 * titleMargin;
  const Vec3   focal = { cx * right[0] + cy * up[0] + cz * d[0], cx * right[1] + cy * up[1] + cz * d[1],
                         cx * right[2] + cy * up[2] + cz * d[2] };
  const double back = (hi[2] - lo[2]) + extent + 1.0;
  camera->SetFocalPoint(focal[0], focal[1], focal[2]);
  camera->SetPosition(focal[0] - back * d[0], focal[1] - back * d[1], focal[2] - back * d[2]);
  camera->SetViewUp(up[0], up[1], up[2]);
  camera->SetParallelScale(halfHeight * (o.title.empty() ? 1.0 : 1.0));
  // Content centred below a title: shift the view up a little.
  if (!o.title.empty())
  {
    const double shift = halfHeight * (1.0 - 1.0 / titleMargin);
    const double f2[3] = { focal[0] + shift * up[0], focal[1] + shift * up[1], focal[2] + shift * up[2] };
    camera->SetFocalPoint(f2);
    camera->SetPosition(f2[0] - back * d[0], f2[1] - back * d[1], f2[2] - back * d[2]);
  }

  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
  renderer->SetViewport(0.0, 0.0, split, 1.0);
  renderer->SetActiveCamera(camera);
  renderer->SetUseDepthPeeling(1);
  renderer->SetMaximumNumberOfPeels(20);
  renderer->SetOcclusionRatio(0.0);
  renderer->SetUseFXAA(true);
  renderer->TwoSidedLightingOn();

  auto lut = Viridis(range[0], range[1]);
  if (surface && o.surfaceOpacity > 0.0)
  {
    vtkSmartPointer<vtkPolyData> shown = surface;
    if (surface->GetNumberOfPolys() > 0 && !surface->GetPointData()->GetNormals())
    {
      vtkNew<vtkPolyDataNormals> normals;
      normals->SetInputData(surface);
      normals->SplittingOff();
      normals->ConsistencyOn();
      normals->AutoOrientNormalsOff();
      normals->Update();
      shown = normals->GetOutput();
    }
    vtkNew<vtkPolyDataMapper> mapper;
    mapper->SetInputData(shown);
    mapper->ScalarVisibilityOff();
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(kSurface[0], kSurface[1], kSurface[2]);
    actor->GetProperty()->SetOpacity(std::min(1.0, o.surfaceOpacity));
    actor->GetProperty()->SetSpecular(0.15);
    actor->GetProperty()->SetSpecularPower(20.0);
    if (surface->GetNumberOfPolys() == 0)
    {
      actor->GetProperty()->SetRepresentationToPoints();
      actor->GetProperty()->SetPointSize(static_cast<float>(std::max(1.0, H / 500.0)));
    }
    renderer->AddActor(actor);
  }
  if (tubes)
  {
    vtkNew<vtkTubeFilter> tube;
    tube->SetInputData(tubes);
    tube->SetVaryRadiusToVaryRadiusByAbsoluteScalar();
    tube->SetRadius(minimumTube);
    tube->SetNumberOfSides(24);
    tube->CappingOn();
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(1.0);
    sphere->SetThetaResolution(24);
    sphere->SetPhiResolution(16);
    vtkNew<vtkGlyph3D> balls;
    balls->SetInputData(NodePoints(tubes));
    balls->SetSourceConnection(sphere->GetOutputPort());
    balls->SetScaleModeToScaleByScalar();
    balls->SetScaleFactor(1.0);
    balls->SetColorModeToColorByScalar();
    balls->OrientOff();
    for (vtkAlgorithm * source : { static_cast<vtkAlgorithm *>(tube), static_cast<vtkAlgorithm *>(balls) })
    {
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->SetInputConnection(source->GetOutputPort());
      if (hasRadius)
      {
        mapper->SetScalarModeToUsePointFieldData();
        mapper->SelectColorArray("Radius");
        mapper->SetLookupTable(lut);
        mapper->SetScalarRange(range);
        mapper->UseLookupTableScalarRangeOn();
        mapper->ScalarVisibilityOn();
      }
      else
      {
        mapper->ScalarVisibilityOff();
      }
      vtkNew<vtkActor> actor;
      actor->SetMapper(mapper);
      double mid[3];
      lut->GetColor(0.5 * (range[0] + range[1]), mid);
      actor->GetProperty()->SetColor(mid);
      actor->GetProperty()->SetSpecular(0.2);
      actor->GetProperty()->SetSpecularPower(30.0);
      actor->GetProperty()->SetAmbient(0.15);
      actor->GetProperty()->SetDiffuse(0.85);
      renderer->AddActor(actor);
    }
  }
  const int labelFont = std::max(8, static_cast<int>(std::lround(H / 42.0)));
  if (!o.title.empty())
  {
    vtkNew<vtkTextActor> title;
    title->SetInput(o.title.c_str());
    title->GetTextProperty()->SetFontSize(std::max(9, static_cast<int>(std::lround(H / 38.0))));
    title->GetTextProperty()->SetColor(kText[0], kText[1], kText[2]);
    title->GetTextProperty()->SetJustificationToLeft();
    title->GetTextProperty()->SetVerticalJustificationToTop();
    title->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    title->GetPositionCoordinate()->SetValue(0.02, 0.975);
    renderer->AddViewProp(title);
  }

  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(view.width, view.height);
  window->SetMultiSamples(0);
  window->SetAlphaBitPlanes(1);
  window->AddRenderer(renderer);
  vtkNew<vtkRenderer> legend;
  if (bar)
  {
    legend->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
    legend->SetViewport(split, 0.0, 1.0, 1.0);
    vtkNew<vtkScalarBarActor> scalarBar;
    scalarBar->SetLookupTable(lut);
    scalarBar->SetTitle("Radius (mm)");
    scalarBar->SetNumberOfLabels(5);
    scalarBar->SetLabelFormat("%.3g");
    scalarBar->SetUnconstrainedFontSize(true);
    scalarBar->SetTextPositionToSucceedScalarBar();
    scalarBar->SetTextPad(std::max(2, labelFont / 3));
    scalarBar->SetVerticalTitleSeparation(static_cast<int>(labelFont * 0.6));
    for (vtkTextProperty * t : { scalarBar->GetTitleTextProperty(), scalarBar->GetLabelTextProperty() })
    {
      t->SetColor(kText[0], kText[1], kText[2]);
      t->SetFontSize(labelFont);
      t->BoldOff();
      t->ItalicOff();
      t->ShadowOff();
    }
    scalarBar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
    scalarBar->GetPositionCoordinate()->SetValue(0.2, 0.2);
    scalarBar->SetWidth(0.55);
    scalarBar->SetHeight(0.6);
    scalarBar->SetBarRatio(0.35);
    legend->AddViewProp(scalarBar);
    window->AddRenderer(legend);
  }
  renderer->ResetCameraClippingRange();
  window->Render();

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(pngPath.c_str());
  writer->SetInputConnection(grab->GetOutputPort());
  writer->Write();
  if (writer->GetErrorCode() != 0 || !fs::exists(pngPath))
  {
    throw InputError(pngPath, "cannot write the PNG");
  }

  vtkMatrix4x4 * m = camera->GetCompositeProjectionTransformMatrix(renderer->GetTiledAspectRatio(), -1.0, 1.0);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      view.worldToView[4 * r + c] = m->GetElement(r, c);
  return view;
}
} // namespace tubevote
