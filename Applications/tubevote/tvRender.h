/*=========================================================================
 *  TubeVote command line: pictures (`tubevote render`, `centerline --png`).
 *
 *  One PNG: the input surface, semi-transparent, and the centerline as tubes
 *  (vtkTubeFilter, radius varying along the centerline) coloured by radius
 *  (viridis, with a colour bar), rendered offscreen by VTK. Without a screen
 *  an Xvfb child provides the X display (tvHeadless.h).
 *=========================================================================*/
#ifndef tvRender_h
#define tvRender_h

#include "itkCenterlineGraph.h"
#include "itkImage.h"
#include "itkOrientedPointSet.h"
#include "tvHeadless.h"
#include "tvMeshIO.h"

#include <vtkSmartPointer.h>

#include <array>
#include <limits>
#include <string>

class vtkPolyData;

namespace tubevote
{
/** How the picture is made. */
struct RenderOptions
{
  /** View direction (the camera looks along it, as ParaView's "set view
   * direction"): "+x" "-x" "+y" "-y" (up +z), "+z" "-z" (up +y), "iso"
   * (along (-1,-1,-1), up +z), or "auto": along the direction of least
   * extent of the centerline (normal of its principal plane; of the surface
   * when there is no centerline), from the side a one-sided scan faces,
   * up = +z (else +y) projected on the picture. */
  std::string view{ "auto" };
  /** Then the camera turns about the up axis / the horizontal axis (deg). */
  double azimuth{ 0.0 };
  double elevation{ 0.0 };
  int    width{ 1600 };
  int    height{ 1200 };
  /** Ignore width: make it fit the shape (0.9 .. 1.8 x height, plus the
   * colour bar), for pictures without a fixed size. */
  bool fitWidth{ false };
  /** Opacity of the surface (0 hides it). */
  double surfaceOpacity{ 0.3 };
  /** Tube radius = tubeScale x centerline radius (at least 0.25 % of the
   * picture's extent, so thin branches stay visible). */
  double tubeScale{ 0.5 };
  bool   colorBar{ true };
  /** Text at the top left (empty: none). */
  std::string title;
};

/** Parses "WxH" (e.g. 1600x1200; each 16..8192) into options; throws
 * std::invalid_argument with a one-line message. */
void
ParseRenderSize(const std::string & text, RenderOptions & options);

/** True for the names RenderOptions::view accepts. */
bool
IsRenderView(const std::string & view);

/** Which voxels of a volume make the surface (as `centerline`): a label
 * value, a threshold (iso-surface of the raw values), or every non-zero
 * voxel. */
struct VolumeSurfaceOptions
{
  std::string label;
  double      threshold{ std::numeric_limits<double>::quiet_NaN() };
  bool        insideBelow{ true };
};

using RenderImageType = itk::Image<float, 3>;

/** Scene pieces as VTK polydata (physical coordinates, mm). */
vtkSmartPointer<vtkPolyData>
MeshToPolyData(const TriangleMeshType & mesh);
/** Foreground boundary by flying edges (binary masks: then windowed-sinc
 * smoothing, which removes the voxel steps but keeps the shape). */
vtkSmartPointer<vtkPolyData>
VolumeToSurface(const RenderImageType & volume, const VolumeSurfaceOptions & options);
vtkSmartPointer<vtkPolyData>
PointsToPolyData(const itk::OrientedPointSet3 & points);
/** Points = vertices, one polyline per branch, a vertex cell per isolated
 * vertex, point data "Radius" (as WriteCenterlineGraphVTP). */
vtkSmartPointer<vtkPolyData>
GraphToPolyData(const itk::CenterlineGraph & graph);

/** A surface file: a mesh (.off .ply .stl .obj .vtk .vtp), a point cloud
 * (.xyz .txt .pts .asc, point-only .ply) or a volume (.nrrd .nhdr .nii
 * .nii.gz .mha .mhd). Throws InputError. */
vtkSmartPointer<vtkPolyData>
ReadSurfaceForRender(const std::string & path, const VolumeSurfaceOptions & options);
/** A centerline file: .vtp (polylines; "Radius" point data if present) or
 * centerline.json. Throws InputError. */
vtkSmartPointer<vtkPolyData>
ReadCenterlineForRender(const std::string & path);

/** The camera of a rendered picture, to find things in the PNG. */
struct RenderedView
{
  int                    width{ 0 };
  int                    height{ 0 };
  /** Pixel box of the 3-D view in the picture: x0, y0, x1, y1 (the colour
   * bar is to the right of it). */
  std::array<double, 4>  viewport{ { 0.0, 0.0, 0.0, 0.0 } };
  /** World (mm) -> normalised device coordinates [-1, 1]^3, row-major. */
  std::array<double, 16> worldToView{};
  std::array<double, 3>  viewDirection{ { 0.0, 0.0, 0.0 } };
  std::array<double, 3>  viewUp{ { 0.0, 0.0, 0.0 } };
  std::array<double, 2>  radiusRange{ { 0.0, 0.0 } };
  std::array<double, 3>  background{ { 1.0, 1.0, 1.0 } };

  /** Picture pixel of a world point, origin at the BOTTOM-left (as the rows
   * of vtkPNGReader's output). */
  std::array<double, 2>
  Project(double x, double y, double z) const;
};

/** Renders the scene (surface and/or centerline may be null) and writes a
 * PNG to \a pngPath. Starts Xvfb if needed. Throws std::runtime_error when
 * no OpenGL context can be had or the file cannot be written. */
RenderedView
RenderPNG(vtkPolyData * surface, vtkPolyData * centerline, const RenderOptions & options,
          const std::string & pngPath);

/** The picture of a `centerline` run (`--png`): the input as it was read
 * (a mesh, a volume -> its foreground surface, or the points of a cloud;
 * the others null) and the resulting graph. */
RenderedView
RenderRunPicture(const TriangleMeshType * mesh, const RenderImageType * volume, const VolumeSurfaceOptions & volumeOptions,
                 const itk::OrientedPointSet3 * points, const itk::CenterlineGraph & graph, const RenderOptions & options,
                 const std::string & pngPath);

/** The colour of radius \a r on the colour map of a picture (RGB in 0..1). */
std::array<double, 3>
RadiusColor(const RenderedView & view, double r);
} // namespace tubevote

#endif
