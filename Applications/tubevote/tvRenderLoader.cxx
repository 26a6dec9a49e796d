/*=========================================================================
 *  TubeVote command line: the executable's side of the rendering module
 *  (tvRenderModule.h). The functions of tvRender.h and tvHeadless.h that
 *  the commands call are forwarded to the module, loaded on first use.
 *=========================================================================*/
#include "tvHeadless.h"
#include "tvRenderModule.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace tubevote
{
namespace
{
namespace fs = std::filesystem;

std::string
ModulePath()
{
  if (const char * path = std::getenv("TUBEVOTE_RENDER_MODULE"))
  {
    if (*path != '\0')
      return path;
  }
  std::error_code ec;
  const fs::path  executable = fs::read_symlink("/proc/self/exe", ec);
  if (ec)
  {
    throw std::runtime_error("cannot render: cannot locate the tubevote executable to find " +
                             std::string(RenderModuleFileName) + " (" + ec.message() + ")");
  }
  return (executable.parent_path().parent_path() / "lib" / "tubevote" / RenderModuleFileName).string();
}

const RenderModuleApi &
Module()
{
  // Loaded once and never unloaded (Xvfb's clean-up at exit lives in it).
  // A failed load throws and is tried again on the next call.
  static const RenderModuleApi * api = [] {
    const std::string path = ModulePath();
    void *            handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr)
    {
      const char * why = dlerror();
      // dlerror() names the file.
      throw std::runtime_error(std::string("cannot render: cannot load the rendering module: ") +
                               (why ? why : path.c_str()));
    }
    using EntryType = const RenderModuleApi * (*)();
    auto entry = reinterpret_cast<EntryType>(dlsym(handle, RenderModuleEntryPoint));
    const RenderModuleApi * loaded = entry ? entry() : nullptr;
    if (loaded == nullptr || loaded->version != RenderModuleApiVersion)
    {
      throw std::runtime_error("cannot render: " + path + " is not the rendering module of this tubevote (" +
                               (entry ? "another version" : "no entry point") + ")");
    }
    return loaded;
  }();
  return *api;
}
} // namespace

void
RequireOpenGL()
{
  Module().requireOpenGL();
}

vtkSmartPointer<vtkPolyData>
ReadSurfaceForRender(const std::string & path, const VolumeSurfaceOptions & options)
{
  return Module().readSurface(path, options);
}

vtkSmartPointer<vtkPolyData>
ReadCenterlineForRender(const std::string & path)
{
  return Module().readCenterline(path);
}

RenderedView
RenderPNG(vtkPolyData * surface, vtkPolyData * centerline, const RenderOptions & options, const std::string & pngPath)
{
  return Module().renderPNG(surface, centerline, options, pngPath);
}

RenderedView
RenderRunPicture(const TriangleMeshType * mesh, const RenderImageType * volume, const VolumeSurfaceOptions & volumeOptions,
                 const itk::OrientedPointSet3 * points, const itk::CenterlineGraph & graph, const RenderOptions & options,
                 const std::string & pngPath)
{
  return Module().renderRunPicture(mesh, volume, volumeOptions, points, graph, options, pngPath);
}
} // namespace tubevote
