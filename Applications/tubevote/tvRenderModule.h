/*=========================================================================
 *  TubeVote command line: the rendering module's entry point.
 *=========================================================================*/
#ifndef tvRenderModule_h
#define tvRenderModule_h

#include "tvRender.h"

namespace tubevote
{
/** The pictures of `tubevote render` and `centerline --png` are drawn by a
 * module of their own, libtubevote-render.so, which the executable loads on
 * first use (tvRenderLoader.cxx). VTK's OpenGL, X11, FreeType and MPI
 * libraries are linked by the module only, so the runs that draw nothing
 * do not load them: about 30 ms of start-up and 14 MB of resident memory
 * for every run (Documentation/Performance.md, sixth round).
 *
 * The module lies in <executable's folder>/../lib/tubevote/, in the build
 * tree as in an install; TUBEVOTE_RENDER_MODULE names another file. Its
 * functions are those of tvRender.h and tvHeadless.h of the same build. */
struct RenderModuleApi
{
  int version;
  void (*requireOpenGL)();
  vtkSmartPointer<vtkPolyData> (*readSurface)(const std::string & path, const VolumeSurfaceOptions & options);
  vtkSmartPointer<vtkPolyData> (*readCenterline)(const std::string & path);
  RenderedView (*renderPNG)(vtkPolyData * surface, vtkPolyData * centerline, const RenderOptions & options,
                            const std::string & pngPath);
  RenderedView (*renderRunPicture)(const TriangleMeshType * mesh, const RenderImageType * volume,
                                   const VolumeSurfaceOptions & volumeOptions, const itk::OrientedPointSet3 * points,
                                   const itk::CenterlineGraph & graph, const RenderOptions & options,
                                   const std::string & pngPath);
};

/** Changes whenever RenderModuleApi or the types it passes change. */
constexpr int RenderModuleApiVersion = 1;
constexpr const char * RenderModuleFileName = "libtubevote-render.so";
constexpr const char * RenderModuleEntryPoint = "tubevote_render_module_api";
} // namespace tubevote

/** The module's one exported function. */
extern "C" const tubevote::RenderModuleApi *
tubevote_render_module_api();

#endif
